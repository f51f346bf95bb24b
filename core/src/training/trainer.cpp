#include "rall/core/training/trainer.hpp"

#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <future>
#include <limits>
#include <stdexcept>

#include "checkpoint.hpp"
#include "optimizer.hpp"
#include "rall/core/model_inputs.hpp"
#include "rall/core/nn/kalman_filter.hpp"
#include "rall/core/nn/rall_net.hpp"
#include "training_samples.hpp"

namespace rall::core::training {

namespace fs = std::filesystem;

namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

torch::Tensor images_to_tensor(const std::vector<cv::Mat>& images) {
  std::vector<torch::Tensor> rows;
  for (const cv::Mat& m : images) {
    if (m.type() != CV_32FC1 || !m.isContinuous())
      throw std::invalid_argument("training data: model images must be continuous CV_32FC1");
    rows.push_back(torch::from_blob(const_cast<float*>(m.ptr<float>()), {1, 1, m.rows, m.cols},
                                    torch::kFloat32)
                       .clone());
  }
  return torch::cat(rows, 0);
}

torch::Tensor poses_to_tensor(const std::vector<Pose2>& poses) {
  torch::Tensor t = torch::empty({static_cast<int64_t>(poses.size()), 3}, torch::kFloat32);
  auto a = t.accessor<float, 2>();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    a[i][0] = static_cast<float>(poses[i].x);
    a[i][1] = static_cast<float>(poses[i].y);
    a[i][2] = static_cast<float>(poses[i].theta);
  }
  return t;
}

Pose2 row_to_pose(const torch::Tensor& rows, int64_t i) {
  const auto a = rows.accessor<float, 2>();
  return {a[i][0], a[i][1], a[i][2]};
}

struct OffsetBatch {
  torch::Tensor scan, map, truth;
};

// augment: training samples through data.training_scan when it is set (never validation).
OffsetBatch make_offset_batch(const std::vector<OffsetSample>& samples, const TrainingData& data,
                              bool augment = false) {
  std::vector<cv::Mat> scans, maps;
  std::vector<Pose2> truths;
  for (const OffsetSample& s : samples) {
    scans.push_back(augment && data.training_scan ? data.training_scan(s.frame, s.key)
                                                  : data.scan(s.frame));
    maps.push_back(data.map_crop(prior_for_offset(data.gt(s.frame), s.offset)));
    truths.push_back(s.offset);
  }
  return {images_to_tensor(scans), images_to_tensor(maps), poses_to_tensor(truths)};
}

// Stage l3: the start frames and offsets of a step's runs, and their scans (prefetchable).
struct RunBatch {
  std::vector<int> start_frames;
  std::vector<Pose2> start_offsets;
  std::vector<torch::Tensor> scans;  // per run step: (B, 1, H, W)
};

RunBatch make_run_batch(uint64_t seed, int64_t step, int batch, const ModelConfig& config,
                        const TrainingData& data) {
  const int k = config.l3_run_frames;
  RunBatch r;
  for (int b = 0; b < batch; ++b) {
    SampleRandom random(seed, 0x6c33, static_cast<uint64_t>(step) * 1024 + b);
    const std::size_t starts = data.train_frames.size() - (k - 1);
    r.start_frames.push_back(data.train_frames[random.index(starts)]);
    r.start_offsets.push_back(random_offset(random, config, 0.5));
  }
  for (int t = 0; t < k; ++t) {
    std::vector<cv::Mat> scans;
    for (int b = 0; b < batch; ++b) {
      const int frame = r.start_frames[b] + t;
      scans.push_back(data.training_scan
                          ? data.training_scan(frame, run_frame_key(seed, step, b, t))
                          : data.scan(frame));
    }
    r.scans.push_back(images_to_tensor(scans));
  }
  return r;
}

struct StepLosses {
  torch::Tensor total;
  double l1 = 0, l2 = 0, l3 = 0;
};

