#include "rall/core/odometry/odometry_guards.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rall::core {

void validate(const OdometryGuardParams& p) {
  auto fail = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("odometry parameter 'guards." + key + "': " + what);
  };
  if (!(p.near_range_m >= 0)) fail("near_range_m", "must be >= 0");
  if (!(p.max_near_fraction >= 0 && p.max_near_fraction <= 1))
    fail("max_near_fraction", "must be in [0, 1]");
  if (p.min_features < 0) fail("min_features", "must be >= 0");
  if (p.restart_after_rejections < 0) fail("restart_after_rejections", "must be >= 0");
  if (!(p.max_step_sigma_m > 0)) fail("max_step_sigma_m", "must be > 0");
  if (!(p.near_blind_inlier_fraction >= 0 && p.near_blind_inlier_fraction <= 1))
    fail("near_blind_inlier_fraction", "must be in [0, 1]");
  if (!(p.min_inlier_fraction >= 0 && p.min_inlier_fraction <= 1))
    fail("min_inlier_fraction", "must be in [0, 1]");
  if (!(p.informative_near_fraction >= 0 && p.informative_near_fraction <= 1))
    fail("informative_near_fraction", "must be in [0, 1]");
  if (!(p.max_forward_change_m > 0)) fail("max_forward_change_m", "must be > 0");
  if (!(p.max_lateral_change_m > 0)) fail("max_lateral_change_m", "must be > 0");
  if (!(p.max_yaw_change_rad > 0)) fail("max_yaw_change_deg", "must be > 0");
}

double near_return_fraction(const PolarScan& sweep, double near_range_m) {
  const cv::Mat& m = sweep.intensities;
  if (m.empty() || m.type() != CV_8UC1 || !(sweep.range_res_m > 0)) return 1.0;
  // Bin j's centre lies at (j + 0.5) * res.
  const int near_bins = static_cast<int>(std::ceil(near_range_m / sweep.range_res_m - 0.5));
  int near = 0;
  for (int r = 0; r < m.rows; ++r) {
    const uint8_t* row = m.ptr<uint8_t>(r);
    int best = 0;
    for (int c = 1; c < m.cols; ++c)
      if (row[c] > row[best]) best = c;
    near += row[best] == 0 || best < near_bins;
  }
  return m.rows > 0 ? static_cast<double>(near) / m.rows : 1.0;
}

bool degenerate_scan(double near_fraction, int features, const OdometryGuardParams& p) {
  return near_fraction > p.max_near_fraction || features < p.min_features;
}

bool near_blinded(double near_fraction, const OdometryGuardParams& p) {
  return near_fraction > p.max_near_fraction;
}

bool informative_scan(double near_fraction, const OdometryGuardParams& p) {
  return near_fraction <= p.informative_near_fraction;
}

bool poor_match(int inliers, int features, const OdometryGuardParams& p) {
  return inliers < p.min_inlier_fraction * features;
}

bool implausible_step(const Pose2& step, const Pose2& reference, int frames,
                      const OdometryGuardParams& p) {
  const double k = std::max(1, frames);
  return std::abs(step.x - reference.x) > k * p.max_forward_change_m ||
         std::abs(step.y - reference.y) > k * p.max_lateral_change_m ||
         std::abs(wrap_angle(step.theta - reference.theta)) > k * p.max_yaw_change_rad;
}

}  // namespace rall::core
