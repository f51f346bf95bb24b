// The odometry's own failure tests (odometry_guards.hpp): the scan tests, the plausibility of a
// step, and what RadarOdometry does with a sweep from inside structure, a jump, a missing sweep
// and a run of failed matches.
#include <gtest/gtest.h>

#include <cmath>

#include "polar_sweep.hpp"
#include "rall/core/odometry/odometry_guards.hpp"
#include "rall/core/odometry/radar_odometry.hpp"
#include "synthetic_sweeps.hpp"

namespace {

using namespace rall;
using namespace rall::test::sweeps;

core::PolarScan sweep_at(const std::vector<Eigen::Vector2d>& world, const Pose2& mid,
                         const Pose2& step, uint64_t seed) {
  std::vector<double> azimuths;
  const cv::Mat image = render_sweep(world, kCts350x, mid, step, false, azimuths, seed);
  return test::polar_sweep(image, azimuths, kCts350x.res_m, false);
}

// Every azimuth's strongest return within a metre; `beyond` false: nothing comes back past 3 m
// (the sensor inside a wall), true: the far structure still does (canopy around the sensor).
core::PolarScan walled_in(core::PolarScan scan, bool beyond) {
  scan.intensities = scan.intensities.clone();
  const int near_bin = static_cast<int>(0.6 / scan.range_res_m);
  const int far_bin = static_cast<int>(3.0 / scan.range_res_m);
  if (!beyond) scan.intensities.colRange(far_bin, scan.intensities.cols).setTo(0);
  for (int r = 0; r < scan.intensities.rows; ++r) scan.intensities.at<uint8_t>(r, near_bin) = 255;
  return scan;
}

}  // namespace

TEST(OdometryGuards, NearReturnFractionCountsAzimuthsWhoseStrongestBinIsNear) {
  cv::Mat image(10, 200, CV_8UC1, cv::Scalar(10));
  for (int r = 0; r < 10; ++r) image.at<uint8_t>(r, r < 3 ? 20 : 150) = 200;  // 0.5 m, 5 m
  image.row(9).setTo(0);                                                      // nothing back
  const core::PolarScan scan = test::polar_sweep(image, std::vector<double>(10, 0.0), 0.025, false);
  // Rows 0-2 peak at bin 20 (0.51 m), row 9 is empty: 4 of 10 near within 2 m.
  EXPECT_DOUBLE_EQ(core::near_return_fraction(scan, 2.0), 0.4);
  EXPECT_DOUBLE_EQ(core::near_return_fraction(scan, 0.5), 0.1);  // bin 20's centre is 0.5125 m
  EXPECT_DOUBLE_EQ(core::near_return_fraction(scan, 3.0), 0.4);
  EXPECT_DOUBLE_EQ(core::near_return_fraction(scan, 4.0), 1.0);  // bin 150's centre is 3.76 m
  const core::OdometryGuardParams g;
  EXPECT_TRUE(core::degenerate_scan(0.6, 500, g));
  EXPECT_FALSE(core::degenerate_scan(0.4, 500, g));
  EXPECT_TRUE(core::degenerate_scan(0.0, g.min_features - 1, g));
  EXPECT_TRUE(core::poor_match(29, 100, g));
  EXPECT_FALSE(core::poor_match(31, 100, g));
}

TEST(OdometryGuards, TheAllowedChangeGrowsWithTheFramesSinceTheReference) {
  const core::OdometryGuardParams g;
  const Pose2 reference{2.0, 0.0, 0.0};
  EXPECT_FALSE(core::implausible_step({0.0, 0.0, 0.0}, reference, 1, g));  // a frame's glitch
  EXPECT_FALSE(core::implausible_step({5.9, 0.0, 0.0}, reference, 1, g));
  EXPECT_TRUE(core::implausible_step({6.1, 0.0, 0.0}, reference, 1, g));
  EXPECT_FALSE(core::implausible_step({6.1, 0.0, 0.0}, reference, 2, g));
  EXPECT_TRUE(core::implausible_step({2.0, 1.1, 0.0}, reference, 1, g));
  EXPECT_TRUE(core::implausible_step({2.0, 0.0, 8.5 * kDeg}, reference, 1, g));
  EXPECT_FALSE(core::implausible_step({2.0, 0.0, 8.5 * kDeg}, reference, 2, g));
  core::OdometryGuardParams bad;
  bad.max_near_fraction = 1.5;
  EXPECT_THROW(core::validate(bad), std::invalid_argument);
}

