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
#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/filter/kalman_filter.hpp"
#include "rall/core/model_inputs.hpp"
#include "rall/core/nn/rall_net.hpp"
#include "rall/core/progress.hpp"
#include "training_samples.hpp"
#include "training_steps.hpp"
#include "validation.hpp"

namespace rall::core::training {

namespace fs = std::filesystem;

namespace {

void check_inputs(const ModelConfig& config, const TrainingOptions& o, const TrainingData& data) {
  validate(config);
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
  if (o.patch_init == PatchInit::kMismatch &&
      (!config.use_patch_net || config.patch_norm != "frozen"))
    throw std::invalid_argument(
        "patch_init mismatch needs the patch network with patch_norm frozen");
  if (o.stage == TrainingStage::kL3) {
    if (!data.odometry)
      throw std::invalid_argument("training stage l3 needs odometry between frames");
    if (static_cast<int>(data.train_frames.size()) < config.l3_run_frames)
      throw std::invalid_argument("training stage l3: fewer training frames than a run");
  }
}

// Whether the validation error moved by less than the threshold over the window.
bool plateaued(const TrainingOptions& o, const nlohmann::json& history, int64_t step,
               double error) {
  if (o.early_stop_change <= 0.0 || step < o.early_stop_window || step < o.early_stop_min_steps)
    return false;
  const nlohmann::json* then = nullptr;
  for (const auto& h : history)
    if (h.at("step").get<int64_t>() <= step - o.early_stop_window) then = &h;
  if (!then) return false;
  const double before = then->at("error").get<double>();
  return std::abs(error - before) < o.early_stop_change * before;
}

// The network as the run starts it: new (the mismatch detector, when asked for), or from the
// --init weights; a resumed run's weights come from its checkpoint afterwards.
nn::RallNet initial_network(const ModelConfig& config, const TrainingOptions& o,
                            const TrainingRun& run, bool resuming, bool fresh_patch_net) {
  nn::RallNet net(config);
  if (fresh_patch_net && o.patch_init == PatchInit::kMismatch)
    net->patch_net->init_as_mismatch_detector();
  if (!run.init_weights.empty() && !resuming) {
    if (run.init_is_embedding_only)
      nn::load_embedding_weights(net, run.init_weights);
    else
      net = load_full_model_as(run.init_weights, config);
  }
  net->set_training(true);
  return net;
}

// Resuming: the checkpoint's state, refused when made with other options (but the free ones),
// and the log cut back to its step. Otherwise a new state and log. Either way config.json and
// training.json describe this run.
CheckpointState start_or_resume(const ModelConfig& config, const TrainingOptions& o,
                                const TrainingData& data, const TrainingRun& run, bool resuming,
                                nn::RallNet& net, torch::optim::Adam& optimizer) {
  CheckpointState state;
  state.options = to_json(o);
  const fs::path log_path = run.out_dir / "log.jsonl";
  if (resuming) {
    state = load_checkpoint(run.out_dir, net, optimizer);
    nlohmann::json saved = state.options, now = to_json(o);
    for (const char* free_key : {"steps", "checkpoint_every", "validate_every", "threads"}) {
      saved.erase(free_key);
      now.erase(free_key);
    }
    if (saved != now)
      base::throw_input_error((run.out_dir / "checkpoint.json").string(), 0,
                              "made with options " + saved.dump() + ", not " + now.dump());
    state.options = to_json(o);
    truncate_log(log_path, state.step);
  } else {
    std::remove(log_path.c_str());
  }
  base::write_text_atomically(run.out_dir / "config.json", to_json(config).dump(2) + "\n");
  base::write_text_atomically(run.out_dir / "training.json",
                              nlohmann::json{{"options", to_json(o)},
                                             {"data", data.description},
                                             {"radar_source", data.radar_source},
                                             {"train_frames", data.train_frames.size()},
                                             {"validation_frames", data.validation_frames.size()},
                                             {"init_weights", run.init_weights.string()}}
                                      .dump(2) +
                                  "\n");
  return state;
}

// The validation set, drawn once and kept in memory.
std::vector<OffsetBatch> validation_batches(const ModelConfig& config, const TrainingOptions& o,
                                            const TrainingData& data) {
  std::vector<OffsetBatch> validation;
  const auto samples =
      validation_samples(o.seed, o.validation_samples, data.validation_frames, config);
  for (std::size_t i = 0; i < samples.size(); i += 8)
    validation.push_back(make_offset_batch(
        {samples.begin() + i, samples.begin() + std::min(samples.size(), i + 8)}, data));
  return validation;
}

// The frozen batch norm's statistics of a new similarity network, from 16 training samples
// (and the mismatch detector's threshold and temperature). A loaded network keeps the
// statistics its weights were trained with.
void calibrate_new_similarity_net(nn::RallNet& net, const ModelConfig& config,
                                  const TrainingOptions& o, const TrainingData& data) {
  std::vector<OffsetBatch> calibration;
  for (int b = 0; b < 4; ++b) {
    std::vector<OffsetSample> samples;
    for (int i = 0; i < 4; ++i)
      samples.push_back(
          training_sample(o.seed, (int64_t{1} << 40) + b, i, data.train_frames, config));
    calibration.push_back(make_offset_batch(samples, data));
  }
  calibrate_batch_norm(net, calibration);
  if (o.patch_init == PatchInit::kMismatch) {
    net->patch_net->zero_threshold_batch_norm();
    calibrate_mismatch_temperature(net, calibration);
  }
}

// The next step's batch is drawn on a second thread while this one trains.
class BatchPrefetch {
 public:
  BatchPrefetch(const ModelConfig& config, const TrainingOptions& o, const TrainingData& data)
      : config_(config), o_(o), data_(data) {}
  ~BatchPrefetch() {
    if (l12_.valid()) l12_.wait();
    if (l3_.valid()) l3_.wait();
  }
  void start(int64_t step) {
    if (o_.stage != TrainingStage::kL3)
      l12_ = std::async(std::launch::async, [this, step] { return offset_batch(step); });
    else
      l3_ = std::async(std::launch::async, [this, step] {
        return make_run_batch(o_.seed, step, o_.batch, config_, data_);
      });
  }
  OffsetBatch take_offsets() { return l12_.get(); }
  RunBatch take_runs() { return l3_.get(); }

