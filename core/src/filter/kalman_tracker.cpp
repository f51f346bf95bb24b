#include "rall/core/filter/kalman_tracker.hpp"

#include <torch/torch.h>

#include <Eigen/Cholesky>
#include <stdexcept>

#include "rall/core/filter/kalman_filter.hpp"
#include "rall/core/state_json.hpp"

namespace rall::core {

namespace {

torch::Tensor row(const Pose2& p) {
  return torch::tensor({p.x, p.y, p.theta}, torch::kFloat64).view({1, 3});
}

torch::Tensor matrix(const Eigen::Matrix3d& m) {
  torch::Tensor t = torch::empty({1, 3, 3}, torch::kFloat64);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) t[0][r][c] = m(r, c);
  return t;
}

Pose2 pose_of(const torch::Tensor& t) {
  const auto a = t.accessor<double, 2>();
  return {a[0][0], a[0][1], a[0][2]};
}

Eigen::Matrix3d matrix_of(const torch::Tensor& t) {
  const auto a = t.accessor<double, 3>();
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = a[0][r][c];
  return m;
}

void check_finite(const Pose2& p, const char* what) {
  if (!is_finite(p)) throw std::invalid_argument(std::string("KalmanTracker: non-finite ") + what);
}

}  // namespace

void KalmanTracker::initialize(const Pose2& mean, const Eigen::Matrix3d& covariance) {
  check_finite(mean, "initial pose");
  mean_ = mean;
  covariance_ = covariance;
}

void KalmanTracker::predict(const Pose2& step, const Eigen::Matrix3d& step_covariance) {
  check_finite(step, "odometry step");
  torch::NoGradGuard no_grad;
  const KalmanState s =
      kf_predict({row(mean_), matrix(covariance_)}, row(step), matrix(step_covariance)[0]);
  mean_ = pose_of(s.mean);
  covariance_ = matrix_of(s.covariance);
}

void KalmanTracker::update(const Pose2& offset, const Eigen::Vector3d& offset_variance) {
  check_finite(offset, "measured offset");
  const Eigen::Matrix3d sigma_o = offset_variance.asDiagonal();
  const Pose2 z = boxplus(mean_, offset);
  const Eigen::Vector3d nu(z.x - mean_.x, z.y - mean_.y, wrap_angle(z.theta - mean_.theta));
  last_nis_ = nu.dot((covariance_ + sigma_o).ldlt().solve(nu));
  torch::NoGradGuard no_grad;
  const KalmanState s = kf_update({row(mean_), matrix(covariance_)}, row(offset), matrix(sigma_o));
  mean_ = pose_of(s.mean);
  covariance_ = matrix_of(s.covariance);
}

nlohmann::json KalmanTracker::state() const {
  return {{"mean", pose_state(mean_)},
          {"covariance", matrix_state(covariance_)},
          {"last_nis", last_nis_}};
}

void KalmanTracker::restore(const nlohmann::json& j) {
  try {
    mean_ = pose_from_state(j.at("mean"), "Kalman filter state mean");
    covariance_ = matrix_from_state(j.at("covariance"), "Kalman filter state covariance");
    last_nis_ = j.at("last_nis").get<double>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("Kalman filter state: ") + e.what());
  }
}

}  // namespace rall::core
