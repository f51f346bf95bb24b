// Joining RobotCar GT radar odometry to scans, and its y-right -> y-left conversion.
#include <gtest/gtest.h>

#include <cmath>

#include "radar_fixtures.hpp"
#include "rall/datasets/robotcar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall::datasets;

TEST(RobotCarOdometry, TenRelativePosesJoinTheElevenSampleScans) {
  RALL_REQUIRE_SHARED_DATA(dir, "robotcar-sample");
  const auto rows = read_robotcar_radar_odometry(dir / "gt" / "radar_odometry.csv");
  EXPECT_EQ(rows.size(), 2249u);
  std::vector<int64_t> stamps;
  for (const RobotCarStamp& s : read_robotcar_timestamps(dir / "radar.timestamps")) {
    stamps.push_back(s.stamp_us);
  }
  const rall::core::Pose2 start{100.0, -50.0, 0.5};
  const RobotCarTrajectory trajectory = integrate_robotcar_odometry(rows, stamps, start);
  EXPECT_EQ(trajectory.joined, 10u);
  ASSERT_EQ(trajectory.poses.size(), 11u);
  EXPECT_EQ(trajectory.stamps_us, stamps);
  EXPECT_DOUBLE_EQ(trajectory.poses.front().x, start.x);
  // The car drives forward at ~9 m/s: each step is ~1.5..2.5 m along its heading.
  double path = 0.0;
  for (std::size_t i = 1; i < trajectory.poses.size(); ++i) {
    const auto step = rall::core::between(trajectory.poses[i - 1], trajectory.poses[i]);
    EXPECT_GT(step.x, 1.0);
    EXPECT_LT(std::abs(step.y), 0.1);
    path += std::hypot(step.x, step.y);
  }
  EXPECT_NEAR(path, 20.0, 3.0);

  const auto metrics_trajectory = to_metrics_trajectory(trajectory);
  ASSERT_EQ(metrics_trajectory.size(), 11u);
  // Stamped at the sweeps' middles: the first scan's name + 125 ms, within 3 ms of the mid-sweep
  // time the csv itself gives that scan (its source_timestamp column).
  EXPECT_NEAR(metrics_trajectory.stamps_s.front(), 1547131046.478776, 1e-6);
  EXPECT_NEAR(metrics_trajectory.stamps_s.front(), 1547131046.480034, 3e-3);
}

TEST(RobotCarOdometry, RightwardMotionBecomesNegativeY) {
  rall::test::ScratchDir tmp;
  // Columns in another order than the dataset's: the header decides.
  rall::test::write_text(tmp / "odo.csv",
                         "destination_radar_timestamp,yaw,x,source_radar_timestamp,y,z\n"
                         "100,0.1,2.0,200,1.0,0\n"
                         "200,0.0,1.0,300,0.0,0\n");
  const auto rows = read_robotcar_radar_odometry(tmp / "odo.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].source_us, 200);
  EXPECT_EQ(rows[0].destination_us, 100);

  // +1 m to the right and +0.1 rad clockwise in the dataset = -1 m left, -0.1 rad CCW here.
  const rall::core::Pose2 step = robotcar_to_project_frame(rows[0]);
  EXPECT_DOUBLE_EQ(step.x, 2.0);
  EXPECT_DOUBLE_EQ(step.y, -1.0);
  EXPECT_DOUBLE_EQ(step.theta, -0.1);

  const RobotCarTrajectory t = integrate_robotcar_odometry(rows, {100, 200, 300});
  ASSERT_EQ(t.poses.size(), 3u);
  EXPECT_DOUBLE_EQ(t.poses[1].y, -1.0);
  // The second step is 1 m forward in frame 1, which is turned -0.1 rad.
  EXPECT_NEAR(t.poses[2].x, 2.0 + std::cos(-0.1), 1e-12);
  EXPECT_NEAR(t.poses[2].y, -1.0 + std::sin(-0.1), 1e-12);
}

TEST(RobotCarOdometry, StopsAtTheFirstScanPairNoRowJoins) {
  const std::vector<RobotCarOdometryRow> rows = {{200, 100, 1.0, 0.0, 0.0},
                                                 {400, 300, 1.0, 0.0, 0.0}};
  const RobotCarTrajectory t = integrate_robotcar_odometry(rows, {100, 200, 300, 400});
  EXPECT_EQ(t.joined, 1u);
  EXPECT_EQ(t.poses.size(), 2u);
  EXPECT_THROW(integrate_robotcar_odometry(rows, {100, 300, 200}), std::invalid_argument);
}

}  // namespace