 private:
  OffsetBatch offset_batch(int64_t step) const {
    std::vector<OffsetSample> samples;
    for (int b = 0; b < o_.batch; ++b)
      samples.push_back(training_sample(o_.seed, step, b, data_.train_frames, config_));
    return make_offset_batch(samples, data_, /*augment=*/true);
  }
  const ModelConfig& config_;
  const TrainingOptions& o_;
  const TrainingData& data_;
  std::future<OffsetBatch> l12_;
  std::future<RunBatch> l3_;
};

// One optimisation step; returns its log entry (without validation).
nlohmann::json optimisation_step(nn::RallNet& net, torch::optim::Adam& optimizer,
                                 BatchPrefetch& prefetch, int64_t step, const TrainingOptions& o,
                                 const TrainingData& data) {
  const auto t0 = std::chrono::steady_clock::now();
  set_learning_rate(optimizer, learning_rate_at(o, step), o);
  StepLosses losses;
  if (o.stage != TrainingStage::kL3) {
    const OffsetBatch batch = prefetch.take_offsets();
    if (step + 1 < o.steps) prefetch.start(step + 1);
    losses = o.stage == TrainingStage::kL12 ? l12_step(net, batch) : identity_step(net, batch);
  } else {
    const RunBatch runs = prefetch.take_runs();
    if (step + 1 < o.steps) prefetch.start(step + 1);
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
  const double step_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json entry = {{"step", step + 1},
                          {"loss", loss},
                          {"lr", learning_rate_at(o, step)},
                          {"step_s", step_s},
                          {"grad_norm", grad_norm}};
  entry[o.stage == TrainingStage::kIdentity ? "scan_mse" : "l1"] = losses.l1;
  entry[o.stage == TrainingStage::kIdentity ? "map_mse" : "l2"] = losses.l2;
  if (o.stage == TrainingStage::kL3) entry["l3"] = losses.l3;
  return entry;
}

}  // namespace

TrainingResult train(const ModelConfig& config, const TrainingOptions& o, const TrainingData& data,
                     const TrainingRun& run) {
  check_inputs(config, o, data);
  torch::set_num_threads(o.threads);
  torch::manual_seed(o.seed);
  fs::create_directories(run.out_dir);
  if (has_checkpoint(run.out_dir) && !run.resume)
    base::throw_input_error((run.out_dir / "checkpoint.json").string(), 0,
                            "a killed run's checkpoint: pass --resume to continue it, or use "
                            "another folder");
  const bool resuming = run.resume && has_checkpoint(run.out_dir);
  const bool fresh_patch_net = run.init_weights.empty() || run.init_is_embedding_only;
  nn::RallNet net = initial_network(config, o, run, resuming, fresh_patch_net);
  torch::optim::Adam optimizer = make_optimizer(net, o);
  CheckpointState state = start_or_resume(config, o, data, run, resuming, net, optimizer);
  const std::vector<OffsetBatch> validation = validation_batches(config, o, data);

  std::ofstream log(run.out_dir / "log.jsonl", std::ios::app);
  const int64_t first_step = state.step;
  Progress progress("train " + training_stage_name(o.stage) + ": step", progress_mode(run.quiet),
                    first_step);
  auto validate = [&] {
    return o.stage == TrainingStage::kIdentity ? validate_identity(net, validation)
                                               : validate_offsets(net, validation);
  };
  if (first_step == 0 && config.patch_norm == "frozen" && o.stage != TrainingStage::kIdentity &&
      fresh_patch_net)
    calibrate_new_similarity_net(net, config, o, data);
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

  TrainingResult result;
  BatchPrefetch prefetch(config, o, data);
  prefetch.start(state.step);
  double smoothed = std::nan("");
  for (int64_t step = state.step; step < o.steps; ++step) {
    nlohmann::json entry = optimisation_step(net, optimizer, prefetch, step, o, data);
    const double loss = entry.at("loss").get<double>();
    smoothed = std::isnan(smoothed) ? loss : 0.98 * smoothed + 0.02 * loss;
    state.step = step + 1;
    bool stop = false;
    if (state.step % o.validate_every == 0 || state.step == o.steps) {
      const Validation v = validate();
      entry.update(v.fields);
      stop = plateaued(o, state.validation_history, state.step, v.error);
      state.validation_history.push_back({{"step", state.step}, {"error", v.error}});
      keep_if_best(v);
      progress.note("train " + training_stage_name(o.stage) + ": validation at step " +
                    std::to_string(state.step) + ": " + v.text);
    }
    log << entry.dump() << "\n";
    log.flush();
    if (state.step % o.checkpoint_every == 0 || state.step == o.steps || stop)
      save_checkpoint(run.out_dir, net, optimizer, state);
    char loss_text[32];
    std::snprintf(loss_text, sizeof loss_text, "loss %.4f", smoothed);
    progress.update(state.step, o.steps, loss_text);
    if (stop) {
      result.early_stopped = true;
      break;
    }
  }
  progress.finish();
  nn::save_model(run.out_dir / "model.safetensors", net);
  result.steps_done = state.step;
  result.best_validation_error = state.best_validation_error;
  result.best_step = state.best_step;
  return result;
}

}  // namespace rall::core::training
