#pragma once
// One frame of pose tracking: prediction with the odometry, the measurement at the predicted
// pose, the update, and recovery. Filters: kf (the paper's Kalman filter), mcl (the particle
// filter on the cost volume), ro (odometry alone; its covariance is the predicted one).
//
// Process noise: the odometry step's own covariance (ICP's, or its fallback for a rejected
// step), never below the fixed step_covariance; odometry without a covariance (a recorded
// file) gets step_covariance.
//
// Lost-track detection (kf and mcl): the tracker is declared lost when
//   nis:               the NIS exceeds its chi-square bound for `recovery_frames` updates (kf);
//   flat_measurement:  the measurement's translation σ stays above `lost_std_fraction` of a
//                      uniform distribution's over the candidate grid for `flat_frames` frames
//                      (the map crop no longer holds what the radar sees; a flat measurement has
//                      a large covariance, so NIS alone misses it);
//   rejected_odometry: `rejected_odometry_frames` odometry steps in a row were rejected (the
//                      prediction is constant velocity and may have left the grid);
//   ess_collapse:      the particles' effective sample size before resampling stays below
//                      `ess_collapse_fraction` of their number for `recovery_frames` updates.
// It then waits for an informative scan (one the odometry could match, or that passes the scan
// tests), re-localizes with the large-offset search around the prediction, and restarts the
// filter there (the Kalman filter re-initialised, the particles re-seeded) if the search's best
// sub-volume beats the prediction's own by `recovery_min_gain` and a second search, on the next
// informative scan, lands within `confirm_radius_m` / `confirm_deg` of the first's answer carried
// along by the filter's motion; otherwise the recovery is declined and the filter goes on from
// its prediction. In a feature-poor stretch a tracked filter's measurement goes flat too, and
// there every sub-volume matches about equally badly: a single search jumps to whichever is
// marginally best, often 20 m away, and the next scan's search picks another; a true
// relocalisation finds the same place twice.
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rall/base/named_choices.hpp"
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

enum class ProcessNoise {
  kOdometry,  // "odometry": the step's own covariance, step_covariance as its floor
  kFixed,     // "fixed": step_covariance on every step (before 2026-12-24)
};
// The names of the CLI and the reports, one table per enum.
const base::NamedChoices<ProcessNoise>& process_noises();
const char* process_noise_name(ProcessNoise noise);

enum class LostTrigger { kNis, kFlatMeasurement, kRejectedOdometry, kEssCollapse };
const base::NamedChoices<LostTrigger>& lost_triggers();
const char* lost_trigger_name(LostTrigger trigger);

struct PoseTrackerParams {
  TrackingFilter filter = TrackingFilter::kKalman;
  Eigen::Matrix3d step_covariance = Eigen::Vector3d(0.04, 0.04, 3e-4).asDiagonal();
  Eigen::Matrix3d initial_covariance = Eigen::Vector3d(1.0, 1.0, 3e-4).asDiagonal();
  ProcessNoise process_noise = ProcessNoise::kOdometry;
  ParticleFilterParams particles;
  bool recover = true;
  int recovery_frames = 3;
  // Frames after a recovery before the next may be declared: a weak model that is often
  // uninformative would otherwise spend most frames searching.
  int recovery_cooldown_frames = 8;
  double nis_bound = 11.345;  // chi-square, 3 degrees of freedom, 99 %
  // 1 or more disables the flat-measurement test (a bimodal volume's σ can exceed a uniform
  // one's, so the comparison alone would not). The CLI picks it per measurement kind
  // (tools/README.md, "Lost-track detection"): MAD's softmin volumes are always broad.
  double lost_std_fraction = 1.0;
  int flat_frames = 3;
  // Two seconds at 4 Hz: a shorter blind stretch the measurement bridges on its own (the
  // prediction's σ grows by the fallback's 1 m a step, within the ±4 m grid).
  int rejected_odometry_frames = 8;  // 0 disables
  double ess_collapse_fraction = 0.02;
  // Around the prediction; the heading range is wider than any heading error the odometry
  // reaches in a blind stretch.
  OffsetSearchParams search{18.0, 30.0};
  // The search moves the filter only if its best embedding distance is below (1 - gain) times
  // the best of the sub-volume centred on the prediction; 0 always moves it. Chosen on
  // oxford-sim-01 (results/robust_localization/recovery_margin.md): relocalisations from far
  // priors reached ratios of 0.71-0.96, jumps off a tracked prior 0.94-1.
  double recovery_min_gain = 0.03;
  // The second search must agree with the first within twice one search's 95th-percentile error
  // on oxford-sim-01 (2.78 m, 2.18°; results/robust_localization/recovery_margin.md): two
  // searches that both found the truth differ by at most the sum of their errors. False: the
  // first search decides alone.
  bool confirm_recovery = true;
  double confirm_radius_m = 6.0;
  double confirm_deg = 4.5;
};

