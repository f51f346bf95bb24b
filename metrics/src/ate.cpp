#include "rall/metrics/ate.hpp"

#include <algorithm>
#include <cmath>

#include "rall/metrics/stats.hpp"

namespace rall::metrics {

AteErrors ate_errors(const Trajectory& gt, const Trajectory& est, Alignment align) {
  const std::size_t n = common_length(gt, est);
  Trajectory prefix;
  prefix.poses.assign(est.poses.begin(), est.poses.begin() + static_cast<std::ptrdiff_t>(n));
  const Trajectory aligned = apply_alignment(prefix, fit_alignment(gt, est, align, n));
  AteErrors errors;
  errors.trans_m.reserve(n);
  errors.rot_deg.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    errors.trans_m.push_back((gt.poses[i].translation() - aligned.poses[i].translation()).norm());
    const Eigen::Matrix3d delta = gt.poses[i].linear().transpose() * aligned.poses[i].linear();
    errors.rot_deg.push_back(rotation_angle(delta) * 180.0 / M_PI);
  }
  return errors;
}

AteResult summarize_ate(const AteErrors& errors, Alignment align) {
  AteResult r;
  r.align = align;
  r.frames = errors.trans_m.size();
  r.trans_rmse_m = rmse_of(errors.trans_m);
  r.trans_median_m = median_of(errors.trans_m);
  r.trans_mean_m = mean_of(errors.trans_m);
  r.trans_max_m = errors.trans_m.empty()
                      ? 0.0
                      : *std::max_element(errors.trans_m.begin(), errors.trans_m.end());
  r.rot_rmse_deg = rmse_of(errors.rot_deg);
  r.rot_median_deg = median_of(errors.rot_deg);
  r.rot_mean_deg = mean_of(errors.rot_deg);
  return r;
}

AteResult compute_ate(const Trajectory& gt, const Trajectory& est, Alignment align) {
  return summarize_ate(ate_errors(gt, est, align), align);
}

}  // namespace rall::metrics
