#include "rall/metrics/kitti_drift.hpp"

#include <algorithm>
#include <cmath>

namespace rall::metrics {

std::vector<int> kitti_default_lengths() {
  return {100, 200, 300, 400, 500, 600, 700, 800};
}

namespace {

// Rotation angle from the trace, clamped as the devkit does.
double devkit_rotation_error(const Eigen::Matrix4d& e) {
  const double d = 0.5 * (e(0, 0) + e(1, 1) + e(2, 2) - 1.0);
  return std::acos(std::max(std::min(d, 1.0), -1.0));
}

}  // namespace

std::vector<KittiSegmentError> kitti_segment_errors(const Trajectory& gt, const Trajectory& est,
                                                    const std::vector<int>& lengths_m,
                                                    std::size_t step_frames) {
  const std::size_t n = common_length(gt, est);
  Trajectory gt_prefix;
  gt_prefix.poses.assign(gt.poses.begin(), gt.poses.begin() + static_cast<std::ptrdiff_t>(n));
  const std::vector<double> dist = path_distances(gt_prefix);
  std::vector<KittiSegmentError> errors;
  if (step_frames == 0) step_frames = 1;
  for (std::size_t first = 0; first < n; first += step_frames) {
    for (int length : lengths_m) {
      // First frame whose distance exceeds dist[first] + length (strictly, as the devkit).
      const double target = dist[first] + static_cast<double>(length);
      const auto it =
          std::upper_bound(dist.begin() + static_cast<std::ptrdiff_t>(first), dist.end(), target);
      if (it == dist.end()) continue;
      const std::size_t last = static_cast<std::size_t>(it - dist.begin());
      // The devkit's order: inv(delta_est) * delta_gt (RPE uses the inverse of this).
      const Eigen::Matrix4d error =
          relative_motion_error(est.poses[first], est.poses[last], gt.poses[first], gt.poses[last]);
      const double t_err = error.topRightCorner<3, 1>().norm();
      const double r_err = devkit_rotation_error(error);
      errors.push_back({first, length, t_err / length, r_err / length});
    }
  }
  return errors;
}

KittiResult summarize_kitti(const std::vector<KittiSegmentError>& segments,
                            const std::vector<int>& lengths_m) {
  KittiResult result;
  std::map<int, std::pair<double, double>> sums;
  std::map<int, std::size_t> counts;
  for (int length : lengths_m) {
    sums[length] = {0.0, 0.0};
    counts[length] = 0;
  }
  double t_sum = 0.0, r_sum = 0.0;
  for (const KittiSegmentError& s : segments) {
    t_sum += s.trans_per_m;
    r_sum += s.rot_rad_per_m;
    sums[s.length_m].first += s.trans_per_m;
    sums[s.length_m].second += s.rot_rad_per_m;
    ++counts[s.length_m];
  }
  result.segments = segments.size();
  if (!segments.empty()) {
    const double count = static_cast<double>(segments.size());
    result.trans_pct = 100.0 * t_sum / count;
    result.rot_deg_per_m = (r_sum / count) * 180.0 / M_PI;
    result.rot_deg_per_100m = 100.0 * result.rot_deg_per_m;
  }
  for (int length : lengths_m) {
    KittiLengthStats stats;
    stats.segments = counts[length];
    if (stats.segments > 0) {
      const double c = static_cast<double>(stats.segments);
      stats.trans_pct = 100.0 * sums[length].first / c;
      stats.rot_deg_per_100m = 100.0 * (sums[length].second / c) * 180.0 / M_PI;
    }
    result.per_length[length] = stats;
  }
  return result;
}

KittiResult compute_kitti_drift(const Trajectory& gt, const Trajectory& est,
                                const std::vector<int>& lengths_m, std::size_t step_frames) {
  return summarize_kitti(kitti_segment_errors(gt, est, lengths_m, step_frames), lengths_m);
}

}  // namespace rall::metrics
