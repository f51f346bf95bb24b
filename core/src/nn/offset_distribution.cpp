#include "rall/core/nn/offset_distribution.hpp"

#include <cmath>
#include <stdexcept>

namespace rall::core::nn {

namespace {

torch::Tensor axis_values(const std::vector<double>& v, const torch::Tensor& like) {
  return torch::tensor(v, torch::TensorOptions().dtype(torch::kFloat64))
      .to(like.options().dtype(like.scalar_type()));
}

}  // namespace

OffsetDistribution distribution_from_differences(const torch::Tensor& differences,
                                                 const OffsetGrid& grid) {
  const int64_t nx = static_cast<int64_t>(grid.dx_m.size());
  const int64_t ny = static_cast<int64_t>(grid.dy_m.size());
  const int64_t nt = static_cast<int64_t>(grid.dtheta_rad.size());
  if (differences.dim() != 2 || differences.size(1) != nx * ny * nt) {
    throw std::invalid_argument("difference vector must be (N, " + std::to_string(nx * ny * nt) +
                                "), got " + std::string(c10::str(differences.sizes())));
  }
  OffsetDistribution d;
  const int64_t batch = differences.size(0);
  // softmin = softmax of the negated differences; logs kept for a stable cross entropy.
  d.log_volume = torch::log_softmax(-differences, 1).reshape({batch, nx, ny, nt});
  d.log_p_x = torch::logsumexp(d.log_volume, {2, 3});
  d.log_p_y = torch::logsumexp(d.log_volume, {1, 3});
  d.log_p_theta = torch::logsumexp(d.log_volume, {1, 2});
  d.p_x = d.log_p_x.exp();
  d.p_y = d.log_p_y.exp();
  d.p_theta = d.log_p_theta.exp();

  const torch::Tensor vx = axis_values(grid.dx_m, differences);
  const torch::Tensor vy = axis_values(grid.dy_m, differences);
  const torch::Tensor vt = axis_values(grid.dtheta_rad, differences);
  const torch::Tensor mx = (d.p_x * vx).sum(1), my = (d.p_y * vy).sum(1),
                      mt = (d.p_theta * vt).sum(1);
  d.mean = torch::stack({mx, my, mt}, 1);
  const torch::Tensor var_x = (d.p_x * (vx.unsqueeze(0) - mx.unsqueeze(1)).pow(2)).sum(1);
  const torch::Tensor var_y = (d.p_y * (vy.unsqueeze(0) - my.unsqueeze(1)).pow(2)).sum(1);
  const torch::Tensor var_t = (d.p_theta * (vt.unsqueeze(0) - mt.unsqueeze(1)).pow(2)).sum(1);
  d.variance = torch::stack({var_x, var_y, var_t}, 1);
  return d;
}

torch::Tensor nearest_grid_indices(const torch::Tensor& truth, const OffsetGrid& grid) {
  const torch::Tensor t = truth.to(torch::kFloat64).cpu();
  const std::vector<double>* axes[3] = {&grid.dx_m, &grid.dy_m, &grid.dtheta_rad};
  std::vector<torch::Tensor> columns;
  for (int a = 0; a < 3; ++a) {
    const torch::Tensor values = torch::tensor(*axes[a], torch::kFloat64);
    columns.push_back((t.select(1, a).unsqueeze(1) - values.unsqueeze(0)).abs().argmin(1));
  }
  return torch::stack(columns, 1).to(truth.device());
}

OffsetLosses offset_losses(const OffsetDistribution& d, const torch::Tensor& truth,
                           const OffsetGrid& grid, const ModelConfig& config) {
  if (truth.dim() != 2 || truth.size(1) != 3 || truth.size(0) != d.mean.size(0)) {
    throw std::invalid_argument("truth offsets must be (N, 3) matching the batch, got " +
                                std::string(c10::str(truth.sizes())));
  }
  const torch::Tensor idx = nearest_grid_indices(truth, grid);
  auto nll = [](const torch::Tensor& log_p, const torch::Tensor& index) {
    return -log_p.gather(1, index.unsqueeze(1)).squeeze(1);
  };
  OffsetLosses losses;
  losses.l1 = (nll(d.log_p_x, idx.select(1, 0)) + nll(d.log_p_y, idx.select(1, 1)) +
               nll(d.log_p_theta, idx.select(1, 2)))
                  .mean();
  const torch::Tensor err = d.mean - truth.to(d.mean.scalar_type());
  const double deg = 180.0 / M_PI;
  losses.l2 = (config.l2_trans_weight * (err.select(1, 0).pow(2) + err.select(1, 1).pow(2)) +
               config.l2_rot_weight_per_deg2 * (err.select(1, 2) * deg).pow(2))
                  .mean();
  losses.total = config.l1_weight * losses.l1 + losses.l2;
  return losses;
}

}  // namespace rall::core::nn
