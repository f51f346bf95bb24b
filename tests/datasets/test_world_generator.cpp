// The procedural world: determinism, a drive that stays on free road space and closes its loop,
// the speed profile at the radar rate, structure to see, odometry drift within its stated
// bounds, the params' JSON, the pixel convention and the world folder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>
#include <opencv2/imgproc.hpp>

#include "rall/base/input_error.hpp"
#include "rall/core/map_info.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/metrics/kitti_drift.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/sim/world_generator.hpp"

namespace rall::datasets {
namespace {

namespace fs = std::filesystem;

// A per-process scratch path (ctest runs cases in parallel processes).
fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
}

const rall::sim::GeneratedWorld& default_world() {
  static const rall::sim::GeneratedWorld world =
      rall::sim::generate_world(rall::sim::WorldParams{});
  return world;
}

bool occupied(const rall::sim::GeneratedWorld& w, const Eigen::Vector2i& cell) {
  return core::cell_in_map(w.info, cell) && w.map.at<unsigned char>(cell.y(), cell.x()) != 0;
}

double angle_diff(double a, double b) {
  return std::abs(core::wrap_angle(a - b));
}

// Byte-identical images (PNG encoding is a function of the bytes).
bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::equal(a.datastart, a.dataend, b.datastart);
}

metrics::Trajectory as_trajectory(const std::vector<core::Pose2>& poses) {
  metrics::Trajectory t;
  for (const core::Pose2& p : poses)
    t.poses.push_back(metrics::pose_from_xytheta(p.x, p.y, p.theta));
  return t;
}

TEST(WorldGenerator, SameSeedSameBytesOtherSeedOtherWorld) {
  const rall::sim::GeneratedWorld& a = default_world();
  const rall::sim::GeneratedWorld b = rall::sim::generate_world(rall::sim::WorldParams{});
  EXPECT_TRUE(same_bytes(a.map, b.map));
  EXPECT_TRUE(same_bytes(a.vegetation, b.vegetation));
  EXPECT_TRUE(same_bytes(a.parked_cars, b.parked_cars));
  EXPECT_EQ(a.info.convention_abcd, b.info.convention_abcd);
  ASSERT_EQ(a.gt.size(), b.gt.size());
  for (std::size_t k = 0; k < a.gt.size(); ++k) {
    EXPECT_EQ(a.gt[k].x, b.gt[k].x);
    EXPECT_EQ(a.gt[k].y, b.gt[k].y);
    EXPECT_EQ(a.gt[k].theta, b.gt[k].theta);
  }
  for (std::size_t k = 0; k < a.odometry.size(); ++k) {
    EXPECT_EQ(a.odometry[k].x, b.odometry[k].x);
    EXPECT_EQ(a.odometry[k].theta, b.odometry[k].theta);
  }

  rall::sim::WorldParams other;
  other.seed = 2;
  const rall::sim::GeneratedWorld c = rall::sim::generate_world(other);
  EXPECT_FALSE(same_bytes(c.map, a.map));
  ASSERT_GT(c.gt.size(), 10u);
  EXPECT_GT(std::hypot(c.gt[10].x - a.gt[10].x, c.gt[10].y - a.gt[10].y) +
                angle_diff(c.gt[10].theta, a.gt[10].theta),
            0.1);
}

void shapes_and_masks(const rall::sim::GeneratedWorld& w) {
  const rall::sim::WorldParams p;
  ASSERT_EQ(w.map.type(), CV_8UC1);
  EXPECT_EQ(w.map.cols, w.info.width_px);
  EXPECT_EQ(w.map.rows, w.info.height_px);
  EXPECT_EQ(w.info.res_m, p.res_m_per_px);
  // a and d whole pixels (world_to_cell would throw otherwise), the first pose at the origin.
  EXPECT_NO_THROW(core::world_to_cell(w.info, 0.0, 0.0));
  EXPECT_EQ(w.gt.front().x, 0.0);
  EXPECT_EQ(w.gt.front().y, 0.0);
  ASSERT_EQ(w.gt.size(), static_cast<std::size_t>(p.frames));
  EXPECT_EQ(w.odometry.size(), w.gt.size() - 1);
  ASSERT_EQ(w.stamps_s.size(), w.gt.size());
  EXPECT_DOUBLE_EQ(w.stamps_s[8], 2.0);
  // Only 0 and 255; the masks are occupied cells of the map.
  cv::Mat other = (w.map != 0) & (w.map != 255);
  EXPECT_EQ(cv::countNonZero(other), 0);
  for (const cv::Mat* mask : {&w.vegetation, &w.parked_cars}) {
    ASSERT_EQ(mask->size(), w.map.size());
    EXPECT_GT(cv::countNonZero(*mask), 1000);
    EXPECT_EQ(cv::countNonZero(*mask & ~w.map), 0);
  }
  EXPECT_EQ(cv::countNonZero(w.vegetation & w.parked_cars), 0);  // a cell is one or the other
}

