// The lidar map builder on synthetic sweeps of known geometry, its two binary readers, the
// sensor extrinsics and the stamped pose files.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "radar_fixtures.hpp"
#include "rall/core/map_info.hpp"
#include "rall/datasets/lidar_cloud_io.hpp"
#include "rall/datasets/lidar_map_builder.hpp"
#include "rall/metrics/input_error.hpp"

namespace {

using namespace rall::datasets;
using rall::core::Pose2;
using rall::metrics::InputError;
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

LidarCloud cloud_of(const std::vector<Eigen::Vector3d>& points) {
  LidarCloud cloud;
  cloud.points.resize(3, static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud.points.col(static_cast<Eigen::Index>(i)) = points[i].cast<float>();
    cloud.intensities.push_back(static_cast<float>(i));
  }
  return cloud;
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

// ---------------------------------------------------------------------------------------------
// The map

// A scene in world coordinates: a wall, a box, a lone post, ground and an overhang. Every
// structure point sits at a cell centre of the 0.25 m grid, so no rounding can move it.
struct Scene {
  std::vector<Eigen::Vector3d> structure;  // what the map must show
  std::vector<Eigen::Vector3d> lone;       // one point: fewer hits than min_hits
  std::vector<Eigen::Vector3d> ground, overhang;
};

double centre(int k) {
  return (k + 0.5) * 0.25;
}

Scene make_scene() {
  Scene s;
  const std::vector<double> heights = {0.6, 1.0, 1.4, 1.8, 2.2, 2.6};
  for (double z : heights) {
    for (int j = -40; j < 40; ++j) s.structure.emplace_back(centre(80), centre(j), z);  // wall
    for (int i = 20; i <= 28; ++i) {  // the box's four faces
      s.structure.emplace_back(centre(i), centre(30), z);
      s.structure.emplace_back(centre(i), centre(38), z);
    }
    for (int j = 31; j < 38; ++j) {
      s.structure.emplace_back(centre(20), centre(j), z);
      s.structure.emplace_back(centre(28), centre(j), z);
    }
  }
  s.lone.emplace_back(centre(60), centre(-20), 1.2);
  for (int i = -40; i <= 120; i += 2)
    for (int j = -60; j <= 60; j += 2) s.ground.emplace_back(centre(i), centre(j), 0.0);
  for (int i = 40; i < 48; ++i)
    for (int j = -48; j < -40; ++j) s.overhang.emplace_back(centre(i), centre(j), 5.0);
  return s;
}

// The sensor 1.8 m above a base on the ground, 1 m ahead of it and turned backwards, as the
// MulRan Ouster roughly is.
const SensorExtrinsic kSensor{1.0, 0.2, 1.8, 0.0, 0.0, M_PI};

std::vector<Pose2> scene_poses() {
  return {{0.0, 0.0, 0.0}, {2.0, 1.0, 0.3}, {-3.0, -2.0, -0.5}};
}

// The world points as a sweep from `pose`, in the sensor's frame.
LidarCloud sweep(const std::vector<Eigen::Vector3d>& world, const Pose2& pose) {
  const Eigen::Isometry3d world_from_sensor =
      rall::core::to_isometry3d(pose) * to_isometry(kSensor);
  std::vector<Eigen::Vector3d> sensor;
  for (const Eigen::Vector3d& p : world) sensor.push_back(world_from_sensor.inverse() * p);
  return cloud_of(sensor);
}

LidarMapParams scene_params() {
  LidarMapParams params;
  params.z_min_m = 0.3;
  params.z_max_m = 3.5;
  params.min_hits = 2;
  params.margin_m = 5.0;
  params.min_range_m = 0.5;
  params.max_range_m = 80.0;
  return params;
}

LidarMapAccumulator build_scene() {
  const Scene s = make_scene();
  std::vector<Eigen::Vector3d> all = s.structure;
  for (const auto* part : {&s.ground, &s.overhang})
    all.insert(all.end(), part->begin(), part->end());
  LidarMapAccumulator acc(scene_params());
  const std::vector<Pose2> poses = scene_poses();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    std::vector<Eigen::Vector3d> seen = all;
    if (k == 0) seen.insert(seen.end(), s.lone.begin(), s.lone.end());
    acc.add(sweep(seen, poses[k]), poses[k], to_isometry(kSensor));
  }
  return acc;
}

TEST(LidarMapBuilder, OccupiesExactlyTheCellsOfTheStructure) {
  const LidarMapAccumulator acc = build_scene();
  const LidarMap map = acc.finish();
  const Scene s = make_scene();

  std::set<std::pair<int, int>> expected;
  for (const Eigen::Vector3d& p : s.structure) {
    const Eigen::Vector2i cell = rall::core::world_to_cell(map.info, p.x(), p.y());
    ASSERT_TRUE(rall::core::cell_in_map(map.info, cell));
    expected.insert({cell.x(), cell.y()});
  }
  EXPECT_EQ(expected.size(), 80u + 2 * 9 + 2 * 7);
  ASSERT_EQ(map.image.type(), CV_8UC1);
  std::set<std::pair<int, int>> occupied;
  for (int r = 0; r < map.image.rows; ++r)
    for (int c = 0; c < map.image.cols; ++c) {
      const uint8_t v = map.image.at<uint8_t>(r, c);
      ASSERT_TRUE(v == 0 || v == 255);
      if (v == 255) occupied.insert({c, r});
    }
  EXPECT_EQ(occupied, expected);
  EXPECT_EQ(map.occupied_cells, expected.size());

  // Each wall cell: 6 heights x 3 sweeps. The lone post was seen once (< min_hits = 2).
  EXPECT_EQ(acc.hits(centre(80), centre(5)), 18u);
  EXPECT_EQ(acc.hits(centre(60), centre(-20)), 1u);
  const Eigen::Vector2i lone = rall::core::world_to_cell(map.info, centre(60), centre(-20));
  EXPECT_EQ(map.image.at<uint8_t>(lone.y(), lone.x()), 0);

  // Ground and overhang are gone: every ground sample far from the structure reads 0.
  EXPECT_EQ(acc.stats().below_band, 3 * s.ground.size());
  EXPECT_EQ(acc.stats().above_band, 3 * s.overhang.size());
  EXPECT_EQ(acc.stats().out_of_range, 0u);
  EXPECT_EQ(acc.stats().kept, 3 * s.structure.size() + 1);
  EXPECT_EQ(acc.stats().clouds, 3u);
  EXPECT_EQ(acc.hits(centre(44), centre(-44)), 0u);  // under the overhang
}

TEST(LidarMapBuilder, TheMapCoversTheDataWithTheMarginAndWholePixelConventions) {
  const LidarMap map = build_scene().finish();
  const auto& abcd = map.info.convention_abcd;
  for (double v : abcd) EXPECT_DOUBLE_EQ(std::round(v / 0.25), v / 0.25);
  EXPECT_DOUBLE_EQ(abcd[1] - abcd[0], map.info.width_px * 0.25);
  EXPECT_DOUBLE_EQ(abcd[3] - abcd[2], map.info.height_px * 0.25);
  // Kept points span x cells 20..80 (plus the vehicle positions, x from -3 to 2) and y cells
  // -40..39 (-y cells -40..39); the margin is 5 m = 20 px on every side.
  const int margin = 20;
  EXPECT_EQ(map.info.width_px, 80 + 2 * margin);
  EXPECT_EQ(map.info.height_px, (80 - (-12)) + 1 + 2 * margin);
  const Eigen::Vector2i far_wall = rall::core::world_to_cell(map.info, centre(80), centre(39));
  EXPECT_EQ(far_wall.y(), margin);  // the topmost row with data
  EXPECT_EQ(far_wall.x(), margin);  // y = +9.875 is the leftmost column
  const Eigen::Vector2i start = rall::core::world_to_cell(map.info, -3.0, -2.0);
  EXPECT_EQ(start.y(), map.info.height_px - 1 - margin);  // the lowest vehicle position
}

TEST(LidarMapBuilder, MapJsonRoundTrips) {
  ScratchDir tmp;
  const LidarMap map = build_scene().finish();
  const std::filesystem::path json = write_lidar_map(tmp / "out", map);
  EXPECT_EQ(json, tmp / "out" / "map.json");
  rall::core::MapInfo info = rall::core::read_map_json(json);
  EXPECT_EQ(info.image, tmp / "out" / "map.png");
  EXPECT_DOUBLE_EQ(info.res_m, 0.25);
  EXPECT_EQ(info.convention_abcd, map.info.convention_abcd);
  const cv::Mat image = rall::core::load_map_image(info);
  EXPECT_EQ(info.width_px, map.info.width_px);
  EXPECT_EQ(info.height_px, map.info.height_px);
  EXPECT_EQ(cv::countNonZero(image != map.image), 0);
}

TEST(LidarMapBuilder, TheExtrinsicAndThePoseMoveAPointAsTheyShould) {
  LidarMapParams params;
  params.min_hits = 1;
  params.z_min_m = 0.5;
  params.z_max_m = 2.5;
  LidarMapAccumulator acc(params);
  // Sensor 1 m ahead, 2 m left, 1.5 m up, turned +90 deg: its (10.1, 0.1, 0) is the base's
  // (0.9, 12.1, 1.5); the base at (100, 50) facing +y puts that at (100 - 12.1, 50 + 0.9).
  const SensorExtrinsic e{1.0, 2.0, 1.5, 0.0, 0.0, M_PI / 2};
  // Stored z = -1.3 is base z = 0.2, below the band: the same point at ground height is gone.
  const LidarCloud cloud = cloud_of({{10.1, 0.1, 0.0}, {10.1, 5.1, -1.3}});
  EXPECT_EQ(acc.add(cloud, Pose2{100.0, 50.0, M_PI / 2}, to_isometry(e)), 1u);
  EXPECT_EQ(acc.hits(87.9, 50.9), 1u);
  EXPECT_EQ(acc.stats().below_band, 1u);
  const LidarMap map = acc.finish();
  EXPECT_EQ(map.occupied_cells, 1u);
  const Eigen::Vector2i cell = rall::core::world_to_cell(map.info, 87.9, 50.9);
  EXPECT_EQ(map.image.at<uint8_t>(cell.y(), cell.x()), 255);

  // The 3D overload with the same yaw-only pose does the same.
  LidarMapAccumulator acc3(params);
  Eigen::Isometry3d pose3 = rall::core::to_isometry3d({100.0, 50.0, M_PI / 2});
  acc3.add(cloud, pose3, to_isometry(e));
  EXPECT_EQ(acc3.hits(87.9, 50.9), 1u);
  // A base pitched 90 deg nose-down sends the base's x axis to world -z and its z axis to
  // world +x: the stored (10.1, 0.1, 0.3), base (0.9, 12.1, 1.8), lands at world x = 100 + 1.8,
  // y = 50 + 12.1 (and is kept: the band is measured in the base frame).
  LidarMapAccumulator pitched(params);
  Eigen::Isometry3d nose_down = Eigen::Isometry3d::Identity();
  nose_down.translate(Eigen::Vector3d(100.0, 50.0, 0.0));
  nose_down.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()));
  EXPECT_EQ(pitched.add(cloud_of({{10.1, 0.1, 0.3}}), nose_down, to_isometry(e)), 1u);
  EXPECT_EQ(pitched.hits(101.8, 62.1), 1u);
}

