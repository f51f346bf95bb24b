#include "rall/datasets/pose_file.hpp"

#include "rall/base/atomic_write.hpp"
#include "rall/metrics/trajectory_io.hpp"

namespace rall::datasets {

std::vector<core::Pose2> read_pose2_file(const std::filesystem::path& path) {
  const metrics::Trajectory t = metrics::read_trajectory(path, metrics::TrajectoryFormat::kRall);
  std::vector<core::Pose2> poses;
  poses.reserve(t.size());
  for (const auto& p : t.poses) poses.push_back(core::from_isometry3d(p));
  return poses;
}

metrics::Trajectory to_trajectory(const std::vector<core::Pose2>& poses) {
  metrics::Trajectory t;
  for (const core::Pose2& p : poses) t.poses.push_back(core::to_isometry3d(p));
  return t;
}

void write_pose2_file(const std::filesystem::path& path, const std::vector<core::Pose2>& poses) {
  metrics::write_trajectory(path, to_trajectory(poses), metrics::TrajectoryFormat::kRall);
}

std::vector<core::Pose2> read_odometry_steps_file(const std::filesystem::path& path) {
  std::vector<core::Pose2> steps;
  for (const auto& s : metrics::read_odometry_steps(path)) steps.push_back({s.dx, s.dy, s.dtheta});
  return steps;
}

void write_odometry_steps_file(const std::filesystem::path& path,
                               const std::vector<core::Pose2>& steps) {
  std::string text;
  char line[128];
  for (const core::Pose2& s : steps) {
    std::snprintf(line, sizeof line, "%.9g %.9g %.9g\n", s.x, s.y, s.theta);
    text += line;
  }
  base::write_text_atomically(path, text);
}

}  // namespace rall::datasets
