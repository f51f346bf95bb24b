// The lidar map builder's inputs: its two binary sweep readers, the sensor extrinsics and the
// stamped pose files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "lidar_fixtures.hpp"
#include "radar_fixtures.hpp"
#include "rall/base/input_error.hpp"
#include "rall/datasets/lidar_cloud_io.hpp"
#include "rall/datasets/lidar_map_builder.hpp"

namespace {

using namespace rall::datasets;
using rall::base::InputError;
using rall::core::Pose2;
using rall::test::cloud_of;
using rall::test::ScratchDir;
using rall::test::write_text;

// float32 little-endian bytes, written independently of the library's writer.
std::string le_floats(const std::vector<float>& values) {
  std::string out;
  for (float v : values) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
  }
  return out;
}

// Expects `call` to throw InputError whose message names `file` and contains `what`.
template <typename F>
void expect_input_error(F call, const std::filesystem::path& file, const std::string& what) {
  try {
    call();
    ADD_FAILURE() << "no error for " << file;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
  }
}

// ---------------------------------------------------------------------------------------------
// Binary layouts

TEST(LidarCloudIo, RobotCarVelodyneIsPlanar) {
  ScratchDir tmp;
  // Three points: all x, then all y, all z, all intensities (the SDK's reshape to (4, N)).
  write_text(tmp / "1547131046353776.bin",
             le_floats({1, 2, 3, 10, 20, 30, -1, -2, -3, 100, 200, 250}));
  const LidarCloud cloud = read_robotcar_velodyne_bin(tmp / "1547131046353776.bin");
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3f(1, 10, -1));
  EXPECT_EQ(cloud.points.col(1), Eigen::Vector3f(2, 20, -2));
  EXPECT_EQ(cloud.points.col(2), Eigen::Vector3f(3, 30, -3));
  EXPECT_EQ(cloud.intensities, (std::vector<float>{100, 200, 250}));
  EXPECT_EQ(cloud.dropped_non_finite, 0u);
}

TEST(LidarCloudIo, MulRanOusterIsInterleaved) {
  ScratchDir tmp;
  write_text(tmp / "1564718976161407002.bin",
             le_floats({1, 10, -1, 100, 2, 20, -2, 200, 3, 30, -3, 250}));
  const LidarCloud cloud = read_mulran_ouster_bin(tmp / "1564718976161407002.bin");
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3f(1, 10, -1));
  EXPECT_EQ(cloud.points.col(2), Eigen::Vector3f(3, 30, -3));
  EXPECT_EQ(cloud.intensities, (std::vector<float>{100, 200, 250}));
  // The same bytes read as the other layout give other points.
  const LidarCloud planar =
      read_lidar_cloud(tmp / "1564718976161407002.bin", LidarFormat::kRobotCarVelodyne);
  EXPECT_EQ(planar.points.col(0), Eigen::Vector3f(1, 100, -2));  // x[0], y[0] = v[3], z[0] = v[6]
}

TEST(LidarCloudIo, WriterRoundTripsBothLayoutsByteForByte) {
  ScratchDir tmp;
  const LidarCloud cloud = cloud_of({{1.5, -2.25, 0.125}, {40.0, 3.0, -1.75}});
  write_lidar_cloud(tmp / "a.bin", cloud, LidarFormat::kRobotCarVelodyne);
  write_lidar_cloud(tmp / "b.bin", cloud, LidarFormat::kMulRanOuster);
  const std::vector<char> planar = rall::test::read_bytes(tmp / "a.bin");
  const std::vector<char> interleaved = rall::test::read_bytes(tmp / "b.bin");
  const std::string expect_planar = le_floats({1.5f, 40.0f, -2.25f, 3.0f, 0.125f, -1.75f, 0, 1});
  const std::string expect_interleaved =
      le_floats({1.5f, -2.25f, 0.125f, 0, 40.0f, 3.0f, -1.75f, 1});
  EXPECT_EQ(std::string(planar.begin(), planar.end()), expect_planar);
  EXPECT_EQ(std::string(interleaved.begin(), interleaved.end()), expect_interleaved);
  using Case = std::pair<const char*, LidarFormat>;
  for (const auto& [file, format] :
       {Case{"a.bin", LidarFormat::kRobotCarVelodyne}, Case{"b.bin", LidarFormat::kMulRanOuster}}) {
    const LidarCloud back = read_lidar_cloud(tmp / file, format);
    EXPECT_EQ(back.points, cloud.points) << file;
    EXPECT_EQ(back.intensities, cloud.intensities) << file;
  }
}

