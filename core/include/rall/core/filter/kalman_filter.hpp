#pragma once
// The paper's Kalman filter on LibTorch tensors, batched: one implementation for training
// (autograd through k steps, including through the observation covariance) and for tracking
// (under NoGradGuard). States are (B, 3) rows (x [m], y [m], theta [rad]); covariances (B, 3, 3).
//
//   predict:  x̄ = f(x̂, u): x̄_xy = x̂_xy + R(θ̂) u_xy, θ̄ = θ̂ + u_θ (u in the previous body frame,
//             the release's odometry convention); Σ̄ = F Σ̂ Fᵀ + Σ_m with F = ∂f/∂x.
//   update:   z = x̄ ⊞ Δx̂ (Eq. 1: Δ's translation rotated by θ̄ + Δθ); K = Σ̄ (Σ̄ + Σ_o)⁻¹;
//             x̂ = x̄ + K (z − x̄) with the angle of z − x̄ wrapped; Σ̂ in Joseph form
//             (I − K) Σ̄ (I − K)ᵀ + K Σ_o Kᵀ, symmetrised, so it stays symmetric positive definite.
//   L3 = (1/k) Σ_t (x̂_t − x_t)ᵀ Σ̂_t⁻¹ (x̂_t − x_t) + β det(Σ̂_t), angle errors wrapped.
#include <torch/torch.h>

#include "rall/core/filter/l3_form.hpp"

namespace rall::core {

struct KalmanState {
  torch::Tensor mean;        // (B, 3)
  torch::Tensor covariance;  // (B, 3, 3)
};

// Wraps angles to (-pi, pi] elementwise (differentiable almost everywhere).
torch::Tensor wrap_angles(const torch::Tensor& rad);

// Eq. 1 on (B, 3) rows.
torch::Tensor boxplus(const torch::Tensor& x, const torch::Tensor& offset);

// odometry: (B, 3) steps; odometry_covariance: (3, 3) or (B, 3, 3).
KalmanState kf_predict(const KalmanState& state, const torch::Tensor& odometry,
                       const torch::Tensor& odometry_covariance);

// offset: (B, 3), the measurement model's expected offset at the predicted pose;
// offset_covariance: (B, 3, 3), Σ_o from the marginals' variances.
KalmanState kf_update(const KalmanState& predicted, const torch::Tensor& offset,
                      const torch::Tensor& offset_covariance);

// estimates: (k, B, 3), covariances: (k, B, 3, 3), truth: (k, B, 3). Mean over steps and batch.
//   L3Form::det (the paper's L3): e^T Σ^-1 e + det_weight * det(Σ);
//   L3Form::nll (the Gaussian negative log-likelihood the paper derives L3 from, times 2,
//                without the constant): e^T Σ^-1 e + log det(Σ); det_weight is not used.
// In SI units det(Σ) of a localised filter is ~1e-6, so the det form barely resists a growing
// Σ; the nll form is minimised where Σ matches the errors (NEES = 3).
torch::Tensor l3_loss(const torch::Tensor& estimates, const torch::Tensor& covariances,
                      const torch::Tensor& truth, double det_weight, L3Form form = L3Form::kDet);

// diag(sx², sy², sθ²) as a (3, 3) tensor of the given dtype.
torch::Tensor diagonal_covariance(double sigma_xy_m, double sigma_theta_rad,
                                  torch::Dtype dtype = torch::kFloat32);

}  // namespace rall::core
