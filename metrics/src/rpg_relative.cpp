#include "rall/metrics/rpg_relative.hpp"

#include <algorithm>
#include <cmath>

#include "rall/metrics/stats.hpp"

namespace rall::metrics {

std::vector<double> rpg_default_lengths(double path_length_m,
                                        const std::vector<double>& percentages) {
  std::vector<double> lengths;
  for (double pct : percentages) lengths.push_back(std::trunc(pct * path_length_m * 100.0) / 100.0);
  return lengths;
}

namespace {

// For each start, the end index whose distance is closest to dist[start] + length within
// max_diff (strictly), earliest on ties; starts without one are dropped (the tool's list).
std::vector<std::size_t> comparison_indices(const std::vector<double>& dist, double length,
                                            double max_diff) {
  std::vector<std::size_t> ends;
  const std::size_t n = dist.size();
  for (std::size_t start = 0; start < n; ++start) {
    const double target = dist[start] + length;
    const auto lower =
        std::lower_bound(dist.begin() + static_cast<std::ptrdiff_t>(start), dist.end(), target);
    std::size_t best = n;
    double best_error = max_diff;
    // Candidate below the target: the first index of the run holding the largest value < target.
    if (lower != dist.begin() + static_cast<std::ptrdiff_t>(start)) {
      const double below = *(lower - 1);
      auto run_start =
          std::lower_bound(dist.begin() + static_cast<std::ptrdiff_t>(start), lower, below);
      const double e = std::abs(below - target);
      if (e < best_error) {
        best_error = e;
        best = static_cast<std::size_t>(run_start - dist.begin());
      }
    }
    if (lower != dist.end()) {
      const double e = std::abs(*lower - target);
      if (e < best_error) best = static_cast<std::size_t>(lower - dist.begin());
    }
    if (best != n) ends.push_back(best);
  }
  return ends;
}

}  // namespace

RpgResult compute_rpg_relative(const Trajectory& gt_in, const Trajectory& est_in,
                               const RpgOptions& options) {
  const std::size_t n = common_length(gt_in, est_in);
  Trajectory gt, est;
  gt.poses.assign(gt_in.poses.begin(), gt_in.poses.begin() + static_cast<std::ptrdiff_t>(n));
  est.poses.assign(est_in.poses.begin(), est_in.poses.begin() + static_cast<std::ptrdiff_t>(n));

  RpgResult result;
  result.align = options.align;
  if (n >= 2) result.scale = fit_alignment(gt, est, options.align, n).scale;
  const std::vector<double> dist = path_distances(gt);
  result.path_length_m = dist.empty() ? 0.0 : dist.back();
  result.lengths_m = options.lengths_m.empty()
                         ? rpg_default_lengths(result.path_length_m, options.percentages)
                         : options.lengths_m;

  std::vector<double> all_pct, all_yaw;
  for (double length : result.lengths_m) {
    RpgLengthStats stats;
    stats.length_m = length;
    const std::vector<std::size_t> ends = comparison_indices(dist, length, 0.2 * length);
    std::vector<double> pct, yaw, trans;
    if (ends.size() >= 2) {  // the tool refuses fewer than two samples
      for (std::size_t k = 0; k < ends.size(); ++k) {
        const std::size_t a = k, b = ends[k];
        Pose3 est_rel = est.poses[a].inverse() * est.poses[b];
        est_rel.translation() *= result.scale;
        const Pose3 gt_rel = gt.poses[a].inverse() * gt.poses[b];
        const Pose3 error_c2 = gt_rel.inverse() * est_rel;
        const Eigen::Matrix3d r_c2 = est.poses[b].linear();
        const Eigen::Matrix3d r_err_w = r_c2 * error_c2.linear() * r_c2.transpose();
        const double t_norm = error_c2.translation().norm();  // rotation keeps the norm
        trans.push_back(t_norm);
        pct.push_back(t_norm / length * 100.0);
        yaw.push_back(std::abs(std::atan2(r_err_w(1, 0), r_err_w(0, 0))) * 180.0 / M_PI);
      }
    }
    stats.segments = pct.size();
    stats.trans_pct_mean = mean_of(pct);
    stats.trans_pct_median = median_of(pct);
    stats.yaw_deg_mean = mean_of(yaw);
    stats.yaw_deg_median = median_of(yaw);
    stats.trans_m_mean = mean_of(trans);
    all_pct.insert(all_pct.end(), pct.begin(), pct.end());
    all_yaw.insert(all_yaw.end(), yaw.begin(), yaw.end());
    result.per_length.push_back(stats);
  }
  result.trans_pct_mean = mean_of(all_pct);
  result.trans_pct_median = median_of(all_pct);
  result.yaw_deg_mean = mean_of(all_yaw);
  result.yaw_deg_median = median_of(all_yaw);
  return result;
}

}  // namespace rall::metrics