// The flat-measurement threshold (lost_std_fraction) a measurement kind is tracked with; chosen
// on the training drive's validation frames (tools/README.md, "Lost-track detection").
double default_lost_std_fraction(MeasurementKind kind);

// One frame's odometry step, from the previous frame, in its body frame.
struct OdometryInput {
  Pose2 step;
  std::optional<Eigen::Matrix3d> covariance;  // none: a recorded step without one
  bool rejected = false;  // the odometry rejected its own estimate (radar_odometry.hpp)
};

struct FrameInput {
  std::optional<OdometryInput> odometry;  // none on the first frame
  bool scan_available = true;             // false: no sweep this frame, so no measurement
  bool scan_informative = true;           // whether a recovery may search with this scan
  // false: the sweep cannot carry a match (blinded at the sensor, too few features; the
  // odometry's degenerate test), so no measurement update: its cost volume is flat or, worse,
  // confidently wrong, and with a rejected step's wide process noise it would pull the track.
  bool scan_measurable = true;
};

struct RecoveryOutcome {
  LostTrigger trigger = LostTrigger::kNis;
  int frames_waited = 0;  // from the frame it was declared lost to this one
  Pose2 before, after;    // the estimate before the search and the restarted filter's
  int subvolumes = 0;
  bool accepted = true;  // false: declined (margin or confirmation), the filter left as it was
  double embedding_distance = 0, prior_embedding_distance = 0;  // the first search's
  int searches = 1;  // 2: a confirming search ran (this frame; the first on an earlier one)
  double confirm_offset_m = -1.0;  // between the two searches' answers; -1 without a second
  double confirm_offset_deg = -1.0;
};

struct TrackerStep {
  Pose2 estimate;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d process_sigma = Eigen::Vector3d::Zero();  // √diag of the prediction's noise
  std::optional<double> nis;                                // Kalman updates
  std::optional<double> measured_std_m;                     // the measurement's translation σ
  std::optional<double> ess;                                // particle updates, before resampling
  std::optional<LostTrigger> declared_lost;                 // this frame
  std::optional<RecoveryOutcome> recovery;  // the recovery concluded this frame (either way)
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

  // scan_image: the model's scan input, made lazily (never for ro, nor without a scan).
  TrackerStep process(const FrameInput& input, const std::function<cv::Mat()>& scan_image);
  // A recorded step (none on the first frame) and an informative scan.
  TrackerStep process(const std::optional<Pose2>& odometry_step,
                      const std::function<cv::Mat()>& scan_image);

  const PoseTrackerParams& params() const { return params_; }

  // The filters' state and the lost-track counters, for checkpoints (bit-exact); restore
  // throws std::invalid_argument on a malformed state.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  Eigen::Matrix3d process_noise(const OdometryInput& odometry) const;
  void measure(const cv::Mat& scan, TrackerStep& out);
  std::optional<LostTrigger> lost_trigger() const;
  void recover(const cv::Mat& scan, TrackerStep& out);
  Pose2 mean() const;

  // A first search's answer waiting for its confirmation.
  struct Candidate {
    Pose2 pose;  // found
    Pose2 at;    // the estimate it was searched around (the filter moves on from there)
    double embedding_distance = 0, prior_embedding_distance = 0;
  };

  PoseTrackerParams params_;
  MeasurementModel* model_;
  MapCropFn crop_;
  KalmanTracker kf_;
  ParticleFilter pf_;
  int nis_streak_ = 0, flat_streak_ = 0, rejected_streak_ = 0, ess_streak_ = 0;
  std::optional<LostTrigger> pending_;  // declared lost, waiting for an informative scan
  std::optional<Candidate> candidate_;
  int waited_ = 0;
  int frames_since_recovery_ = 1 << 30;
};

}  // namespace rall::core
