#pragma once
// The paper's Kalman filter for tracking, over rall/core/filter/kalman_filter.hpp (the same
// implementation training differentiates), with Eigen in and out. Also keeps the normalised
// innovation squared of each update, NIS = νᵀ (Σ̄ + Σ_o)⁻¹ ν with ν = z − x̄ (angle wrapped),
// for consistency checks and recovery.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "rall/core/pose2.hpp"

namespace rall::core {

class KalmanTracker {
 public:
  void initialize(const Pose2& mean, const Eigen::Matrix3d& covariance);
  // step in the previous body frame (release convention); step_covariance Σ_m.
  void predict(const Pose2& step, const Eigen::Matrix3d& step_covariance);
  // The measured offset at the predicted pose and its diagonal covariance.
  void update(const Pose2& offset, const Eigen::Vector3d& offset_variance);

  const Pose2& mean() const { return mean_; }
  const Eigen::Matrix3d& covariance() const { return covariance_; }
  double last_nis() const { return last_nis_; }

  // For checkpoints (bit-exact); restore throws std::invalid_argument on a malformed state.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  Pose2 mean_;
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Identity();
  double last_nis_ = 0.0;
};

}  // namespace rall::core
