#include "training_steps.hpp"

#include <stdexcept>

#include "rall/core/filter/kalman_filter.hpp"
#include "rall/core/model_inputs.hpp"

namespace rall::core::training {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
}  // namespace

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

namespace {
Pose2 row_to_pose(const torch::Tensor& rows, int64_t i) {
  const auto a = rows.accessor<float, 2>();
  return {a[i][0], a[i][1], a[i][2]};
}
}  // namespace

// augment: training samples through data.training_scan when it is set (never validation).
OffsetBatch make_offset_batch(const std::vector<OffsetSample>& samples, const TrainingData& data,
                              bool augment) {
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
  KalmanState state{poses_to_tensor(starts), torch::eye(3).expand({batch, 3, 3}).clone()};
  const torch::Tensor odometry_cov =
      diagonal_covariance(c.odom_sigma_m, c.odom_sigma_deg / kRadToDeg);
  std::vector<torch::Tensor> estimates, covariances, truths;
  torch::Tensor l12_sum = torch::zeros({});
  StepLosses out;
  for (int t = 0; t < c.l3_run_frames; ++t) {
    if (t > 0) {
      std::vector<Pose2> steps;
      for (int s : runs.start_frames) steps.push_back(data.odometry(s + t - 1));
      state = kf_predict(state, poses_to_tensor(steps), odometry_cov);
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
    state = kf_update(state, d.mean, torch::diag_embed(variance + 1e-6));
    torch::Tensor gt_rows = poses_to_tensor(gts);
    estimates.push_back(state.mean);
    covariances.push_back(state.covariance);
    truths.push_back(gt_rows);
  }
  const torch::Tensor l3 = l3_loss(torch::stack(estimates), torch::stack(covariances),
                                   torch::stack(truths), c.l3_det_weight, o.l3_form);
  out.l3 = l3.item<double>();
  out.total = l3 + o.l12_weight_in_l3 * l12_sum / c.l3_run_frames;
  return out;
}

}  // namespace rall::core::training
