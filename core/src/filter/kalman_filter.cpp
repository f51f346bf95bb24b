#include "rall/core/filter/kalman_filter.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rall::core {

namespace {

void check_rows(const torch::Tensor& t, const char* what) {
  if (t.dim() != 2 || t.size(1) != 3)
    throw std::invalid_argument(std::string(what) + " must be (B, 3), got " +
                                std::string(c10::str(t.sizes())));
}

void check_covariances(const torch::Tensor& t, int64_t batch, const char* what) {
  const bool ok = (t.dim() == 3 && t.size(0) == batch && t.size(1) == 3 && t.size(2) == 3) ||
                  (t.dim() == 2 && t.size(0) == 3 && t.size(1) == 3);
  if (!ok)
    throw std::invalid_argument(std::string(what) + " must be (3, 3) or (" + std::to_string(batch) +
                                ", 3, 3), got " + std::string(c10::str(t.sizes())));
}

torch::Tensor symmetric(const torch::Tensor& m) {
  return 0.5 * (m + m.transpose(-1, -2));
}

}  // namespace

torch::Tensor wrap_angles(const torch::Tensor& rad) {
  // atan2(sin, cos) maps to [-pi, pi]; it is smooth where the result is not at the cut.
  return torch::atan2(torch::sin(rad), torch::cos(rad));
}

namespace {

// Poses (..., 3) with their last coordinate, the angle, wrapped.
torch::Tensor wrap_theta(const torch::Tensor& poses) {
  const int64_t d = poses.dim() - 1;
  return torch::stack({poses.select(d, 0), poses.select(d, 1), wrap_angles(poses.select(d, 2))}, d);
}

}  // namespace

torch::Tensor boxplus(const torch::Tensor& x, const torch::Tensor& offset) {
  check_rows(x, "boxplus: x");
  check_rows(offset, "boxplus: offset");
  const torch::Tensor theta = x.select(1, 2) + offset.select(1, 2);
  const torch::Tensor c = torch::cos(theta), s = torch::sin(theta);
  const torch::Tensor dx = offset.select(1, 0), dy = offset.select(1, 1);
  return torch::stack(
      {x.select(1, 0) + c * dx - s * dy, x.select(1, 1) + s * dx + c * dy, wrap_angles(theta)}, 1);
}

KalmanState kf_predict(const KalmanState& state, const torch::Tensor& odometry,
                       const torch::Tensor& odometry_covariance) {
  check_rows(state.mean, "kf_predict: state mean");
  check_rows(odometry, "kf_predict: odometry");
  const int64_t b = state.mean.size(0);
  check_covariances(state.covariance, b, "kf_predict: state covariance");
  check_covariances(odometry_covariance, b, "kf_predict: odometry covariance");
  const torch::Tensor theta = state.mean.select(1, 2);
  const torch::Tensor c = torch::cos(theta), s = torch::sin(theta);
  const torch::Tensor ux = odometry.select(1, 0), uy = odometry.select(1, 1);
  KalmanState out;
  out.mean = torch::stack(
      {state.mean.select(1, 0) + c * ux - s * uy, state.mean.select(1, 1) + s * ux + c * uy,
       wrap_angles(theta + odometry.select(1, 2))},
      1);
  // F = I except the theta column: d(x̄, ȳ)/dθ = (-s ux - c uy, c ux - s uy).
  const torch::Tensor zeros = torch::zeros_like(theta), ones = torch::ones_like(theta);
  const torch::Tensor f = torch::stack(
      {torch::stack({ones, zeros, -s * ux - c * uy}, 1),
       torch::stack({zeros, ones, c * ux - s * uy}, 1), torch::stack({zeros, zeros, ones}, 1)},
      1);
  out.covariance = symmetric(torch::matmul(torch::matmul(f, state.covariance), f.transpose(1, 2)) +
                             odometry_covariance);
  return out;
}

KalmanState kf_update(const KalmanState& predicted, const torch::Tensor& offset,
                      const torch::Tensor& offset_covariance) {
  check_rows(predicted.mean, "kf_update: predicted mean");
  check_rows(offset, "kf_update: offset");
  const int64_t b = predicted.mean.size(0);
  check_covariances(predicted.covariance, b, "kf_update: predicted covariance");
  check_covariances(offset_covariance, b, "kf_update: offset covariance");
  const torch::Tensor z = boxplus(predicted.mean, offset);
  const torch::Tensor innovation = wrap_theta(z - predicted.mean);
  const torch::Tensor s = predicted.covariance + offset_covariance;
  // K = Σ̄ S⁻¹, as the solution of S Kᵀ = Σ̄ᵀ (S and Σ̄ symmetric).
  const torch::Tensor gain = torch::linalg_solve(s, predicted.covariance).transpose(1, 2);
  KalmanState out;
  out.mean = wrap_theta(predicted.mean + torch::matmul(gain, innovation.unsqueeze(2)).squeeze(2));
  const torch::Tensor eye = torch::eye(3, predicted.covariance.options()).expand({b, 3, 3});
  const torch::Tensor i_k = eye - gain;
  const torch::Tensor r =
      offset_covariance.dim() == 2 ? offset_covariance.expand({b, 3, 3}) : offset_covariance;
  out.covariance =
      symmetric(torch::matmul(torch::matmul(i_k, predicted.covariance), i_k.transpose(1, 2)) +
                torch::matmul(torch::matmul(gain, r), gain.transpose(1, 2)));
  return out;
}

torch::Tensor l3_loss(const torch::Tensor& estimates, const torch::Tensor& covariances,
                      const torch::Tensor& truth, double det_weight, L3Form form) {
  if (estimates.dim() != 3 || estimates.size(2) != 3 || truth.sizes() != estimates.sizes() ||
      covariances.dim() != 4 || covariances.size(0) != estimates.size(0) ||
      covariances.size(1) != estimates.size(1) || covariances.size(2) != 3 ||
      covariances.size(3) != 3)
    throw std::invalid_argument(
        "l3_loss: estimates and truth (k, B, 3), covariances (k, B, 3, 3); got " +
        std::string(c10::str(estimates.sizes())) + ", " + std::string(c10::str(truth.sizes())) +
        ", " + std::string(c10::str(covariances.sizes())));
  const torch::Tensor e = wrap_theta(estimates - truth);
  const torch::Tensor solved = torch::linalg_solve(covariances, e.unsqueeze(3)).squeeze(3);
  const torch::Tensor mahalanobis = (e * solved).sum(2);
  if (form == L3Form::kNll)
    return (mahalanobis + std::get<1>(torch::linalg_slogdet(covariances))).mean();
  return (mahalanobis + det_weight * torch::linalg_det(covariances)).mean();
}

torch::Tensor diagonal_covariance(double sigma_xy_m, double sigma_theta_rad, torch::Dtype dtype) {
  return torch::diag(torch::tensor(
      {sigma_xy_m * sigma_xy_m, sigma_xy_m * sigma_xy_m, sigma_theta_rad * sigma_theta_rad},
      torch::TensorOptions().dtype(dtype)));
}

}  // namespace rall::core
