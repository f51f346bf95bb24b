#pragma once
// Planar pose files of the release format ("x y theta" per line), as core::Pose2.
#include <filesystem>
#include <vector>

#include "rall/core/pose2.hpp"
#include "rall/metrics/trajectory.hpp"

namespace rall::datasets {

// Planar poses as the metrics module's SE(3) trajectory (no stamps).
metrics::Trajectory to_trajectory(const std::vector<core::Pose2>& poses);

// Throws base::InputError naming the file and line on a malformed or non-finite line.
std::vector<core::Pose2> read_pose2_file(const std::filesystem::path& path);
// Atomically, with the precision metrics::write_trajectory uses.
void write_pose2_file(const std::filesystem::path& path, const std::vector<core::Pose2>& poses);
// Release odometry ("dx dy dtheta": step i moves frame i to i + 1 in frame i's body frame).
std::vector<core::Pose2> read_odometry_steps_file(const std::filesystem::path& path);
void write_odometry_steps_file(const std::filesystem::path& path,
                               const std::vector<core::Pose2>& steps);

}  // namespace rall::datasets
