#include "rall/metrics/rpe.hpp"

#include <cmath>
#include <vector>

#include "rall/metrics/stats.hpp"

namespace rall::metrics {

RpeResult compute_rpe(const Trajectory& gt, const Trajectory& est, std::size_t delta_frames) {
  const std::size_t n = common_length(gt, est);
  if (delta_frames == 0) delta_frames = 1;
  std::vector<double> trans, rot;
  for (std::size_t i = 0; i + delta_frames < n; ++i) {
    const std::size_t j = i + delta_frames;
    const Eigen::Matrix4d error =
        relative_motion_error(gt.poses[i], gt.poses[j], est.poses[i], est.poses[j]);
    trans.push_back(error.topRightCorner<3, 1>().norm());
    rot.push_back(rotation_angle(error.topLeftCorner<3, 3>()) * 180.0 / M_PI);
  }
  RpeResult r;
  r.pairs = trans.size();
  r.trans_mean_m = mean_of(trans);
  r.trans_std_m = std_of(trans);
  r.trans_rmse_m = rmse_of(trans);
  r.rot_mean_deg = mean_of(rot);
  r.rot_std_deg = std_of(rot);
  r.rot_rmse_deg = rmse_of(rot);
  return r;
}

}  // namespace rall::metrics
