#include <gtest/gtest.h>

#include "rall/metrics/kitti_drift.hpp"
#include "rall/metrics/nees.hpp"
#include "rall/tools/example_loop.hpp"

using namespace rall::tools;

TEST(ExampleLoop, IsAClosedLoopOfTheConfiguredLength) {
  ExampleLoopConfig config;
  config.laps = 1;
  const ExampleLoop loop = make_example_loop(config);
  const double perimeter = 2 * (config.block_x_m - 2 * config.corner_radius_m) +
                           2 * (config.block_y_m - 2 * config.corner_radius_m) +
                           2 * M_PI * config.corner_radius_m;
  const auto dist = rall::metrics::path_distances(loop.gt);
  EXPECT_NEAR(dist.back(), perimeter, 2.0);
  EXPECT_LT((loop.gt.poses.back().translation() - loop.gt.poses.front().translation()).norm(), 2.0);
  EXPECT_EQ(loop.est.size(), loop.gt.size());
  EXPECT_EQ(loop.covariances.size(), loop.gt.size());
}

TEST(ExampleLoop, DriftMatchesTheInjectedScaleError) {
  ExampleLoopConfig config;
  config.odom_yaw_bias_deg_per_frame = 0.0;
  config.odom_sigma_m = 0.0;
  config.odom_sigma_deg = 0.0;
  // A large block: 100 m segments are almost all straight, where the drift is the scale error
  // (on curves the chord is shorter than the path, and so is the error).
  config.block_x_m = config.block_y_m = 2000.0;
  config.laps = 1;
  const ExampleLoop loop = make_example_loop(config);
  const auto kitti = rall::metrics::compute_kitti_drift(loop.gt, loop.est, {100});
  EXPECT_NEAR(kitti.trans_pct, 100 * config.odom_scale_error, 0.05);
  EXPECT_NEAR(kitti.rot_deg_per_m, 0.0, 1e-6);
}

TEST(ExampleLoop, NoiseOnlyOdometryIsConsistent) {
  ExampleLoopConfig config;
  config.odom_scale_error = 0.0;
  config.odom_yaw_bias_deg_per_frame = 0.0;
  const ExampleLoop loop = make_example_loop(config);
  const auto nees = rall::metrics::compute_nees(loop.gt, loop.est, loop.covariances);
  // A single noisy run: NEES is strongly correlated over time, so only a loose check.
  EXPECT_GT(nees.mean, 0.3);
  EXPECT_LT(nees.mean, 12.0);
}

TEST(ExampleLoop, SameSeedSameBytes) {
  ExampleLoopConfig config;
  const ExampleLoop a = make_example_loop(config), b = make_example_loop(config);
  ASSERT_EQ(a.est.size(), b.est.size());
  for (std::size_t i = 0; i < a.est.size(); i += 97)
    EXPECT_EQ(a.est.poses[i].matrix(), b.est.poses[i].matrix());
}