// Each image scaled to zero mean and unit deviation, negatives cut: what a feature head
// (instance norm without affine, then ReLU) can reproduce.
torch::Tensor standardized_positive(const torch::Tensor& images) {
  const torch::Tensor mean = images.mean({2, 3}, /*keepdim=*/true);
  const torch::Tensor std = images.std({2, 3}, /*unbiased=*/true, /*keepdim=*/true);
  return ((images - mean) / (std + 1e-5)).relu();
}

// Stage identity: the radar branch (mask, radar U-Net, head) and the lidar branch each
// reproduce their own standardized input; l1 and l2 carry the two mean squared errors.
StepLosses identity_step(nn::RallNet& net, const OffsetBatch& batch) {
  const torch::Tensor scan_loss =
      torch::mse_loss(net->embedding->embed_scan(batch.scan), standardized_positive(batch.scan));
  const torch::Tensor map_loss =
      torch::mse_loss(net->embedding->embed_map(batch.map), standardized_positive(batch.map));
  return {scan_loss + map_loss, scan_loss.item<double>(), map_loss.item<double>(), 0.0};
}

StepLosses l12_step(nn::RallNet& net, const OffsetBatch& batch) {
  const nn::OffsetDistribution d = net->forward(batch.scan, batch.map);
  const nn::OffsetLosses losses = nn::offset_losses(d, batch.truth, net->grid, net->config);
  return {losses.total, losses.l1.item<double>(), losses.l2.item<double>(), 0.0};
}

StepLosses l3_step(nn::RallNet& net, const RunBatch& runs, const TrainingData& data,
                   const TrainingOptions& o) {
  const ModelConfig& c = net->config;
  const int64_t batch = static_cast<int64_t>(runs.start_frames.size());
  std::vector<Pose2> starts;
  for (int64_t b = 0; b < batch; ++b)
    starts.push_back(prior_for_offset(data.gt(runs.start_frames[b]), runs.start_offsets[b]));
  nn::KalmanState state{poses_to_tensor(starts), torch::eye(3).expand({batch, 3, 3}).clone()};
  const torch::Tensor odometry_cov =
      nn::diagonal_covariance(c.odom_sigma_m, c.odom_sigma_deg / kRadToDeg);
  std::vector<torch::Tensor> estimates, covariances, truths;
  torch::Tensor l12_sum = torch::zeros({});
  StepLosses out;
  for (int t = 0; t < c.l3_run_frames; ++t) {
    if (t > 0) {
      std::vector<Pose2> steps;
      for (int s : runs.start_frames) steps.push_back(data.odometry(s + t - 1));
      state = nn::kf_predict(state, poses_to_tensor(steps), odometry_cov);
    }
    // The map is cropped at the predicted pose; the gradient reaches the estimate through the
    // measurement, not through where the crop was taken.
    const torch::Tensor predicted = state.mean.detach();
    std::vector<cv::Mat> maps;
    std::vector<Pose2> offsets, gts;
    for (int64_t b = 0; b < batch; ++b) {
      const Pose2 prior = row_to_pose(predicted, b);
      const Pose2 gt = data.gt(runs.start_frames[b] + t);
      maps.push_back(data.map_crop(prior));
      offsets.push_back(boxminus(gt, prior));
      gts.push_back(gt);
    }
    const nn::OffsetDistribution d = net->forward(runs.scans[t], images_to_tensor(maps));
    const torch::Tensor truth_offset = poses_to_tensor(offsets);
    const nn::OffsetLosses losses = nn::offset_losses(d, truth_offset, net->grid, c);
    l12_sum = l12_sum + losses.total;
    out.l1 += losses.l1.item<double>() / c.l3_run_frames;
    out.l2 += losses.l2.item<double>() / c.l3_run_frames;
    const torch::Tensor variance = o.l3_covariance_gradient ? d.variance : d.variance.detach();
    state = nn::kf_update(state, d.mean, torch::diag_embed(variance + 1e-6));
    torch::Tensor gt_rows = poses_to_tensor(gts);
    estimates.push_back(state.mean);
    covariances.push_back(state.covariance);
    truths.push_back(gt_rows);
  }
  const torch::Tensor l3 =
      nn::l3_loss(torch::stack(estimates), torch::stack(covariances), torch::stack(truths),
                  c.l3_det_weight, nn::l3_form_from_name(o.l3_form));
  out.l3 = l3.item<double>();
  out.total = l3 + o.l12_weight_in_l3 * l12_sum / c.l3_run_frames;
  return out;
}

