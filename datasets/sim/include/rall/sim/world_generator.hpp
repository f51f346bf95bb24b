#pragma once
// A procedural city and a drive through it, from a seed: the built-in world of the main job when
// no data is at hand. The output looks like the official RaLL release: an 8-bit lidar BEV
// occupancy map (0 free/unknown, 255 occupied) whose building outlines are thin walls, with
// clumpy vegetation, parked cars, poles and scattered clutter; GT poses at the radar rate in the
// map's world frame; odometry steps with a scale error, a yaw bias and white noise.
//
// Frames. The city is laid out in its own axis-aligned frame and turned by grid_rotation_deg
// into the world frame, whose origin is the first GT pose (its heading is that of the street it
// starts on). The map follows core's official pixel convention: world +x up the image, +y left,
// so rall::core::world_to_cell(info, x, y) is the pixel of a world point.
//
// The drive is one closed loop along the streets (the boundary of a random simply connected set
// of blocks), in the lane lane_offset_m right of the centreline, corners rounded with
// corner_radius_m, heading = direction of travel. Its length is chosen so that `laps` laps take
// `frames` frames at a speed within [speed_min, speed_max] (faster on straights, slower in
// corners, accelerations limited): frame `frames` would be the first pose again, so the last
// pose lies one step before the first. Defaults: 400 frames at 4 Hz are one loop of 0.55-0.75 km
// (at least ~300 frames: one block round takes about a minute).
//
// Determinism: the same params give a byte-identical map and identical poses (own PRNG, no
// std::*_distribution). Each part (streets, buildings, vegetation, cars, route, odometry) draws
// from its own stream, so changing e.g. the vegetation leaves the buildings as they were.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"

namespace rall::sim {

struct WorldParams {
  std::uint64_t seed = 1;
  double world_size_m = 0.0;  // side of the square city; 0: sized from the loop (see README)
  double res_m_per_px = 0.25;
  double grid_rotation_deg = 15.0;  // street grid against world +x

  // Streets and blocks (kerb to kerb).
  double block_size_min_m = 60.0;
  double block_size_max_m = 130.0;
  double street_width_m = 16.0;
  double sidewalk_width_m = 4.0;
  double park_block_fraction = 0.1;  // blocks without buildings, planted instead

  // Buildings: lots along each block side, a building on a lot with building_fill_fraction.
  double lot_frontage_min_m = 12.0;
  double lot_frontage_max_m = 36.0;
  double building_depth_min_m = 10.0;
  double building_depth_max_m = 28.0;
  double building_fill_fraction = 0.8;
  double building_setback_max_m = 4.0;  // behind the sidewalk
  double wall_thickness_m = 0.5;
  double facade_gap_fraction = 0.12;  // share of street-facing wall missing (doors, occlusion)
  double back_wall_visibility = 0.3;  // share of courtyard-facing wall seen from the street

  // Clutter.
  double street_trees_per_100m = 5.0;  // per 100 m of sidewalk
  double garden_trees_per_ha = 20.0;   // inside blocks, in clumps
  double hedges_per_ha = 4.0;
  double parked_car_fill_fraction = 0.5;  // share of kerb parking slots taken
  double pole_spacing_m = 30.0;           // 0: no poles
  double sidewalk_points_per_m = 0.5;     // street furniture, bins, bicycles (per m of kerb)
  double clutter_points_per_ha = 40.0;    // isolated returns off the carriageway

  // The drive.
  int frames = 400;
  int laps = 1;
  double rate_hz = 4.0;
  double speed_min_m_per_s = 4.0;
  double speed_max_m_per_s = 12.0;
  double accel_max_m_per_s2 = 1.0;
  double lateral_accel_max_m_per_s2 = 2.0;
  double corner_radius_m = 10.0;
  double lane_offset_m = 3.0;  // right of the centreline; 0: the road centre

  // Odometry: step' = (1 + scale) * step + noise; dtheta' = dtheta + bias * |step| + noise.
  double odom_scale_error = 0.02;
  double odom_yaw_bias_deg_per_m = 0.01;
  double odom_sigma_x_m = 0.03;
  double odom_sigma_y_m = 0.02;
  double odom_sigma_theta_deg = 0.1;
};

// Throws std::invalid_argument naming the key and what is expected.
void validate(const WorldParams& params);
nlohmann::json to_json(const WorldParams& params);
// Missing keys keep their defaults; unknown keys and wrong types are refused by name.
WorldParams world_params_from_json(const nlohmann::json& j, const std::string& source = "world");
WorldParams load_world_params(const std::filesystem::path& path);

struct GeneratedWorld {
  cv::Mat map;                  // CV_8UC1, 0 / 255
  core::MapInfo info;           // image "map.png", width_px / height_px set
  cv::Mat vegetation;           // CV_8UC1 0 / 255: the occupied map cells that are vegetation
  cv::Mat parked_cars;          // CV_8UC1 0 / 255: the occupied map cells that are parked cars
  std::vector<core::Pose2> gt;  // one per frame, world from body
  std::vector<core::Pose2> odometry;  // gt.size() - 1 steps: frame i to i + 1 in frame i
  std::vector<double> stamps_s;       // i / rate_hz
  std::vector<double> speed_m_per_s;  // GT speed at each frame
  std::vector<std::vector<Eigen::Vector2d>> buildings;  // footprints: 4 corners, counter-
                                                        // clockwise, world frame
  double world_size_m = 0.0;                            // the city's side actually used
  double loop_length_m = 0.0;                           // one lap of the route
};

// Throws std::invalid_argument for invalid params or a loop that cannot fit (world too small).
GeneratedWorld generate_world(const WorldParams& params);

// dir/map.png, map.json, gt.txt (x y theta), odom.txt (dx dy dtheta), stamps.txt, world.json,
// vegetation.png, parked_cars.png; every file written atomically.
void write_generated_world(const GeneratedWorld& world, const WorldParams& params,
                           const std::filesystem::path& dir);

}  // namespace rall::sim
