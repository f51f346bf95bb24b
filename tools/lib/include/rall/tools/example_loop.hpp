#pragma once
// The built-in example of the main job until the simulator exists: a generated city-block loop
// driven at radar rate, and an odometry with a known scale error, heading bias and seeded noise,
// dead-reckoned with its propagated covariance.
#include <vector>

#include "rall/metrics/trajectory.hpp"

namespace rall::tools {

struct ExampleLoopConfig {
  double block_x_m = 420.0, block_y_m = 260.0, corner_radius_m = 25.0;
  int laps = 2;
  double speed_m_per_s = 6.0, rate_hz = 4.0;
  double odom_scale_error = 0.015;            // odometry reports 1.5 % too much travel
  double odom_yaw_bias_deg_per_frame = 0.01;  // and turns slightly left every frame
  double odom_sigma_m = 0.02, odom_sigma_deg = 0.05;
  unsigned seed = 7;
};

struct ExampleLoop {
  metrics::Trajectory gt, est;
  std::vector<metrics::Cov3> covariances;  // of est, from the odometry noise (bias not modelled)
};

ExampleLoop make_example_loop(const ExampleLoopConfig& config);

}  // namespace rall::tools
