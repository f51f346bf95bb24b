#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "error_of.hpp"
#include "rall/base/input_error.hpp"
#include "rall/metrics/trajectory_io.hpp"

namespace fs = std::filesystem;
using namespace rall::metrics;

using rall::test::error_of;

namespace {

fs::path temp_file(const std::string& name, const std::string& content) {
  const fs::path dir = fs::temp_directory_path() / "rall_test_io";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << content;
  return path;
}

}  // namespace

TEST(TrajectoryIo, RallRoundTrip) {
  Trajectory t;
  t.poses = {pose_from_xytheta(1.5, -2.25, 0.3), pose_from_xytheta(353050.667786, 4026061.6, -3.1)};
  const fs::path path = fs::temp_directory_path() / "rall_test_io" / "rt_rall.txt";
  write_trajectory(path, t, TrajectoryFormat::kRall);
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  const Trajectory back = read_trajectory(path, TrajectoryFormat::kRall);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_NEAR(back.poses[1].translation().x(), 353050.667786, 1e-6);
  EXPECT_NEAR(yaw_of(back.poses[1]), -3.1, 1e-12);
  EXPECT_NEAR(yaw_of(back.poses[0]), 0.3, 1e-12);
}

TEST(TrajectoryIo, KittiKeepsFullSe3) {
  Trajectory t;
  Pose3 p = Pose3::Identity();
  p.linear() = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()) *
                Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()))
                   .toRotationMatrix();
  p.translation() = Eigen::Vector3d(1, 2, 3);
  t.poses = {p};
  const fs::path path = fs::temp_directory_path() / "rall_test_io" / "rt_kitti.txt";
  write_trajectory(path, t, TrajectoryFormat::kKitti);
  EXPECT_EQ(detect_trajectory_format(path), TrajectoryFormat::kKitti);
  const Trajectory back = read_trajectory(path, TrajectoryFormat::kKitti);
  EXPECT_TRUE(back.poses[0].matrix().isApprox(p.matrix(), 1e-12));
  EXPECT_NEAR(back.poses[0].translation().z(), 3.0, 1e-12);
}