TEST(RadarOdometry, ASweepFromInsideStructureIsRejectedAndTheNextIsMatchedAsBefore) {
  const auto world = synthetic_world();
  const Pose2 step{1.5, 0.0, 1.0 * kDeg};
  core::RadarOdometry odometry;
  Pose2 mid{};
  for (int k = 0; k < 3; ++k, mid = core::compose(mid, step))
    ASSERT_FALSE(core::is_rejected(odometry.process(sweep_at(world, mid, step, 30 + k)).status));
  const core::OdometryStep inside =
      odometry.process(walled_in(sweep_at(world, mid, step, 40), false));
  mid = core::compose(mid, step);
  EXPECT_EQ(inside.status, core::OdometryStatus::kDegenerate);
  EXPECT_GT(inside.near_return_fraction, 0.99);
  EXPECT_FALSE(inside.keyframe);
  EXPECT_NEAR(inside.step.x, step.x, 0.03);  // constant velocity
  EXPECT_DOUBLE_EQ(inside.covariance(0, 0), 1.0);
  const core::OdometryStep after = odometry.process(sweep_at(world, mid, step, 41));
  EXPECT_FALSE(core::is_rejected(after.status)) << core::to_string(after.status);
  EXPECT_NEAR(after.step.x, step.x, 0.05);
  EXPECT_NEAR(after.step.theta, step.theta, 0.2 * kDeg);
  EXPECT_NEAR(odometry.pose().x, core::compose(mid, Pose2{}).x, 0.15);
  // Blinded at the sensor but with the far structure intact: the strong match is kept.
  mid = core::compose(mid, step);
  const core::OdometryStep canopy =
      odometry.process(walled_in(sweep_at(world, mid, step, 42), true));
  EXPECT_GT(canopy.near_return_fraction, 0.99);
  EXPECT_FALSE(core::is_rejected(canopy.status)) << core::to_string(canopy.status);
  EXPECT_NEAR(canopy.step.x, step.x, 0.05);
}

TEST(RadarOdometry, AJumpIsImplausibleAndAMissingSweepIsBridged) {
  const auto world = synthetic_world();
  const Pose2 step{1.5, 0.0, 0.5 * kDeg};
  core::RadarOdometry odometry;
  Pose2 mid{};
  for (int k = 0; k < 3; ++k, mid = core::compose(mid, step))
    odometry.process(sweep_at(world, mid, step, 50 + k));
  // The vehicle cannot move 6 m further in one frame than in the last.
  const Pose2 jumped = core::compose(mid, {6.0, 0.0, 0.0});
  const core::OdometryStep jump = odometry.process(sweep_at(world, jumped, step, 60));
  EXPECT_EQ(jump.status, core::OdometryStatus::kImplausible);
  EXPECT_NEAR(jump.step.x, step.x, 0.03);
  EXPECT_FALSE(jump.keyframe);
  mid = core::compose(mid, step);
  // No sweep: the prediction, and the next sweep is matched against the local map as it was.
  const core::OdometryStep missing = odometry.bridge();
  EXPECT_EQ(missing.status, core::OdometryStatus::kNoScan);
  EXPECT_NEAR(missing.step.x, step.x, 0.03);
  mid = core::compose(mid, step);
  const core::OdometryStep back = odometry.process(sweep_at(world, mid, step, 61));
  EXPECT_FALSE(core::is_rejected(back.status)) << core::to_string(back.status);
  EXPECT_NEAR(back.step.x, step.x, 0.05);
  EXPECT_THROW(core::RadarOdometry().bridge(), std::logic_error);
  EXPECT_EQ(core::odometry_status_from_name("implausible"), core::OdometryStatus::kImplausible);
  EXPECT_THROW(core::odometry_status_from_name("fine"), std::invalid_argument);
}

TEST(RadarOdometry, ARunOfFailedMatchesRestartsTheLocalMapFromAGoodSweep) {
  const auto world = synthetic_world();
  const Pose2 step{1.5, 0.0, 0.0};
  core::RadarOdometry odometry;
  Pose2 mid{};
  for (int k = 0; k < 2; ++k, mid = core::compose(mid, step))
    odometry.process(sweep_at(world, mid, step, 70 + k));
  // A world the local map has never seen: every match fails until the map restarts.
  std::vector<Eigen::Vector2d> other = world;
  for (Eigen::Vector2d& p : other) p = Eigen::Vector2d(-p.y() + 7.0, p.x() - 3.0);
  bool restarted = false;
  int k = 0;
  for (; k < 6 && !restarted; ++k, mid = core::compose(mid, step)) {
    const core::OdometryStep s = odometry.process(sweep_at(other, mid, step, 80 + k));
    EXPECT_TRUE(core::is_rejected(s.status)) << k;
    restarted = s.restarted;
  }
  ASSERT_TRUE(restarted);
  EXPECT_EQ(k, core::OdometryGuardParams{}.restart_after_rejections);
  const core::OdometryStep s = odometry.process(sweep_at(other, mid, step, 90));
  EXPECT_FALSE(core::is_rejected(s.status)) << core::to_string(s.status);
  EXPECT_NEAR(s.step.x, step.x, 0.05);
}
