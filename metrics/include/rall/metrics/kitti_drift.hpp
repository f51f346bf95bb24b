#pragma once
// Odometric drift as the KITTI devkit and kitti-odom-eval compute it, in SE(3): for every start
// frame (a start every `step_frames`) and every length L, the segment ends at the first frame
// whose GT path distance exceeds the start's by more than L; the error is
// inv(inv(E_a) E_b) * inv(G_a) G_b, translation norm / L and rotation angle / L, averaged over
// all segments.
#include <cstddef>
#include <map>
#include <vector>

#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

struct KittiLengthStats {
  double trans_pct = 0;
  double rot_deg_per_100m = 0;
  std::size_t segments = 0;
};

struct KittiResult {
  double trans_pct = 0;
  double rot_deg_per_m = 0;
  double rot_deg_per_100m = 0;
  std::size_t segments = 0;
  std::map<int, KittiLengthStats> per_length;  // keyed by segment length in metres
};

struct KittiSegmentError {
  std::size_t first_frame;
  int length_m;
  double trans_per_m;  // translation error / length (unitless)
  double rot_rad_per_m;
};

std::vector<int> kitti_default_lengths();  // 100, 200, ..., 800

std::vector<KittiSegmentError> kitti_segment_errors(const Trajectory& gt, const Trajectory& est,
                                                    const std::vector<int>& lengths_m,
                                                    std::size_t step_frames = 10);
KittiResult summarize_kitti(const std::vector<KittiSegmentError>& segments,
                            const std::vector<int>& lengths_m);
KittiResult compute_kitti_drift(const Trajectory& gt, const Trajectory& est,
                                const std::vector<int>& lengths_m = kitti_default_lengths(),
                                std::size_t step_frames = 10);

}  // namespace rall::metrics
