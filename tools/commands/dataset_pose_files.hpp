#pragma once
// The datasets' own pose files as `rall evaluate` and `rall convert` read them, beside metrics'
// formats (rall, rall-rel, kitti, tum):
//   robotcar-ro    gt/radar_odometry.csv, relative; chained in file order from --gt-start
//   mulran-global  global_pose.csv, absolute (UTM less the first pose's position)
// Stamps are the sweeps' middles, as the sequences' frames (and so `rall track`'s est.tum) are
// (rall/datasets/sweep_instant.hpp): robotcar-ro chains its radar columns (source_ /
// destination_radar_timestamp, the scans' file names, their first azimuth) and stamps each scan
// 125 ms after its name, within 3 ms of the row's own mid-sweep first columns; mulran-global
// keeps the INS stamps, which a MulRan sequence interpolates at its sweeps' middles.
#include <filesystem>
#include <optional>
#include <string>

#include "rall/core/pose2.hpp"
#include "rall/metrics/trajectory.hpp"

namespace rall::tools {

enum class DatasetPoseFile {
  kRobotCarRadarOdometry,  // "robotcar-ro"
  kMulRanGlobalPose,       // "mulran-global"
};

// nullopt for any other name (one of metrics' formats, or an unknown one).
std::optional<DatasetPoseFile> dataset_pose_file(const std::string& format_name);
const char* dataset_pose_file_name(DatasetPoseFile file);

// `start` (map frame) is where robotcar-ro's first scan is; mulran-global ignores it. Throws
// base::InputError naming the file (and line) on a malformed file, or on a robotcar-ro file
// whose rows do not join consecutive scans.
metrics::Trajectory read_dataset_pose_file(const std::filesystem::path& path, DatasetPoseFile file,
                                           const core::Pose2& start);

}  // namespace rall::tools
