#pragma once
// A binary bird's-eye occupancy map (core's map PNG + map.json) accumulated from lidar sweeps at
// ground-truth poses.
//
// Each point is carried into the vehicle's base frame by the sensor extrinsic; points outside
// the height band [z_min_m, z_max_m] of that frame (the ground below it, overhangs above it)
// or outside [min_range_m, max_range_m] from the sensor are dropped; the rest are placed in the
// world by the vehicle pose and counted in the official cell of world_to_cell. A cell with at
// least min_hits points is occupied (255), every other cell is 0. The map grows with the data:
// its convention_abcd is chosen at the end so that every kept point and every vehicle position
// lies inside, margin_m away from the border.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "rall/datasets/lidar_cloud_io.hpp"

namespace rall::datasets {

struct LidarMapParams {
  double res_m = 0.25;  // as the official maps
  // Height band in the base frame [m]. The defaults suit a base on the ground; `rall map build`
  // estimates the ground when no band is given (see estimate_ground_z).
  double z_min_m = 0.5;
  double z_max_m = 3.5;
  double min_range_m = 3.0;   // from the sensor: drops the vehicle's own body
  double max_range_m = 60.0;  // from the sensor
  int min_hits = 3;           // points in a cell for it to be occupied
  double margin_m = 20.0;     // free border around the data
  int max_side_px = 60000;    // refuse a map wider or taller (a pose file in the wrong unit)
};

// Throws std::invalid_argument naming the parameter when one is out of range.
void validate(const LidarMapParams& params);

struct LidarMapStats {
  std::size_t clouds = 0;
  std::size_t points = 0;  // seen
  std::size_t kept = 0;    // counted in a cell
  std::size_t below_band = 0, above_band = 0, out_of_range = 0;
};

struct LidarMap {
  cv::Mat image;       // CV_8UC1, 0 or 255
  core::MapInfo info;  // image = the name given to finish(); width_px / height_px set
  std::size_t occupied_cells = 0;
};

class LidarMapAccumulator {
 public:
  explicit LidarMapAccumulator(const LidarMapParams& params = {});  // validates
  ~LidarMapAccumulator();
  LidarMapAccumulator(LidarMapAccumulator&&) noexcept;
  LidarMapAccumulator& operator=(LidarMapAccumulator&&) noexcept;

  // Accumulates a sweep taken at world_from_base with the sensor at base_from_sensor. The 2D
  // pose puts the base on the world's ground plane (z = 0, level). Returns the points kept.
  std::size_t add(const LidarCloud& cloud, const core::Pose2& world_from_base,
                  const Eigen::Isometry3d& base_from_sensor);
  std::size_t add(const LidarCloud& cloud, const Eigen::Isometry3d& world_from_base,
                  const Eigen::Isometry3d& base_from_sensor);

  const LidarMapParams& params() const;
  const LidarMapStats& stats() const;
  std::size_t hits(double world_x, double world_y) const;  // points counted in that cell

  // The map so far. Throws std::runtime_error when nothing was added or the map would exceed
  // max_side_px.
  LidarMap finish(const std::filesystem::path& image = "map.png") const;

 private:
  struct Grid;
  LidarMapParams params_;
  LidarMapStats stats_;
  std::unique_ptr<Grid> grid_;
};

// Writes <dir>/map.png and <dir>/map.json, each atomically; returns the json's path.
std::filesystem::path write_lidar_map(const std::filesystem::path& dir, const LidarMap& map);

// The ground's height in the base frame [m]: the densest 0.1 m height bin (refined to the
// median of the points within 0.2 m of it) of the points 3..20 m from the base horizontally,
// where a spinning lidar sees mostly road. nullopt with fewer than 200 such points.
std::optional<double> estimate_ground_z(const LidarCloud& cloud,
                                        const Eigen::Isometry3d& base_from_sensor);

// Vehicle poses with timestamps, in the unit of the sweeps' file names (us or ns).
struct StampedPoses {
  std::vector<int64_t> stamps;
  std::vector<core::Pose2> poses;
};

// "timestamp x y theta" per line (integer timestamp, metres, radians; blank and '#' lines
// skipped). None of the metrics readers fits: their rall format has no timestamp and tum reads
// it as a double, which cannot hold a ns stamp exactly. Throws base::InputError naming file
// and line on a malformed line or a timestamp that does not increase, and on an empty file.
StampedPoses read_stamped_poses(const std::filesystem::path& path);

// The poses of a dataset's own ground truth or a stamped pose file, told apart by content:
//   MulRan sensor_data/global_pose.csv (13 comma-separated numbers; base frame, UTM origin at
//     the first pose, timestamps in ns as the Ouster file names),
//   RobotCar gt/radar_odometry.csv (header with source_radar_timestamp; the rows chained from
//     the first radar scan at the origin, radar frame turned to y left, timestamps in us),
//   anything else: read_stamped_poses.
StampedPoses read_map_poses(const std::filesystem::path& path);

// The pose at `stamp`: linear in x and y, shortest arc in theta between the two poses that
// bracket it (a stamp equal to one gives that pose). nullopt outside [front, back].
std::optional<core::Pose2> interpolate_pose(const StampedPoses& poses, int64_t stamp);

}  // namespace rall::datasets