TEST(LidarCloudIo, NonFinitePointsAreSkippedAndCounted) {
  ScratchDir tmp;
  const float nan = std::nanf("");
  const float inf = INFINITY;
  write_text(tmp / "1.bin", le_floats({1, nan, 2, 5, 5, inf, 3, 3, 3, 7, 8, 9, 0, 0, 0, nan}));
  const LidarCloud cloud = read_mulran_ouster_bin(tmp / "1.bin");
  // The points are (1 nan 2 5), (5 inf 3 3), (3 7 8 9), (0 0 0 nan): only the third is finite
  // throughout, and a non-finite intensity drops its point too.
  ASSERT_EQ(cloud.size(), 1u);
  EXPECT_EQ(cloud.points.col(0), Eigen::Vector3f(3, 7, 8));
  EXPECT_EQ(cloud.intensities.front(), 9.0f);
  EXPECT_EQ(cloud.dropped_non_finite, 3u);

  write_text(tmp / "2.bin", le_floats({nan, 0, 0, 0}));
  expect_input_error([&] { read_mulran_ouster_bin(tmp / "2.bin"); }, tmp / "2.bin", "non-finite");
}

TEST(LidarCloudIo, MalformedFilesNameTheFileAndWhatWasExpected) {
  ScratchDir tmp;
  expect_input_error([&] { read_robotcar_velodyne_bin(tmp / "missing.bin"); }, tmp / "missing.bin",
                     "missing");
  write_text(tmp / "empty.bin", "");
  expect_input_error([&] { read_mulran_ouster_bin(tmp / "empty.bin"); }, tmp / "empty.bin",
                     "empty");
  write_text(tmp / "odd.bin", std::string(20, '\0'));
  expect_input_error([&] { read_robotcar_velodyne_bin(tmp / "odd.bin"); }, tmp / "odd.bin",
                     "not a multiple of 16");
  expect_input_error([&] { read_mulran_ouster_bin(tmp / "odd.bin"); }, tmp / "odd.bin",
                     "x y z intensity");
}

TEST(LidarCloudIo, ListsSweepsInTimeOrderAndRejectsBadNames) {
  ScratchDir tmp;
  const std::string point = le_floats({1, 2, 3, 4});
  write_text(tmp / "300.bin", point);
  write_text(tmp / "20.bin", point);
  write_text(tmp / "1000.bin", point);
  write_text(tmp / "notes.txt", "ignored");
  const std::vector<LidarCloudFile> files = list_lidar_clouds(tmp.path());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].stamp, 20);
  EXPECT_EQ(files[1].stamp, 300);
  EXPECT_EQ(files[2].stamp, 1000);
  EXPECT_EQ(files[2].path, tmp / "1000.bin");

  write_text(tmp / "scan_7.bin", point);
  expect_input_error([&] { list_lidar_clouds(tmp.path()); }, tmp / "scan_7.bin",
                     "not an integer timestamp");
  std::filesystem::create_directories(tmp / "none");
  expect_input_error([&] { list_lidar_clouds(tmp / "none"); }, tmp / "none", "no lidar sweeps");
}

