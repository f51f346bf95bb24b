#include "rall/metrics/report.hpp"

#include <cmath>

#include <string>

namespace rall::metrics {

using nlohmann::json;

json to_json(const AteResult& r) {
  return {{"align", alignment_name(r.align)}, {"frames", r.frames},
          {"trans_rmse_m", r.trans_rmse_m},   {"trans_median_m", r.trans_median_m},
          {"trans_mean_m", r.trans_mean_m},   {"trans_max_m", r.trans_max_m},
          {"rot_rmse_deg", r.rot_rmse_deg},   {"rot_median_deg", r.rot_median_deg},
          {"rot_mean_deg", r.rot_mean_deg}};
}

json to_json(const KittiResult& r) {
  json per_length = json::object();
  for (const auto& [length, stats] : r.per_length) {
    per_length[std::to_string(length)] = {{"trans_pct", stats.trans_pct},
                                          {"rot_deg_per_100m", stats.rot_deg_per_100m},
                                          {"segments", stats.segments}};
  }
  return {{"trans_pct", r.trans_pct},
          {"rot_deg_per_m", r.rot_deg_per_m},
          {"rot_deg_per_100m", r.rot_deg_per_100m},
          {"segments", r.segments},
          {"per_length", per_length}};
}

json to_json(const RpgResult& r) {
  json per_length = json::array();
  for (const RpgLengthStats& s : r.per_length) {
    per_length.push_back({{"length_m", s.length_m},
                          {"segments", s.segments},
                          {"trans_pct_mean", s.trans_pct_mean},
                          {"trans_pct_median", s.trans_pct_median},
                          {"yaw_deg_mean", s.yaw_deg_mean},
                          {"yaw_deg_median", s.yaw_deg_median},
                          {"trans_m_mean", s.trans_m_mean}});
  }
  return {{"align", alignment_name(r.align)},
          {"scale", r.scale},
          {"path_length_m", r.path_length_m},
          {"lengths_m", r.lengths_m},
          {"trans_pct_mean", r.trans_pct_mean},
          {"trans_pct_median", r.trans_pct_median},
          {"yaw_deg_mean", r.yaw_deg_mean},
          {"yaw_deg_median", r.yaw_deg_median},
          {"per_length", per_length}};
}

json to_json(const RpeResult& r) {
  json j = {{"pairs", r.pairs},
            {"delta", r.options.delta},
            {"delta_unit", rpe_unit_name(r.options.unit)},
            {"all_pairs", r.options.all_pairs},
            {"trans_mean_m", r.trans_mean_m},
            {"trans_std_m", r.trans_std_m},
            {"trans_rmse_m", r.trans_rmse_m},
            {"rot_mean_deg", r.rot_mean_deg},
            {"rot_std_deg", r.rot_std_deg},
            {"rot_rmse_deg", r.rot_rmse_deg}};
  if (r.options.unit == RpeUnit::kFrames) j["delta_frames"] = std::llround(r.options.delta);
  return j;
}

json to_json(const NeesResult& r) {
  return {{"frames", r.frames},
          {"mean", r.mean},
          {"median", r.median},
          {"frac_in_chi2_95", r.frac_in_chi2_95},
          {"chi2_95_bound", kChi2Dof3Quantile95}};
}

json to_json(const OffsetErrorResult& r) {
  return {{"samples", r.samples},
          {"x_mean_abs_m", r.x_mean_abs_m},
          {"y_mean_abs_m", r.y_mean_abs_m},
          {"theta_mean_abs_deg", r.theta_mean_abs_deg}};
}

TrajectoryEvaluation evaluate_trajectory_parts(const Trajectory& gt, const Trajectory& est,
                                               const std::optional<std::vector<Cov3>>& covariances,
                                               const EvaluationOptions& options) {
  TrajectoryEvaluation e;
  e.frames = common_length(gt, est);
  Trajectory gt_prefix;
  gt_prefix.poses.assign(gt.poses.begin(),
                         gt.poses.begin() + static_cast<std::ptrdiff_t>(e.frames));
  const std::vector<double> dist = path_distances(gt_prefix);
  e.length_m = dist.empty() ? 0.0 : dist.back();
  e.ate = ate_errors(gt, est, options.ate_align);
  e.kitti_segments =
      kitti_segment_errors(gt, est, options.kitti_lengths_m, options.kitti_step_frames);
  e.rpg = compute_rpg_relative(gt, est, options.rpg);
  e.rpe = compute_rpe(gt, est, options.rpe);
  if (covariances) e.nees = compute_nees(gt, est, *covariances);
  return e;
}

json to_json(const TrajectoryEvaluation& e, const EvaluationOptions& options) {
  json report = {{"frames", e.frames}, {"length_m", e.length_m}};
  report["ate"] = to_json(summarize_ate(e.ate, options.ate_align));
  report["kitti"] = to_json(summarize_kitti(e.kitti_segments, options.kitti_lengths_m));
  report["rpg"] = to_json(e.rpg);
  report["rpe"] = to_json(e.rpe);
  if (e.nees) report["nees"] = to_json(*e.nees);
  return report;
}

json evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                         const std::optional<std::vector<Cov3>>& covariances,
                         const EvaluationOptions& options) {
  return to_json(evaluate_trajectory_parts(gt, est, covariances, options), options);
}

}  // namespace rall::metrics
