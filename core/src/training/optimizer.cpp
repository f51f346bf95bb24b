#include "optimizer.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rall::core::training {

namespace fs = std::filesystem;

double learning_rate_at(const TrainingOptions& o, int64_t step) {
  return o.learning_rate * std::pow(o.lr_decay, static_cast<double>(step / o.lr_decay_every));
}

// Group 0: the lidar embedding; group 1: the similarity network, at patch_lr_scale times the
// rate. Adam moves every weight by about the rate per step whatever its gradient, and the
// similarity network's n-to-n convolutions sum n * 16 such moves into each output: at the
// embeddings' rate one step undoes a mismatch initialisation.
// Group 2: the radar branch (F_m, F_r and its head), at radar_lr_scale times the rate.
void set_learning_rate(torch::optim::Adam& optimizer, double lr, const TrainingOptions& o) {
  auto& groups = optimizer.param_groups();
  const double scale[3] = {1.0, o.patch_lr_scale, o.radar_lr_scale};
  for (std::size_t g = 0; g < groups.size(); ++g)
    static_cast<torch::optim::AdamOptions&>(groups[g].options()).lr(lr * scale[g]);
}

// The gradient's global L2 norm before clipping; max_norm 0 leaves the gradient as it is.
double clip_gradient(nn::RallNet& net, double max_norm) {
  const double limit = max_norm > 0 ? max_norm : std::numeric_limits<double>::infinity();
  return torch::nn::utils::clip_grad_norm_(net->parameters(), limit);
}

torch::optim::Adam make_optimizer(nn::RallNet& net, const TrainingOptions& o) {
  std::vector<torch::optim::OptimizerParamGroup> groups;
  std::vector<torch::Tensor> radar, lidar;
  for (const auto& p : net->embedding->named_parameters()) {
    const bool is_lidar =
        p.key().rfind("lidar_nn", 0) == 0 || p.key().rfind("feat_net_lidar", 0) == 0;
    (is_lidar ? lidar : radar).push_back(p.value());
  }
  groups.emplace_back(lidar);
  groups.emplace_back(net->similarity_network().parameters());
  groups.emplace_back(radar);
  torch::optim::Adam optimizer(groups, torch::optim::AdamOptions(o.learning_rate));
  set_learning_rate(optimizer, o.learning_rate, o);
  return optimizer;
}

// A whole model to train on under `config`: its architecture (everything but the training and
// input-filter keys) must match; the model then carries `config`, its scan filter included, so
// the saved model names the inputs it was trained on.
nn::RallNet load_full_model_as(const fs::path& weights, const ModelConfig& config) {
  nn::RallNet net = nn::load_model(weights, config);
  nlohmann::json have = to_json(net->config), want = to_json(config);
  for (const char* free_key :
       {"preset", "threads", "device", "scan_filter", "scan_filter_k", "scan_filter_min_intensity",
        "scan_filter_min_range_m", "l1_weight", "l2_trans_weight", "l2_rot_weight_per_deg2",
        "l3_det_weight", "odom_sigma_m", "odom_sigma_deg", "l3_run_frames"}) {
    have.erase(free_key);
    want.erase(free_key);
  }
  if (have != want)
    throw std::invalid_argument(weights.string() + ": its architecture " + have.dump() +
                                " differs from the training config's " + want.dump());
  net->config = config;
  return net;
}

}  // namespace rall::core::training
