#pragma once
// One frame of pose tracking: prediction with the odometry, the measurement at the predicted
// pose, the update, and recovery. Filters: kf (the paper's Kalman filter), mcl (the particle
// filter on the cost volume), ro (odometry alone; its covariance is the predicted one).
//
// Recovery (Kalman filter only): the tracker is declared lost when, for `recovery_frames`
// consecutive updates, the NIS exceeds its chi-square bound (the measurement disagrees
// with the prediction beyond what both covariances allow) or, when enabled, the measurement is
// uninformative (its translation standard deviation above `lost_std_fraction` of a uniform
// distribution's over the candidate grid: the map crop no longer contains what the radar sees,
// which a NIS test alone misses because a flat measurement has a large covariance). It then
// re-localizes with the large-offset search around the current estimate and restarts the filter
// there.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rall/core/filter/kalman_tracker.hpp"
#include "rall/core/filter/particle_filter.hpp"
#include "rall/core/tracking/measurement_model.hpp"
#include "rall/core/tracking/offset_search.hpp"

namespace rall::core {

// The filter a tracker runs; the names are those of the CLI and the reports.
enum class TrackingFilter {
  kKalman,        // "kf": the paper's Kalman filter on the distribution's mean and covariance
  kParticle,      // "mcl": the particle filter on the cost volume
  kOdometryOnly,  // "ro": no measurement; the covariance is the predicted one
};
// Throws std::invalid_argument naming the expected names.
TrackingFilter tracking_filter_from_name(const std::string& name);
std::string tracking_filter_name(TrackingFilter filter);

struct PoseTrackerParams {
  TrackingFilter filter = TrackingFilter::kKalman;
  Eigen::Matrix3d step_covariance = Eigen::Vector3d(0.04, 0.04, 3e-4).asDiagonal();
  Eigen::Matrix3d initial_covariance = Eigen::Vector3d(1.0, 1.0, 3e-4).asDiagonal();
  ParticleFilterParams particles;
  bool recover = true;
  int recovery_frames = 3;
  // Frames after a recovery before the next may start: a weak model that is often
  // uninformative would otherwise spend most frames searching.
  int recovery_cooldown_frames = 20;
  double nis_bound = 11.345;  // chi-square, 3 degrees of freedom, 99 %
  // 1 or more disables the uninformative-measurement test (a bimodal volume's std can exceed a
  // uniform one's, so the comparison alone would not). A model whose volumes are always broad (the
  // MAD baseline's softmin) would trip it on every frame; enable it for sharp learned models.
  double lost_std_fraction = 1.0;
  OffsetSearchParams search;
};

struct TrackerStep {
  Pose2 estimate;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  std::optional<double> nis;  // Kalman updates
  bool recovered = false;     // the large-offset search ran this frame and restarted the filter
  double inputs_ms = 0, measurement_ms = 0, filter_ms = 0, search_ms = 0;
};

class PoseTracker {
 public:
  // model may be null for ro. Throws std::invalid_argument on an unknown filter, or a measuring
  // filter without a model.
  PoseTracker(const PoseTrackerParams& params, MeasurementModel* model, MapCropFn crop);

  void initialize(const Pose2& pose);
  // Moves the state to `pose` (a kidnapping, for tests and experiments), covariance kept.
  void kidnap(const Pose2& pose);

  // odometry_step: from the previous frame (none on the first); scan_image: the model's scan
  // input, made lazily (never for ro).
  TrackerStep process(const std::optional<Pose2>& odometry_step,
                      const std::function<cv::Mat()>& scan_image);

  const PoseTrackerParams& params() const { return params_; }

  // The filters' state and the recovery counters, for checkpoints (bit-exact); restore throws
  // std::invalid_argument on a malformed state.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  bool lost(double nis, const OffsetMeasurement& m) const;

  PoseTrackerParams params_;
  MeasurementModel* model_;
  MapCropFn crop_;
  KalmanTracker kf_;
  ParticleFilter pf_;
  int lost_streak_ = 0;
  int frames_since_recovery_ = 1 << 30;
};

}  // namespace rall::core