void every_pose_on_free_space_with_clearance(const rall::sim::GeneratedWorld& w) {
  const double clearance = 1.5;
  const int r = static_cast<int>(std::ceil(clearance / w.info.res_m)) + 1;
  for (std::size_t k = 0; k < w.gt.size(); ++k) {
    const Eigen::Vector2i c = core::world_to_cell(w.info, w.gt[k].x, w.gt[k].y);
    ASSERT_TRUE(core::cell_in_map(w.info, c)) << "frame " << k;
    for (int dr = -r; dr <= r; ++dr) {
      for (int dc = -r; dc <= r; ++dc) {
        const Eigen::Vector2d q = core::cell_to_world(w.info, c.x() + dc, c.y() + dr);
        if (std::hypot(q.x() - w.gt[k].x, q.y() - w.gt[k].y) > clearance) continue;
        ASSERT_FALSE(occupied(w, {c.x() + dc, c.y() + dr})) << "frame " << k;
      }
    }
  }
}

void the_loop_closes(const rall::sim::GeneratedWorld& w) {
  const double dt = 1.0 / rall::sim::WorldParams{}.rate_hz;
  // Frame `frames` would be the first pose again: the last is one step short of it.
  const core::Pose2 last_to_first = core::between(w.gt.back(), w.gt.front());
  const double expected = 0.5 * (w.speed_m_per_s.back() + w.speed_m_per_s.front()) * dt;
  EXPECT_NEAR(std::hypot(last_to_first.x, last_to_first.y), expected, 0.02);
  EXPECT_GT(last_to_first.x, 0.0);  // ahead of the last pose
  EXPECT_LT(angle_diff(w.gt.back().theta, w.gt.front().theta), 0.01);
  // The loop length is the distance driven.
  double driven = 0.0;
  for (std::size_t k = 0; k + 1 < w.gt.size(); ++k)
    driven += std::hypot(w.gt[k + 1].x - w.gt[k].x, w.gt[k + 1].y - w.gt[k].y);
  EXPECT_NEAR(driven + std::hypot(last_to_first.x, last_to_first.y), w.loop_length_m, 0.5);
  EXPECT_GT(w.loop_length_m, 400.0);
  EXPECT_LT(w.loop_length_m, 1000.0);
}

void steps_follow_the_speed_profile(const rall::sim::GeneratedWorld& w) {
  const rall::sim::WorldParams p;
  const double dt = 1.0 / p.rate_hz;
  double corner_max = 0.0, straight_max = 0.0;
  int corner_frames = 0;
  for (std::size_t k = 0; k + 1 < w.gt.size(); ++k) {
    const double v0 = w.speed_m_per_s[k], v1 = w.speed_m_per_s[k + 1];
    ASSERT_GE(v0, p.speed_min_m_per_s - 1e-9);
    ASSERT_LE(v0, p.speed_max_m_per_s + 1e-9);
    const double step = std::hypot(w.gt[k + 1].x - w.gt[k].x, w.gt[k + 1].y - w.gt[k].y);
    EXPECT_NEAR(step, 0.5 * (v0 + v1) * dt, 0.01) << "frame " << k;
    EXPECT_LE(std::abs(v1 - v0) / dt, 1.05 * p.accel_max_m_per_s2) << "frame " << k;
    const double turn_per_m = angle_diff(w.gt[k + 1].theta, w.gt[k].theta) / step;
    EXPECT_LE(turn_per_m, 1.002 / p.corner_radius_m) << "frame " << k;  // chord, not arc
    if (turn_per_m > 0.5 / p.corner_radius_m) {
      corner_max = std::max(corner_max, v0);
      ++corner_frames;
    } else {
      straight_max = std::max(straight_max, v0);
    }
  }
  EXPECT_GT(corner_frames, 10);
  // Slower in the corners: at most the lateral-acceleration speed there, faster on straights.
  EXPECT_LE(corner_max, std::sqrt(p.lateral_accel_max_m_per_s2 * p.corner_radius_m) + 0.3);
  EXPECT_GT(straight_max, corner_max + 1.5);
}