TEST(TrajectoryIo, TumQuaternionOrderIsXyzw) {
  // 90 degrees about z: qz = qw = sqrt(0.5).
  const fs::path path = temp_file(
      "tum.txt", "# t x y z qx qy qz qw\n12.5 1 2 0 0 0 0.7071067811865476 0.7071067811865476\n");
  EXPECT_EQ(detect_trajectory_format(path), TrajectoryFormat::kTum);
  const Trajectory t = read_trajectory(path, TrajectoryFormat::kTum);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_NEAR(yaw_of(t.poses[0]), M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(t.stamps_s[0], 12.5);
}

TEST(TrajectoryIo, ThreeColumnsNeedAnExplicitFormat) {
  const fs::path path = temp_file("three.txt", "1 2 3\n");
  const std::string message = error_of([&] { detect_trajectory_format(path); });
  EXPECT_NE(message.find("--format"), std::string::npos) << message;
}

TEST(TrajectoryIo, MalformedLineNamesFileAndLine) {
  const fs::path path = temp_file("bad.txt", "1 2 3\n4 5 6\n7 8\n");
  const std::string message = error_of([&] { read_trajectory(path, TrajectoryFormat::kRall); });
  EXPECT_NE(message.find("bad.txt:3"), std::string::npos) << message;
  EXPECT_NE(message.find("expected 3 numbers"), std::string::npos) << message;
}

TEST(TrajectoryIo, NanAndGarbageAreRejected) {
  const fs::path nan_path = temp_file("nan.txt", "1 2 3\nnan 5 6\n");
  std::string message = error_of([&] { read_trajectory(nan_path, TrajectoryFormat::kRall); });
  EXPECT_NE(message.find("nan.txt:2"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
  const fs::path inf_path = temp_file("inf.txt", "1 inf 3\n");
  EXPECT_THROW(read_trajectory(inf_path, TrajectoryFormat::kRall), rall::base::InputError);
  const fs::path garbage = temp_file("garbage.txt", "1 2 x3\n");
  message = error_of([&] { read_trajectory(garbage, TrajectoryFormat::kRall); });
  EXPECT_NE(message.find("'x3'"), std::string::npos) << message;
}

TEST(TrajectoryIo, MissingAndEmptyFiles) {
  std::string message =
      error_of([] { read_trajectory("/nonexistent/traj.txt", TrajectoryFormat::kRall); });
  EXPECT_NE(message.find("/nonexistent/traj.txt"), std::string::npos) << message;
  const fs::path empty = temp_file("empty.txt", "\n\n");
  EXPECT_THROW(read_trajectory(empty, TrajectoryFormat::kRall), rall::base::InputError);
}

TEST(TrajectoryIo, RelativeOdometryIntegratesInTheBodyFrame) {
  const fs::path path = temp_file("odom.txt", "1 0 1.5707963267948966\n1 0 0\n0 2 0\n");
  const auto steps = read_odometry_steps(path);
  const Trajectory t = integrate_odometry(pose_from_xytheta(10, 20, 0), steps);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_NEAR(t.poses[1].translation().x(), 11, 1e-12);
  EXPECT_NEAR(t.poses[1].translation().y(), 20, 1e-12);
  EXPECT_NEAR(t.poses[2].translation().x(), 11, 1e-12);  // facing +y now
  EXPECT_NEAR(t.poses[2].translation().y(), 21, 1e-12);
  EXPECT_NEAR(t.poses[3].translation().x(), 9, 1e-12);  // body +y is world -x
  EXPECT_NEAR(t.poses[3].translation().y(), 21, 1e-12);
  EXPECT_THROW(read_trajectory(path, TrajectoryFormat::kRallRel), std::invalid_argument);
}

TEST(TrajectoryIo, RelativeWriteInvertsIntegration) {
  Trajectory t;
  t.poses = {pose_from_xytheta(0, 0, 0.5), pose_from_xytheta(1, 1, 0.7),
             pose_from_xytheta(1, 3, -2.9)};
  const fs::path path = fs::temp_directory_path() / "rall_test_io" / "rel.txt";
  write_trajectory(path, t, TrajectoryFormat::kRallRel);
  const Trajectory back = integrate_odometry(t.poses[0], read_odometry_steps(path));
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR((back.poses[i].translation() - t.poses[i].translation()).norm(), 0, 1e-9);
    EXPECT_NEAR(wrap_angle(yaw_of(back.poses[i]) - yaw_of(t.poses[i])), 0, 1e-9);
  }
}

TEST(TrajectoryIo, CovariancesRoundTripAndMustBeSymmetric) {
  std::vector<Cov3> covs = {Eigen::Vector3d(1, 2, 3).asDiagonal()};
  covs[0](0, 1) = covs[0](1, 0) = 0.5;
  const fs::path path = fs::temp_directory_path() / "rall_test_io" / "cov.txt";
  write_covariances(path, covs);
  const auto back = read_covariances(path);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(back[0].isApprox(covs[0]));
  const fs::path asym = temp_file("asym.txt", "1 0.5 0 0 1 0 0 0 1\n");
  const std::string message = error_of([&] { read_covariances(asym); });
  EXPECT_NE(message.find("asym.txt:1"), std::string::npos) << message;
  const fs::path short_row = temp_file("short_cov.txt", "1 0 0 0 1 0 0 0\n");
  EXPECT_THROW(read_covariances(short_row), rall::base::InputError);
}

TEST(TrajectoryIo, WrapAngle) {
  EXPECT_DOUBLE_EQ(wrap_angle(M_PI), M_PI);
  EXPECT_DOUBLE_EQ(wrap_angle(-M_PI), M_PI);
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(2 * M_PI + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI - 0.1), M_PI - 0.1, 1e-12);
}