TEST(LidarCloudIo, FormatNames) {
  EXPECT_EQ(parse_lidar_format("robotcar-velodyne"), LidarFormat::kRobotCarVelodyne);
  EXPECT_EQ(parse_lidar_format("mulran-ouster"), LidarFormat::kMulRanOuster);
  EXPECT_EQ(lidar_format_name(LidarFormat::kMulRanOuster), "mulran-ouster");
  EXPECT_THROW(parse_lidar_format("kitti"), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Extrinsics

TEST(SensorExtrinsic, RotatesRollThenPitchThenYawThenTranslates) {
  const SensorExtrinsic e{1.0, 2.0, 3.0, M_PI / 2, 0.0, M_PI / 2};
  const Eigen::Isometry3d t = to_isometry(e);
  // (0, 0, 1): roll +90 deg about x -> (0, -1, 0), yaw +90 deg about z -> (1, 0, 0).
  // (Yaw first would leave it at (0, 0, 1) and roll it to (0, -1, 0).)
  EXPECT_TRUE((t * Eigen::Vector3d(0, 0, 1)).isApprox(Eigen::Vector3d(2, 2, 3), 1e-12));
  EXPECT_TRUE((t * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 3, 3), 1e-12));

  const SensorExtrinsic g{-0.3, 0.7, 1.1, 0.2, -0.4, 2.9};
  const SensorExtrinsic back = extrinsic_from_isometry(to_isometry(g));
  EXPECT_NEAR(back.x, g.x, 1e-12);
  EXPECT_NEAR(back.z, g.z, 1e-12);
  EXPECT_NEAR(back.roll, g.roll, 1e-12);
  EXPECT_NEAR(back.pitch, g.pitch, 1e-12);
  EXPECT_NEAR(back.yaw, g.yaw, 1e-12);
}

TEST(SensorExtrinsic, RobotCarVelodynesSitBesideAndBelowTheRadar) {
  // By hand from the SDK files: velodyne_left - radar = (0.11741, -0.46077, 0.27642) in the
  // stereo frame (y right, z down); turned into the radar frame by Ry(-0.05): (0.10345,
  // -0.46077, 0.28194); y and z negated for y left, z up.
  const SensorExtrinsic left = robotcar_velodyne_extrinsic(RobotCarVelodyne::kLeft);
  EXPECT_NEAR(left.x, 0.10345, 2e-4);
  EXPECT_NEAR(left.y, 0.46077, 2e-4);
  EXPECT_NEAR(left.z, -0.28194, 2e-4);
  const SensorExtrinsic right = robotcar_velodyne_extrinsic(RobotCarVelodyne::kRight);
  EXPECT_LT(right.y, -0.4);  // 0.55676 - 0.12 to the right
  EXPECT_LT(right.z, -0.2);

  for (const SensorExtrinsic& e : {left, right}) {
    const Eigen::Isometry3d t = to_isometry(e);
    // Both are turned by ~pi in yaw and level with the radar to within 0.01 rad.
    EXPECT_NEAR(std::abs(e.yaw), M_PI, 0.02);
    EXPECT_LT((t.linear() * Eigen::Vector3d::UnitZ()).z(), -0.9999);  // stored z is down
    EXPECT_GT((t.linear() * Eigen::Vector3d::UnitZ()).z(), -1.0 - 1e-12);
    // A stored point 10 m along +x lies behind the car.
    EXPECT_LT((t * Eigen::Vector3d(10, 0, 0)).x(), -9.5);
    // A stored point 1 m "down" (SDK z down) lies below the sensor in the base frame.
    EXPECT_NEAR((t * Eigen::Vector3d(0, 0, 1)).z(), e.z - 1.0, 0.01);
  }
}

TEST(SensorExtrinsic, MulRanOusterIsTheDatasetsCalibration) {
  const SensorExtrinsic e = mulran_ouster_extrinsic();
  EXPECT_DOUBLE_EQ(e.x, 1.7042);
  EXPECT_DOUBLE_EQ(e.y, -0.021);
  EXPECT_DOUBLE_EQ(e.z, 1.8047);
  EXPECT_NEAR(e.yaw, 179.6654 * M_PI / 180.0, 1e-15);
  // A stored point 10 m along the Ouster's +x is 10 m behind it, 0.0584 m to the left.
  const Eigen::Vector3d p = to_isometry(e) * Eigen::Vector3d(10, 0, 0);
  EXPECT_NEAR(p.x(), 1.7042 - 10 * std::cos(0.3346 * M_PI / 180.0), 1e-6);
  EXPECT_NEAR(p.y(), -0.021 + 10 * std::sin(0.3346 * M_PI / 180.0), 1e-6);
  EXPECT_NEAR(p.z(), 1.8047, 1e-4);
  EXPECT_EQ(default_lidar_extrinsic(LidarFormat::kMulRanOuster).yaw, e.yaw);
}

// ---------------------------------------------------------------------------------------------
// Poses

TEST(StampedPoses, ReadsIntegerStampsExactly) {
  ScratchDir tmp;
  write_text(tmp / "poses.txt",
             "# timestamp_ns x y theta\n"
             "1564718976161407002 1.0 2.0 0.1\n"
             "\n"
             "1564718976261407003\t-4.5 6e-1 -3.1\r\n");
  const StampedPoses poses = read_stamped_poses(tmp / "poses.txt");
  ASSERT_EQ(poses.stamps.size(), 2u);
  EXPECT_EQ(poses.stamps[0], 1564718976161407002);  // beyond a double's 53 bits
  EXPECT_EQ(poses.stamps[1], 1564718976261407003);
  EXPECT_DOUBLE_EQ(poses.poses[1].x, -4.5);
  EXPECT_DOUBLE_EQ(poses.poses[1].y, 0.6);
  EXPECT_DOUBLE_EQ(poses.poses[1].theta, -3.1);
}

TEST(StampedPoses, MalformedLinesNameFileAndLine) {
  ScratchDir tmp;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"100 1 2 0\n200 1 2\n", ":2: expected 'timestamp x y theta'"},
      {"100.5 1 2 0\n", ":1: expected 'timestamp x y theta'"},
      {"100 1 nan 0\n", ":1: expected"},
      {"100 1 2 0\n100 1 2 0\n", ":2: timestamp 100 does not increase"},
      {"# only a comment\n", "no poses"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto file = tmp / ("p" + std::to_string(i) + ".txt");
    write_text(file, cases[i].first);
    expect_input_error([&] { read_stamped_poses(file); }, file, cases[i].second);
  }
  expect_input_error([&] { read_stamped_poses(tmp / "none.txt"); }, tmp / "none.txt",
                     "cannot open");
}