void heading_is_the_direction_of_travel(const rall::sim::GeneratedWorld& w) {
  int arcs = 0;
  double arc_off = 0.0;
  for (std::size_t k = 0; k + 1 < w.gt.size(); ++k) {
    const double chord = std::atan2(w.gt[k + 1].y - w.gt[k].y, w.gt[k + 1].x - w.gt[k].x);
    const double turn = core::wrap_angle(w.gt[k + 1].theta - w.gt[k].theta);
    // The chord's direction is the mean heading on straights and arcs; a step from a straight
    // into an arc (a straight, then a turn) is off by less than half its turn.
    const double off = angle_diff(chord, w.gt[k].theta + 0.5 * turn);
    EXPECT_LE(off, 0.5 * std::abs(turn) + 1e-9) << "frame " << k;
    EXPECT_LT(off, 1.0 * M_PI / 180.0) << "frame " << k;
    const double step = std::hypot(w.gt[k + 1].x - w.gt[k].x, w.gt[k + 1].y - w.gt[k].y);
    if (std::abs(turn) >
        0.999 * step / rall::sim::WorldParams{}.corner_radius_m) {  // wholly in a corner
      ++arcs;
      arc_off = std::max(arc_off, off);
    }
  }
  EXPECT_GT(arcs, 10);
  EXPECT_LT(arc_off, 1e-6);
}

void structure_for_a_radar_along_the_route(const rall::sim::GeneratedWorld& w) {
  // Cells within 50 m of the route (a pose every ~10 m).
  cv::Mat near = cv::Mat::zeros(w.map.size(), CV_8UC1);
  const int r = static_cast<int>(50.0 / w.info.res_m);
  for (std::size_t k = 0; k < w.gt.size(); k += 5) {
    const Eigen::Vector2i c = core::world_to_cell(w.info, w.gt[k].x, w.gt[k].y);
    cv::circle(near, {c.x(), c.y()}, r, cv::Scalar(255), -1);
  }
  const double fraction =
      cv::countNonZero(w.map & near) / static_cast<double>(cv::countNonZero(near));
  // Within 50 m of the GT the official maps hold 4.0 % (Oxford-02) to 7-9.5 % (MulRan)
  // occupied cells, the generated ones 3.5-4.9 % (seeds 1-20); we state 2-8 %.
  EXPECT_GT(fraction, 0.02);
  EXPECT_LT(fraction, 0.08);
  // Vegetation and parked cars are part of what is seen near the route.
  EXPECT_GT(cv::countNonZero(w.vegetation & near), 500);
  EXPECT_GT(cv::countNonZero(w.parked_cars & near), 500);
}

