#pragma once
// What a tracked sequence leaves behind, frame by frame (track_sequence.hpp makes it; the
// reports of tools/commands/track_outputs.hpp are made from it).
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/core/pose2.hpp"

namespace rall::core {

struct FrameTiming {
  double io_ms = 0;           // reading (or rendering) the radar frame: not part of the pipeline
  double odometry_ms = 0;     // ICP radar odometry
  double inputs_ms = 0;       // scan to cartesian + map crop at the model's size
  double measurement_ms = 0;  // the measurement model (networks or MAD)
  double filter_ms = 0;       // predict + update
  double search_ms = 0;       // large-offset search of a recovery (0 on most frames)
  // The loop's elapsed time for this frame, from the previous frame's estimate to this one's:
  // everything above, io included, less what ran on the second thread while the loop measured.
  double wall_ms = 0;
  double pipeline_ms() const {
    return odometry_ms + inputs_ms + measurement_ms + filter_ms + search_ms;
  }
};

// Per frame, what the odometry said and what the filter made of it (OUT/odometry.csv).
struct FrameDiagnostics {
  std::optional<OdometryStatus> status;  // none: the sequence's recorded step
  int features = 0, inliers = 0;
  double near_return_fraction = 0.0;
  bool scan_informative = true;
  Eigen::Vector3d process_sigma = Eigen::Vector3d::Zero();  // [m, m, rad]; 0 on the first frame
  double measured_std_m = -1.0;  // the measurement's translation σ; -1 without one
  double ess = -1.0;             // particles' effective sample size before resampling; -1: none
};

struct RecoveryEvent {
  int declared_frame = 0;  // declared lost
  int frame = 0;           // the recovery concluded (and restarted the filter, if accepted)
  int trigger = 0;         // LostTrigger (pose_tracker.hpp)
  Pose2 before, after;     // estimates before the search and after it
  int subvolumes = 0;
  bool accepted = true;  // false: declined (no margin over the prediction, or unconfirmed)
  double embedding_distance = 0, prior_embedding_distance = 0;  // first search: best, prediction's
  int searches = 1;                // 2: confirmed or refuted by a second search on this frame
  double confirm_offset_m = -1.0;  // between the two searches' answers; -1: one search
  double confirm_offset_deg = -1.0;
};

// Bit for bit (resumed runs are compared with uninterrupted ones).
inline bool operator==(const FrameDiagnostics& a, const FrameDiagnostics& b) {
  return a.status == b.status && a.features == b.features && a.inliers == b.inliers &&
         a.near_return_fraction == b.near_return_fraction &&
         a.scan_informative == b.scan_informative && a.process_sigma == b.process_sigma &&
         a.measured_std_m == b.measured_std_m && a.ess == b.ess;
}
inline bool operator==(const RecoveryEvent& a, const RecoveryEvent& b) {
  auto same = [](const Pose2& p, const Pose2& q) {
    return p.x == q.x && p.y == q.y && p.theta == q.theta;
  };
  return a.declared_frame == b.declared_frame && a.frame == b.frame && a.trigger == b.trigger &&
         same(a.before, b.before) && same(a.after, b.after) && a.subvolumes == b.subvolumes &&
         a.accepted == b.accepted && a.embedding_distance == b.embedding_distance &&
         a.prior_embedding_distance == b.prior_embedding_distance && a.searches == b.searches &&
         a.confirm_offset_m == b.confirm_offset_m && a.confirm_offset_deg == b.confirm_offset_deg;
}

struct TrackRecord {
  std::vector<Pose2> estimates, gt;  // per frame, map frame
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<double> nis;  // Kalman updates only
  std::vector<RecoveryEvent> recoveries;
  std::vector<FrameTiming> timings;
  std::vector<FrameDiagnostics> diagnostics;
};

}  // namespace rall::core