struct Validation {
  nlohmann::json fields;  // log entries, units in the names
  double error = 0.0;     // what best.safetensors and the plateau stop compare
  std::string text;       // for the progress output
};

// Stages l12 and l3: the mean absolute error per axis of the offset estimates.
Validation validate_offsets(nn::RallNet& net, const std::vector<OffsetBatch>& chunks) {
  torch::NoGradGuard no_grad;
  net->eval();
  double x_m = 0, y_m = 0, theta_deg = 0;
  int64_t n = 0;
  for (const OffsetBatch& chunk : chunks) {
    const torch::Tensor err = (net->forward(chunk.scan, chunk.map).mean - chunk.truth).abs();
    const torch::Tensor sums = err.sum(0);
    x_m += sums[0].item<double>();
    y_m += sums[1].item<double>();
    theta_deg += sums[2].item<double>() * kRadToDeg;
    n += err.size(0);
  }
  net->set_training(true);
  x_m /= n;
  y_m /= n;
  theta_deg /= n;
  Validation v;
  v.error = (x_m + y_m + theta_deg) / 3.0;
  v.fields = {
      {"val_x_m", x_m}, {"val_y_m", y_m}, {"val_theta_deg", theta_deg}, {"val_error", v.error}};
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.3f m, %.3f m, %.3f deg (mean %.3f)", x_m, y_m, theta_deg,
                v.error);
  v.text = buf;
  return v;
}

// Stage identity: the mean of the two reconstruction errors.
Validation validate_identity(nn::RallNet& net, const std::vector<OffsetBatch>& chunks) {
  torch::NoGradGuard no_grad;
  net->eval();
  double sum = 0;
  for (const OffsetBatch& chunk : chunks) sum += identity_step(net, chunk).total.item<double>();
  net->set_training(true);
  Validation v;
  v.error = sum / static_cast<double>(chunks.size());
  v.fields = {{"val_reconstruction_mse", v.error}, {"val_error", v.error}};
  v.text = "reconstruction mse " + std::to_string(v.error);
  return v;
}

// "frozen" batch norm: before the first step, the similarity network's running statistics are
// set once from a few training samples (statistics over all their patches together, a
// cumulative average), then kept. Without this they are 0 and 1 and, with the default
// initialisation shrinking activations layer by layer, the scores differ by about 1 % between
// candidates: a flat softmin whose gradients take thousands of steps to sharpen.
void calibrate_batch_norm(nn::RallNet& net, const std::vector<OffsetBatch>& batches) {
  torch::NoGradGuard no_grad;
  net->train(true);
  if (net->config.use_patch_net) net->patch_net->per_sample_statistics = false;
  std::vector<torch::nn::BatchNorm2dImpl*> norms;
  for (const auto& m : net->modules(/*include_self=*/false))
    if (auto* bn = m->as<torch::nn::BatchNorm2d>()) norms.push_back(bn);
  for (auto* bn : norms) {
    bn->reset_running_stats();
    bn->options.momentum(c10::nullopt);
  }
  for (const OffsetBatch& b : batches) net->forward(b.scan, b.map);
  for (auto* bn : norms) bn->options.momentum(0.1);
  net->set_training(true);
}