TEST(StampedPoses, InterpolatesLinearlyAndOnTheShortArc) {
  StampedPoses poses;
  poses.stamps = {1000, 2000, 4000};
  poses.poses = {{0.0, 0.0, 3.0}, {10.0, -2.0, -2.9}, {20.0, 0.0, -2.0}};
  const auto mid = interpolate_pose(poses, 1500);
  ASSERT_TRUE(mid.has_value());
  EXPECT_DOUBLE_EQ(mid->x, 5.0);
  EXPECT_DOUBLE_EQ(mid->y, -1.0);
  // 3.0 -> -2.9 turns 2 pi - 5.9 = 0.383 rad through pi (not -5.9 through 0): half way is
  // past pi, wrapped to -3.0916.
  EXPECT_NEAR(mid->theta, 3.0 + 0.5 * (2 * M_PI - 5.9) - 2 * M_PI, 1e-12);
  const auto quarter = interpolate_pose(poses, 2500);
  ASSERT_TRUE(quarter.has_value());
  EXPECT_DOUBLE_EQ(quarter->x, 12.5);
  EXPECT_NEAR(quarter->theta, -2.9 + 0.25 * 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(interpolate_pose(poses, 4000)->x, 20.0);
  EXPECT_DOUBLE_EQ(interpolate_pose(poses, 1000)->theta, 3.0);
  EXPECT_FALSE(interpolate_pose(poses, 999).has_value());
  EXPECT_FALSE(interpolate_pose(poses, 4001).has_value());
  EXPECT_FALSE(interpolate_pose(StampedPoses{}, 0).has_value());
}

TEST(StampedPoses, ReadsTheDatasetsGroundTruthFilesByContent) {
  ScratchDir tmp;
  // MulRan global_pose.csv: ns stamp, 3x4 base pose in UTM (origin: the first position).
  write_text(tmp / "global_pose.csv",
             "1564718964000000000,1,0,0,353000.5,0,1,0,4026000.25,0,0,1,20\n"
             "1564718965000000000,0,-1,0,353010.5,1,0,0,4026000.25,0,0,1,20\n");
  const StampedPoses mulran = read_map_poses(tmp / "global_pose.csv");
  ASSERT_EQ(mulran.poses.size(), 2u);
  EXPECT_EQ(mulran.stamps[1], 1564718965000000000);
  EXPECT_DOUBLE_EQ(mulran.poses[1].x, 10.0);
  EXPECT_DOUBLE_EQ(mulran.poses[1].y, 0.0);
  EXPECT_NEAR(mulran.poses[1].theta, M_PI / 2, 1e-12);

  // RobotCar radar_odometry.csv: 1 m forward and 1 m to the right (y right) per step.
  write_text(tmp / "radar_odometry.csv",
             "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,"
             "source_radar_timestamp,destination_radar_timestamp\n"
             "0,0,1.0,1.0,0,0,0,0,250,0\n"
             "0,0,1.0,1.0,0,0,0,0,500,250\n");
  const StampedPoses robotcar = read_map_poses(tmp / "radar_odometry.csv");
  ASSERT_EQ(robotcar.stamps, (std::vector<int64_t>{0, 250, 500}));
  EXPECT_DOUBLE_EQ(robotcar.poses[2].x, 2.0);
  EXPECT_DOUBLE_EQ(robotcar.poses[2].y, -2.0);  // to the right is -y here

  write_text(tmp / "poses.txt", "# stamp,x,y,theta\n5 1 2 3\n");  // a comma in a comment
  EXPECT_EQ(read_map_poses(tmp / "poses.txt").stamps, std::vector<int64_t>{5});
}

}  // namespace
