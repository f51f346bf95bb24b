#include "validation.hpp"

#include <cstdio>

namespace rall::core::training {

namespace {
constexpr double kRadToDeg = 180.0 / M_PI;
}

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

}  // namespace rall::core::training