TEST(LidarMapBuilder, RangeLimitsDropTheVehicleAndFarPoints) {
  LidarMapParams params;
  params.min_hits = 1;
  params.z_min_m = -5.0;
  params.z_max_m = 5.0;
  params.min_range_m = 3.0;
  params.max_range_m = 50.0;
  LidarMapAccumulator acc(params);
  acc.add(cloud_of({{1.0, 0.5, -0.5}, {10.1, 0.1, 0.0}, {60.1, 0.1, 0.0}}), Pose2{},
          Eigen::Isometry3d::Identity());
  EXPECT_EQ(acc.stats().out_of_range, 2u);
  EXPECT_EQ(acc.hits(10.1, 0.1), 1u);
  EXPECT_EQ(acc.hits(1.0, 0.5), 0u);
  EXPECT_EQ(acc.hits(60.1, 0.1), 0u);
}

TEST(LidarMapBuilder, RefusesEmptyOrOversizedMapsAndBadParameters) {
  LidarMapAccumulator empty;
  EXPECT_THROW(empty.finish(), std::runtime_error);

  LidarMapParams params;
  params.max_side_px = 1000;
  LidarMapAccumulator wide(params);
  wide.add(cloud_of({{10.0, 0.0, 1.0}}), Pose2{0.0, 0.0, 0.0}, to_isometry(kSensor));
  wide.add(cloud_of({{10.0, 0.0, 1.0}}), Pose2{1000.0, 0.0, 0.0}, to_isometry(kSensor));
  EXPECT_THROW(wide.finish(), std::runtime_error);

  for (auto change : std::vector<void (*)(LidarMapParams&)>{
           [](LidarMapParams& p) { p.res_m = 0.0; },
           [](LidarMapParams& p) { p.z_min_m = p.z_max_m; },
           [](LidarMapParams& p) { p.min_hits = 0; },
           [](LidarMapParams& p) { p.min_range_m = p.max_range_m + 1.0; },
           [](LidarMapParams& p) { p.margin_m = -1.0; }}) {
    LidarMapParams bad;
    change(bad);
    EXPECT_THROW(LidarMapAccumulator{bad}, std::invalid_argument);
  }
}

TEST(LidarMapBuilder, EstimatesTheGroundBelowTheBase) {
  const Scene s = make_scene();
  std::vector<Eigen::Vector3d> world = s.structure;
  // Ground 0.4 m below a base that is itself raised (as when the base is a roof sensor).
  for (const Eigen::Vector3d& g : s.ground) world.emplace_back(g.x(), g.y(), -0.4);
  const LidarCloud cloud = sweep(world, Pose2{});
  const auto ground = estimate_ground_z(cloud, to_isometry(kSensor));
  ASSERT_TRUE(ground.has_value());
  EXPECT_NEAR(*ground, -0.4, 1e-4);
  EXPECT_FALSE(estimate_ground_z(cloud_of({{5.0, 0.0, -1.8}}), to_isometry(kSensor)).has_value());
}

}  // namespace
