#pragma once
// ICP radar odometry (the RaLL motion model), fed one sweep at a time.
//
// Each sweep's salient points are de-skewed with the predicted motion and matched by ICP
// against a local map: the last `local_map_keyframes` keyframes, kept in the odometry frame
// (the first sweep's body frame). A sweep becomes a keyframe when it moved at least
// keyframe_translation_m or keyframe_rotation_rad from the newest keyframe, so a standing
// vehicle does not drift. With local_map_keyframes = 1 and both thresholds 0 it is plain
// scan-to-previous-scan ICP. The initial guess is constant velocity: the previous step again.
//
// Step i (returned by the call for sweep i + 1) moves frame i to frame i + 1 and is expressed
// in frame i's body frame: pose_{i+1} = pose_i ⊕ step (the release's `*_odom.txt` convention).
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "rall/core/odometry/icp.hpp"
#include "rall/core/odometry/odometry_guards.hpp"
#include "rall/core/odometry/radar_features.hpp"
#include "rall/core/pose2.hpp"

namespace rall::core {

struct RadarOdometryParams {
  RadarFeatureParams features;
  IcpParams icp;
  int local_map_keyframes = 3;
  double keyframe_translation_m = 1.0;
  double keyframe_rotation_rad = 0.0873;  // 5 deg
  // Moves every point to the middle of its sweep with the predicted (then estimated) motion:
  // the vehicle travels a whole step while the radar turns once.
  bool motion_compensation = true;
  bool constant_velocity = true;  // false: the initial guess is no motion
  // Without a prediction (the first step, or after a failed one) ICP starts from forward
  // offsets -range, -range + spacing, ..., +range and keeps the start with the most inliers:
  // a street's walls leave the forward motion weakly constrained from a single start.
  double search_range_m = 4.5;
  double search_spacing_m = 1.5;
  OdometryGuardParams guards;
  // Returned as the covariance of a rejected step (the step is then the prediction).
  double fallback_sigma_xy_m = 1.0;
  double fallback_sigma_theta_rad = 0.0873;  // 5 deg
};

// Throws std::invalid_argument naming the field.
void validate(const RadarOdometryParams& params);

// Keys carry their units; angles are _deg in JSON. Unknown keys are rejected by name.
nlohmann::json to_json(const RadarOdometryParams& params);
// Missing keys keep the defaults. Throws base::InputError naming `source` and the key.
RadarOdometryParams radar_odometry_params_from_json(const nlohmann::json& j,
                                                    const std::string& source = "odometry");

// The last four are rejected steps: the prediction (constant velocity) is returned with the
// fallback covariance, the sweep never joins the local map and the next ICP starts afresh.
enum class OdometryStatus {
  kFirstFrame,    // no step yet: the step is the identity
  kOk,            // ICP converged
  kNotConverged,  // ICP ran out of iterations; its estimate is returned
  kFailed,        // ICP: too few correspondences or a singular problem
  kDegenerate,    // the scan cannot carry a match (odometry_guards.hpp)
  kImplausible,   // the step is beyond what the vehicle can do (odometry_guards.hpp)
  kNoScan,        // no sweep this frame (bridge())
};
const char* to_string(OdometryStatus status);
// Throws std::invalid_argument on an unknown name.
OdometryStatus odometry_status_from_name(const std::string& name);
inline bool is_rejected(OdometryStatus s) {
  return s == OdometryStatus::kFailed || s == OdometryStatus::kDegenerate ||
         s == OdometryStatus::kImplausible || s == OdometryStatus::kNoScan;
}
constexpr int kOdometryStatusCount = 7;

struct OdometryStep {
  Pose2 step;                                            // frame i -> i + 1, in frame i
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of step over (dx, dy, dtheta)
  OdometryStatus status = OdometryStatus::kFirstFrame;
  int features = 0;       // points of this sweep after thinning
  int target_points = 0;  // points of the local map it was matched against
  int icp_iterations = 0;
  int correspondences = 0;
  int inliers = 0;
  double near_return_fraction = 0.0;  // of azimuths (odometry_guards.hpp)
  bool keyframe = false;              // this sweep joined the local map
  bool restarted = false;             // the local map was replaced by this sweep (guards)
  double features_ms = 0.0;
  double icp_ms = 0.0;  // map update, target build and ICP
  double total_ms = 0.0;
};

class RadarOdometry {
 public:
  // Throws std::invalid_argument on invalid parameters.
  explicit RadarOdometry(RadarOdometryParams params = {});
  ~RadarOdometry();
  RadarOdometry(RadarOdometry&&) noexcept;
  RadarOdometry& operator=(RadarOdometry&&) noexcept;

  // Consecutive sweeps of one sensor (the constant-velocity prediction and the de-skewing
  // assume no sweep is skipped).
  OdometryStep process(const PolarScan& sweep);
  // A frame without a sweep: the prediction bridges it (kNoScan), and the next sweep is matched
  // against the local map as it was. Throws std::logic_error before the first sweep.
  OdometryStep bridge();
  // The latest sweep's pose in the first sweep's body frame.
  Pose2 pose() const;
  int frames() const;
  void reset();
  const RadarOdometryParams& params() const { return params_; }
  // Everything the next sweep's step depends on (pose, velocity, the local map's keyframes),
  // for checkpoints: a restored odometry continues as the saved one would have, bit for bit.
  // restore throws std::invalid_argument naming the malformed field.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  struct State;
  void reject(OdometryStep& out, OdometryStatus status, const Pose2& prediction);
  // After a failed or implausible match: restart the local map from this sweep when the run of
  // rejections says the map has been left behind.
  void restart_if_left_behind(OdometryStep& out, const RadarFeatures& features,
                              const Pose2& prediction);
  IcpResult best_start(const RadarFeatures& features, const std::vector<Pose2>& starts,
                       std::vector<Eigen::Vector2d>& source);
  RadarOdometryParams params_;
  std::unique_ptr<State> state_;
};

}  // namespace rall::core
