#pragma once
// Test fixture: GT drives 1 m steps along x; the estimate scales every step and turns a
// constant amount per frame, so drift figures can be computed by hand.
#include <cmath>

#include "rall/metrics/trajectory.hpp"

namespace rall::metrics::test {

inline void straight_track(int n, double scale, double yaw_per_frame_rad, Trajectory& gt,
                           Trajectory& est) {
  double x = 0, y = 0, th = 0;
  for (int i = 0; i < n; ++i) {
    gt.poses.push_back(pose_from_xytheta(i, 0, 0));
    est.poses.push_back(pose_from_xytheta(x, y, th));
    x += scale * std::cos(th);
    y += scale * std::sin(th);
    th += yaw_per_frame_rad;
  }
}

}  // namespace rall::metrics::test