// After a mismatch initialisation: scales the scores so that their spread over the candidates
// is kMismatchScoreSpread on the calibration samples, a softmin that is neither flat (no
// gradient towards the right candidate) nor a near one-hot (confidently wrong early on).
constexpr double kMismatchScoreSpread = 2.0;
void calibrate_mismatch_temperature(nn::RallNet& net, const std::vector<OffsetBatch>& batches) {
  torch::NoGradGuard no_grad;
  net->eval();
  double spread = 0;
  int64_t samples = 0;
  for (const OffsetBatch& b : batches) {
    const torch::Tensor scores = net->similarity(net->difference_tensor(b.scan, b.map));
    spread += scores.std(1).sum().item<double>();
    samples += scores.size(0);
  }
  spread /= static_cast<double>(samples);
  if (spread > 0) net->patch_net->scale_scores(kMismatchScoreSpread / spread);
  net->set_training(true);
}

void check_inputs(const ModelConfig& config, const TrainingOptions& o, const TrainingData& data) {
  validate(config);
  nn::l3_form_from_name(o.l3_form);  // a bad name fails before any work
  if (o.stage != "l12" && o.stage != "l3" && o.stage != "identity")
    throw std::invalid_argument("training stage must be identity, l12 or l3, got '" + o.stage +
                                "'");
  if (o.steps < 1 || o.batch < 1 || o.checkpoint_every < 1 || o.validate_every < 1 ||
      o.lr_decay_every < 1 || o.validation_samples < 1 || o.threads < 1 ||
      !(o.learning_rate > 0.0) || !(o.patch_lr_scale > 0.0) || !(o.radar_lr_scale >= 0.0))
    throw std::invalid_argument(
        "training options: steps, batch, checkpoint_every, "
        "validate_every, lr_decay_every, validation_samples, threads, "
        "learning_rate and patch_lr_scale must be positive, radar_lr_scale >= 0");
  if (data.train_frames.empty() || data.validation_frames.empty())
    throw std::invalid_argument("training data '" + data.description +
                                "': no training or no validation frames");
  if (!data.gt || !data.scan || !data.map_crop)
    throw std::invalid_argument("training data: gt, scan and map_crop are required");
  if (o.patch_init != "random" && o.patch_init != "mismatch")
    throw std::invalid_argument("patch_init must be random or mismatch, got '" + o.patch_init +
                                "'");
  if (o.patch_init == "mismatch" && (!config.use_patch_net || config.patch_norm != "frozen"))
    throw std::invalid_argument(
        "patch_init mismatch needs the patch network with patch_norm frozen");
  if (o.stage == "l3") {
    if (!data.odometry)
      throw std::invalid_argument("training stage l3 needs odometry between frames");
    if (static_cast<int>(data.train_frames.size()) < config.l3_run_frames)
      throw std::invalid_argument("training stage l3: fewer training frames than a run");
  }
}

// Whether the validation error moved by less than the threshold over the window.
bool plateaued(const TrainingOptions& o, const nlohmann::json& history, int64_t step,
               double error) {
  if (o.early_stop_change <= 0.0 || step < o.early_stop_window) return false;
  const nlohmann::json* then = nullptr;
  for (const auto& h : history)
    if (h.at("step").get<int64_t>() <= step - o.early_stop_window) then = &h;
  if (!then) return false;
  const double before = then->at("error").get<double>();
  return std::abs(error - before) < o.early_stop_change * before;
}