TEST(WorldGenerator, OdometryStepsAndDrift) {
  const rall::sim::GeneratedWorld& w = default_world();
  const rall::sim::WorldParams p;
  // Each step is the GT step in frame i, scaled, biased and noisy (5 sigma bounds).
  for (std::size_t k = 0; k < w.odometry.size(); ++k) {
    const core::Pose2 truth = core::between(w.gt[k], w.gt[k + 1]);
    const double len = std::hypot(truth.x, truth.y);
    EXPECT_NEAR(w.odometry[k].x, (1 + p.odom_scale_error) * truth.x, 5 * p.odom_sigma_x_m);
    EXPECT_NEAR(w.odometry[k].y, (1 + p.odom_scale_error) * truth.y, 5 * p.odom_sigma_y_m);
    EXPECT_NEAR(core::wrap_angle(w.odometry[k].theta - truth.theta),
                p.odom_yaw_bias_deg_per_m * M_PI / 180 * len,
                5 * p.odom_sigma_theta_deg * M_PI / 180);
  }
  // Dead-reckoned from the first GT pose, as the release's odometry is evaluated.
  std::vector<metrics::OdometryStep> steps;
  for (const core::Pose2& s : w.odometry) steps.push_back({s.x, s.y, s.theta});
  const metrics::Trajectory gt = as_trajectory(w.gt);
  const metrics::Trajectory est = metrics::integrate_odometry(gt.poses.front(), steps);
  const metrics::KittiResult drift = metrics::compute_kitti_drift(gt, est);
  // Stated bounds for the defaults (README): 1-4 % and 0.2-2 deg/100 m.
  EXPECT_GT(drift.segments, 50u);
  EXPECT_GT(drift.trans_pct, 1.0);
  EXPECT_LT(drift.trans_pct, 4.0);
  EXPECT_GT(drift.rot_deg_per_100m, 0.2);
  EXPECT_LT(drift.rot_deg_per_100m, 2.0);
}

bool in_footprint(const std::vector<Eigen::Vector2d>& b, const Eigen::Vector2d& q) {
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d d = b[(e + 1) % 4] - b[e], r = q - b[e];
    if (d.x() * r.y() - d.y() * r.x() < 0) return false;  // corners run counter-clockwise
  }
  return true;
}

void building_walls_at_their_world_cells(const rall::sim::GeneratedWorld& w) {
  ASSERT_GT(w.buildings.size(), 50u);
  int wall_hits = 0, walls = 0, away_hits = 0;
  for (const auto& b : w.buildings) {
    ASSERT_EQ(b.size(), 4u);
    const Eigen::Vector2d centre = 0.25 * (b[0] + b[1] + b[2] + b[3]);
    ASSERT_TRUE(in_footprint(b, centre));
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector2d a = b[e], c = b[(e + 1) % 4];
      const Eigen::Vector2d in = (centre - 0.5 * (a + c)).normalized();
      for (double t = 0.2; t < 0.85; t += 0.3) {
        const Eigen::Vector2d on = a + t * (c - a);
        // Only outer walls: where no other footprint continues the building.
        bool exposed = true;
        for (const auto& other : w.buildings)
          exposed = exposed && !in_footprint(other, on - 1.0 * in);
        if (!exposed) continue;
        const Eigen::Vector2d wall = on + 0.1 * in, away = on - 3.0 * in;
        ++walls;
        wall_hits += occupied(w, core::world_to_cell(w.info, wall.x(), wall.y()));
        away_hits += occupied(w, core::world_to_cell(w.info, away.x(), away.y()));
      }
    }
  }
  // Outer walls are drawn on the footprint's edge (street sides nearly whole, courtyard sides
  // in part); 3 m out there is only clutter.
  ASSERT_GT(walls, 1000);
  EXPECT_GT(wall_hits, 0.5 * walls);
  EXPECT_LT(away_hits, 0.1 * walls);
}

// Each TEST is a process under ctest; the checks on the default world share two of them.
TEST(WorldGenerator, TheDriveStaysOnFreeRoadAndClosesItsLoop) {
  const rall::sim::GeneratedWorld& w = default_world();
  every_pose_on_free_space_with_clearance(w);
  the_loop_closes(w);
  steps_follow_the_speed_profile(w);
  heading_is_the_direction_of_travel(w);
}

TEST(WorldGenerator, TheMapLooksLikeALidarMapInCoresConvention) {
  const rall::sim::GeneratedWorld& w = default_world();
  shapes_and_masks(w);
  structure_for_a_radar_along_the_route(w);
  building_walls_at_their_world_cells(w);
}

