// The lidar map builder on synthetic sweeps of known geometry (its inputs are tested in
// test_lidar_inputs.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "lidar_fixtures.hpp"
#include "radar_fixtures.hpp"
#include "rall/core/map_info.hpp"
#include "rall/datasets/lidar_cloud_io.hpp"
#include "rall/datasets/lidar_map_builder.hpp"

namespace {

using namespace rall::datasets;
using rall::core::Pose2;
using rall::test::cloud_of;
using rall::test::ScratchDir;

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
