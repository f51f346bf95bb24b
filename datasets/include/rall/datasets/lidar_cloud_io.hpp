#pragma once
// Lidar sweeps as the two datasets store them, and where their sensors sit on the vehicle.
//
//   Oxford Radar RobotCar  velodyne_left|right/<timestamp_us>.bin  float32 little-endian,
//     PLANAR: N x values, then N y, N z, N intensities (the SDK's python/velodyne.py,
//     load_velodyne_pointcloud, reshapes the flat array to (4, N)). Coordinates are the
//     Velodyne's own frame as the SDK defines it (z down; the SDK's extrinsic turns it by
//     about pi in yaw, so its x axis points backwards on the car), not motion compensated.
//   MulRan                 sensor_data/Ouster/<timestamp_ns>.bin  float32 little-endian,
//     INTERLEAVED: x y z intensity per point, in the Ouster's frame (the MulRan file player's
//     OusterThread reads four floats per point).
//
// Points are returned exactly as stored; the extrinsic (below) carries them into the
// vehicle's base frame (x forward, y left, z up).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rall::datasets {

struct LidarCloud {
  Eigen::Matrix3Xf points;  // column i = (x, y, z) of point i, sensor frame [m]
  std::vector<float> intensities;
  std::size_t dropped_non_finite = 0;  // points the reader skipped (see below)

  std::size_t size() const { return static_cast<std::size_t>(points.cols()); }
};

enum class LidarFormat { kRobotCarVelodyne, kMulRanOuster };

// "robotcar-velodyne" or "mulran-ouster"; throws std::invalid_argument otherwise.
LidarFormat parse_lidar_format(const std::string& name);
std::string lidar_format_name(LidarFormat format);

// Both readers throw base::InputError naming the file when it is missing or unreadable,
// empty, or its size is not a whole number of 16-byte points. A point with any non-finite
// value (NaN, inf: the "no return" marker of some converters) is skipped and counted in
// dropped_non_finite rather than rejecting the sweep; a file whose points are all non-finite
// is an error.
LidarCloud read_robotcar_velodyne_bin(const std::filesystem::path& path);
LidarCloud read_mulran_ouster_bin(const std::filesystem::path& path);
LidarCloud read_lidar_cloud(const std::filesystem::path& path, LidarFormat format);

// The same layouts written (to <path>.tmp, then renamed), for simulated sweeps and tests.
void write_lidar_cloud(const std::filesystem::path& path, const LidarCloud& cloud,
                       LidarFormat format);

struct LidarCloudFile {
  int64_t stamp = 0;  // the file name: us (RobotCar) or ns (MulRan)
  std::filesystem::path path;
};

// The <timestamp>.bin files of a folder in time order (other files are ignored). Throws
// base::InputError naming the folder when it is missing or holds none, or naming a .bin
// whose name is not an integer timestamp.
std::vector<LidarCloudFile> list_lidar_clouds(const std::filesystem::path& folder);

// A sensor's pose in the vehicle's base frame: translation [m] and roll, pitch, yaw [rad]
// composed as R = Rz(yaw) Ry(pitch) Rx(roll) (the convention of the RobotCar SDK's
// build_se3_transform and of MulRan's calibration). base_point = R * sensor_point + t.
struct SensorExtrinsic {
  double x = 0.0, y = 0.0, z = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

Eigen::Isometry3d to_isometry(const SensorExtrinsic& e);
// The inverse of to_isometry (pitch in [-pi/2, pi/2]).
SensorExtrinsic extrinsic_from_isometry(const Eigen::Isometry3d& t);

// The RobotCar SDK's extrinsics/*.txt (github.com/ori-mrg/robotcar-dataset-sdk): each sensor's
// pose relative to the stereo camera, in the dataset's frame convention (x forward, y right,
// z down), "x y z roll pitch yaw".
namespace robotcar_sdk {
inline constexpr SensorExtrinsic kVelodyneLeft{-0.60072,   -0.34077,  -0.26837,
                                               -0.0053948, -0.041998, -3.1337};
inline constexpr SensorExtrinsic kVelodyneRight{-0.61153,  0.55676,   -0.27023,
                                                0.0027052, -0.041999, -3.1357};
inline constexpr SensorExtrinsic kRadar{-0.71813, 0.12, -0.54479, 0.0, 0.05, 0.0};
}  // namespace robotcar_sdk

enum class RobotCarVelodyne { kLeft, kRight };

// The Velodyne's stored frame in the RobotCar base frame, which is the radar's (the frame of
// the radar ground truth and of the release's poses) turned to x forward, y left, z up:
//   base_from_velodyne = Rx(pi) * inverse(stereo_from_radar) * stereo_from_velodyne.
// Rx(pi) = diag(1, -1, -1) is the y-right/z-down -> y-left/z-up change of the base only; the
// points stay in the frame the SDK stores them in.
SensorExtrinsic robotcar_velodyne_extrinsic(RobotCarVelodyne side);

// MulRan's base -> Ouster calibration (calib_base2ouster.txt of the dataset; the same numbers
// in the MulRan authors' github.com/gisbi-kim/mulran-evaluation gt_maker/calib.m and in
// KISS-ICP's MulRan loader):
// x 1.7042, y -0.021, z 1.8047 m; roll 0.0001, pitch 0.0003, yaw 179.6654 degrees. The base is
// the frame of sensor_data/global_pose.csv (x forward, y left, z up).
SensorExtrinsic mulran_ouster_extrinsic();

// The default for a format (RobotCar: the given Velodyne).
SensorExtrinsic default_lidar_extrinsic(LidarFormat format,
                                        RobotCarVelodyne side = RobotCarVelodyne::kLeft);

}  // namespace rall::datasets