TEST(WorldParams, JsonRoundTripAndRefusals) {
  rall::sim::WorldParams p;
  p.seed = 12345678901234ull;
  p.frames = 800;
  p.street_width_m = 18.0;
  p.odom_yaw_bias_deg_per_m = -0.02;
  const nlohmann::json j = to_json(p);
  const rall::sim::WorldParams q = rall::sim::world_params_from_json(j);
  EXPECT_EQ(to_json(q), j);
  EXPECT_EQ(q.seed, p.seed);
  EXPECT_EQ(q.frames, 800);
  EXPECT_EQ(q.odom_yaw_bias_deg_per_m, -0.02);
  EXPECT_TRUE(j.contains("res_m_per_px"));
  EXPECT_TRUE(j.contains("speed_max_m_per_s"));

  // Missing keys keep the defaults.
  EXPECT_EQ(to_json(rall::sim::world_params_from_json(nlohmann::json::object())),
            to_json(rall::sim::WorldParams{}));

  auto message = [](const nlohmann::json& doc) {
    try {
      rall::sim::world_params_from_json(doc, "w.json");
    } catch (const rall::base::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"street_widht_m", 16.0}}).find("unknown key 'street_widht_m'"),
            std::string::npos);
  EXPECT_NE(message({{"frames", 12.5}}).find("'frames'"), std::string::npos);
  EXPECT_NE(message({{"speed_max_m_per_s", "fast"}}).find("'speed_max_m_per_s'"),
            std::string::npos);
  EXPECT_NE(message({{"seed", -1}}).find("'seed'"), std::string::npos);
  EXPECT_NE(message({{"street_width_m", -3.0}}).find("street_width_m"), std::string::npos);
  EXPECT_NE(message({{"lane_offset_m", 7.0}}).find("lane_offset_m"), std::string::npos);
  EXPECT_NE(
      message({{"speed_min_m_per_s", 9.0}, {"speed_max_m_per_s", 5.0}}).find("speed_max_m_per_s"),
      std::string::npos);
  EXPECT_NE(message(nlohmann::json::array()).find("object"), std::string::npos);

  const fs::path file = scratch("rall_test_world_params.json");
  std::ofstream(file) << R"({"seed": 9, "frames": 600})";
  const rall::sim::WorldParams loaded = rall::sim::load_world_params(file);
  EXPECT_EQ(loaded.seed, 9u);
  EXPECT_EQ(loaded.frames, 600);
  fs::remove(file);
}

TEST(WorldGenerator, TooFewFramesForAnyLoopIsRefused) {
  rall::sim::WorldParams p;
  p.frames = 60;  // 15 s: no loop round even one block fits within the speed bounds
  try {
    rall::sim::generate_world(p);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frames"), std::string::npos) << e.what();
  }
}

TEST(WorldGenerator, WritesTheWorldFolder) {
  const rall::sim::GeneratedWorld& w = default_world();
  const rall::sim::WorldParams p;
  const fs::path dir = scratch("rall_test_world_folder");
  fs::remove_all(dir);
  rall::sim::write_generated_world(w, p, dir);
  for (const char* name : {"map.png", "map.json", "gt.txt", "odom.txt", "stamps.txt", "world.json",
                           "vegetation.png", "parked_cars.png"})
    EXPECT_TRUE(fs::exists(dir / name)) << name;
  core::MapInfo info = core::read_map_json(dir / "map.json");
  EXPECT_EQ(info.convention_abcd, w.info.convention_abcd);
  const cv::Mat map = core::load_map_image(info);
  EXPECT_EQ(cv::countNonZero(map != w.map), 0);
  EXPECT_EQ(cv::countNonZero(read_png(dir / "vegetation.png") != w.vegetation), 0);

  const metrics::Trajectory gt =
      metrics::read_trajectory(dir / "gt.txt", metrics::TrajectoryFormat::kRall);
  ASSERT_EQ(gt.size(), w.gt.size());
  EXPECT_NEAR(gt.poses[123].translation().x(), w.gt[123].x, 1e-12);
  EXPECT_NEAR(metrics::yaw_of(gt.poses[123]), w.gt[123].theta, 1e-12);
  const auto steps = metrics::read_odometry_steps(dir / "odom.txt");
  ASSERT_EQ(steps.size(), w.odometry.size());
  EXPECT_NEAR(steps[7].dy, w.odometry[7].y, 1e-15);
  std::ifstream world_json(dir / "world.json");
  EXPECT_EQ(to_json(rall::sim::world_params_from_json(nlohmann::json::parse(world_json))),
            to_json(p));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rall::datasets