std::string eta_text(double seconds) {
  const long s = static_cast<long>(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

TrainingResult train(const ModelConfig& config, const TrainingOptions& o, const TrainingData& data,
                     const TrainingRun& run) {
  check_inputs(config, o, data);
  torch::set_num_threads(o.threads);
  torch::manual_seed(o.seed);
  fs::create_directories(run.out_dir);
  if (has_checkpoint(run.out_dir) && !run.resume)
    throw std::runtime_error(run.out_dir.string() +
                             " already holds a checkpoint: pass --resume or use another folder");

  nn::RallNet net(config);
  const bool fresh_patch_net = run.init_weights.empty() || run.init_is_embedding_only;
  const bool mismatch_init = fresh_patch_net && o.patch_init == "mismatch";
  if (mismatch_init) net->patch_net->init_as_mismatch_detector();
  if (!run.init_weights.empty() && !(run.resume && has_checkpoint(run.out_dir))) {
    if (run.init_is_embedding_only)
      nn::load_embedding_weights(net, run.init_weights);
    else
      net = load_full_model_as(run.init_weights, config);
  }
  net->set_training(true);
  torch::optim::Adam optimizer = make_optimizer(net, o);

  CheckpointState state;
  state.options = to_json(o);
  const fs::path log_path = run.out_dir / "log.jsonl";
  if (run.resume && has_checkpoint(run.out_dir)) {
    state = load_checkpoint(run.out_dir, net, optimizer);
    nlohmann::json saved = state.options, now = to_json(o);
    for (const char* free_key : {"steps", "checkpoint_every", "validate_every", "threads"}) {
      saved.erase(free_key);
      now.erase(free_key);
    }
    if (saved != now)
      throw std::runtime_error(run.out_dir.string() + "/checkpoint.json was made with options " +
                               saved.dump() + ", not " + now.dump());
    state.options = to_json(o);
    truncate_log(log_path, state.step);
  } else {
    std::remove(log_path.c_str());
  }
  write_text_atomically(run.out_dir / "config.json", to_json(config).dump(2) + "\n");
  write_text_atomically(run.out_dir / "training.json",
                        nlohmann::json{{"options", to_json(o)},
                                       {"data", data.description},
                                       {"radar_source", data.radar_source},
                                       {"train_frames", data.train_frames.size()},
                                       {"validation_frames", data.validation_frames.size()},
                                       {"init_weights", run.init_weights.string()}}
                                .dump(2) +
                            "\n");

  // The validation set, drawn once and kept in memory.
  std::vector<OffsetBatch> validation;
  {
    const auto samples =
        validation_samples(o.seed, o.validation_samples, data.validation_frames, config);
    for (std::size_t i = 0; i < samples.size(); i += 8)
      validation.push_back(make_offset_batch(
          {samples.begin() + i, samples.begin() + std::min(samples.size(), i + 8)}, data));
  }

  auto prepare_l12 = [&](int64_t step) {
    std::vector<OffsetSample> samples;
    for (int b = 0; b < o.batch; ++b)
      samples.push_back(training_sample(o.seed, step, b, data.train_frames, config));
    return make_offset_batch(samples, data, /*augment=*/true);
  };
  auto prepare_l3 = [&](int64_t step) {
    return make_run_batch(o.seed, step, o.batch, config, data);
  };

  std::ofstream log(log_path, std::ios::app);
  TrainingResult result;
  const int64_t first_step = state.step;
  auto validate = [&] {
    return o.stage == "identity" ? validate_identity(net, validation)
                                 : validate_offsets(net, validation);
  };
  // Only a new similarity network is calibrated: recalibrating a loaded one (stage l3 from
  // stage l12's model) would replace the statistics its weights were trained with.
  if (first_step == 0 && config.patch_norm == "frozen" && o.stage != "identity" &&
      fresh_patch_net) {
    std::vector<OffsetBatch> calibration;
    for (int b = 0; b < 4; ++b) {
      std::vector<OffsetSample> samples;
      for (int i = 0; i < 4; ++i)
        samples.push_back(
            training_sample(o.seed, (int64_t{1} << 40) + b, i, data.train_frames, config));
      calibration.push_back(make_offset_batch(samples, data));
    }
    calibrate_batch_norm(net, calibration);
    if (mismatch_init) {
      net->patch_net->zero_threshold_batch_norm();
      calibrate_mismatch_temperature(net, calibration);
    }
  }
  // best.safetensors is the best model validated, the starting one included (a warm start can
  // be better than every step after it).
  auto keep_if_best = [&](const Validation& v) {
    if (v.error >= state.best_validation_error) return;
    state.best_validation_error = v.error;
    state.best_step = state.step;
    nn::save_model(run.out_dir / "best.safetensors", net);
  };
  if (first_step == 0) {
    const Validation v = validate();
    state.validation_history.push_back({{"step", 0}, {"error", v.error}});
    keep_if_best(v);
    nlohmann::json entry = v.fields;
    entry["step"] = 0;
    log << entry.dump() << "\n";
    log.flush();
  }
  std::future<OffsetBatch> next_l12;
  std::future<RunBatch> next_l3;
  if (o.stage != "l3")
    next_l12 = std::async(std::launch::async, prepare_l12, state.step);
  else
    next_l3 = std::async(std::launch::async, prepare_l3, state.step);
  const auto start = std::chrono::steady_clock::now();
  double smoothed = std::nan("");
  for (int64_t step = state.step; step < o.steps; ++step) {
    const auto t0 = std::chrono::steady_clock::now();
    set_learning_rate(optimizer, learning_rate_at(o, step), o);
    StepLosses losses;
    if (o.stage != "l3") {
      const OffsetBatch batch = next_l12.get();
      if (step + 1 < o.steps) next_l12 = std::async(std::launch::async, prepare_l12, step + 1);
      losses = o.stage == "l12" ? l12_step(net, batch) : identity_step(net, batch);
    } else {
      const RunBatch runs = next_l3.get();
      if (step + 1 < o.steps) next_l3 = std::async(std::launch::async, prepare_l3, step + 1);
      losses = l3_step(net, runs, data, o);
    }
    optimizer.zero_grad();
    losses.total.backward();
    const double grad_norm = clip_gradient(net, o.max_grad_norm);
    optimizer.step();
    const double loss = losses.total.item<double>();
    if (!std::isfinite(loss))
      throw std::runtime_error("training diverged: loss " + std::to_string(loss) + " at step " +
                               std::to_string(step + 1));
    smoothed = std::isnan(smoothed) ? loss : 0.98 * smoothed + 0.02 * loss;
    const double step_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json entry = {{"step", step + 1},
                            {"loss", loss},
                            {"lr", learning_rate_at(o, step)},
                            {"step_s", step_s},
                            {"grad_norm", grad_norm}};
    entry[o.stage == "identity" ? "scan_mse" : "l1"] = losses.l1;
    entry[o.stage == "identity" ? "map_mse" : "l2"] = losses.l2;
    if (o.stage == "l3") entry["l3"] = losses.l3;
    state.step = step + 1;
    bool stop = false;
    if (state.step % o.validate_every == 0 || state.step == o.steps) {
      const Validation v = validate();
      entry.update(v.fields);
      stop = plateaued(o, state.validation_history, state.step, v.error);
      state.validation_history.push_back({{"step", state.step}, {"error", v.error}});
      keep_if_best(v);
      if (!run.quiet)
        std::fprintf(stderr, "\nvalidation at step %lld: %s\n", static_cast<long long>(state.step),
                     v.text.c_str());
    }
    log << entry.dump() << "\n";
    log.flush();
    if (state.step % o.checkpoint_every == 0 || state.step == o.steps || stop)
      save_checkpoint(run.out_dir, net, optimizer, state);
    if (!run.quiet) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double rate = (state.step - first_step) / std::max(elapsed, 1e-9);
      std::fprintf(stderr, "\rtrain %s: step %lld/%lld  loss %.4f  %.2f steps/s  ETA %s   ",
                   o.stage.c_str(), static_cast<long long>(state.step),
                   static_cast<long long>(o.steps), smoothed, rate,
                   eta_text((o.steps - state.step) / std::max(rate, 1e-9)).c_str());
    }
    if (stop) {
      result.early_stopped = true;
      break;
    }
  }
  if (!run.quiet) std::fprintf(stderr, "\n");
  if (next_l12.valid()) next_l12.wait();
  if (next_l3.valid()) next_l3.wait();
  nn::save_model(run.out_dir / "model.safetensors", net);
  result.steps_done = state.step;
  result.best_validation_error = state.best_validation_error;
  result.best_step = state.best_step;
  return result;
}

}  // namespace rall::core::training
