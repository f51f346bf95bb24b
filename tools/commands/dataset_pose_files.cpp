#include "commands/dataset_pose_files.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "rall/base/input_error.hpp"
#include "rall/datasets/mulran_global_pose.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/robotcar_odometry.hpp"

namespace rall::tools {

namespace {

metrics::Trajectory read_robotcar_ro(const std::filesystem::path& path, const core::Pose2& start) {
  const std::vector<datasets::RobotCarOdometryRow> rows =
      datasets::read_robotcar_radar_odometry(path);
  if (rows.empty()) base::throw_input_error(path.string(), 0, "no rows after the header");
  std::vector<int64_t> scans = {rows.front().destination_us};
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].destination_us != scans.back() || rows[i].source_us <= scans.back())
      base::throw_input_error(path.string(), i + 2,
                              "row does not continue the chain: destination_radar_timestamp " +
                                  std::to_string(rows[i].destination_us) + ", expected " +
                                  std::to_string(scans.back()) + " and a later source");
    scans.push_back(rows[i].source_us);
  }
  return datasets::to_metrics_trajectory(datasets::integrate_robotcar_odometry(rows, scans, start));
}

metrics::Trajectory read_mulran_global(const std::filesystem::path& path) {
  const datasets::MulRanGlobalPoses g = datasets::read_mulran_global_pose(path);
  metrics::Trajectory t = datasets::to_trajectory(g.poses);
  for (int64_t ns : g.stamps_ns) t.stamps_s.push_back(static_cast<double>(ns) * 1e-9);  // INS
  return t;
}

}  // namespace

std::optional<DatasetPoseFile> dataset_pose_file(const std::string& format_name) {
  if (format_name == "robotcar-ro") return DatasetPoseFile::kRobotCarRadarOdometry;
  if (format_name == "mulran-global") return DatasetPoseFile::kMulRanGlobalPose;
  return std::nullopt;
}

const char* dataset_pose_file_name(DatasetPoseFile file) {
  return file == DatasetPoseFile::kRobotCarRadarOdometry ? "robotcar-ro" : "mulran-global";
}

metrics::Trajectory read_dataset_pose_file(const std::filesystem::path& path, DatasetPoseFile file,
                                           const core::Pose2& start) {
  return file == DatasetPoseFile::kRobotCarRadarOdometry ? read_robotcar_ro(path, start)
                                                         : read_mulran_global(path);
}

}  // namespace rall::tools
