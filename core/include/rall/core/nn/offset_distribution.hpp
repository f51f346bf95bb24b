#pragma once
// From the difference vector to the offset distribution and the losses (paper Sec. III-B):
// softmin over the n candidates gives the cost volume V; its marginals P_x, P_y, P_theta give
// the expected offset (the estimate) and the variances (Sigma_o for the filter).
//   L1 = -sum C log P over the three marginals (C: one-hot of the grid value nearest the truth)
//   L2 = w_t (dx^2 + dy^2) + w_r dtheta_deg^2, errors of the expectation, theta in degrees
#include <torch/torch.h>

#include "rall/core/model_config.hpp"
#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {

struct OffsetDistribution {
  torch::Tensor log_volume;         // (N, nx, ny, ntheta), log V
  torch::Tensor p_x, p_y, p_theta;  // marginals (N, nx), (N, ny), (N, ntheta)
  torch::Tensor log_p_x, log_p_y, log_p_theta;
  torch::Tensor mean;      // (N, 3): dx [m], dy [m], dtheta [rad]
  torch::Tensor variance;  // (N, 3): m^2, m^2, rad^2
};

OffsetDistribution distribution_from_differences(const torch::Tensor& differences,
                                                 const OffsetGrid& grid);

struct OffsetLosses {
  torch::Tensor l1, l2, total;  // means over the batch
};

// truth: (N, 3) offsets in m, m, rad — the offset d with x_bar ⊞ d = x_true.
OffsetLosses offset_losses(const OffsetDistribution& distribution, const torch::Tensor& truth,
                           const OffsetGrid& grid, const ModelConfig& config);

// Index of the grid value nearest each truth value, per axis: (N, 3) int64.
torch::Tensor nearest_grid_indices(const torch::Tensor& truth, const OffsetGrid& grid);

}  // namespace rall::core::nn
