#pragma once
// Oxford Radar RobotCar ground-truth radar odometry (gt/radar_odometry.csv).
//
// A header names the columns; the ones used are x, y, yaw, source_radar_timestamp and
// destination_radar_timestamp (the latter two are scan file names; the first two columns are
// mid-sweep times that match no file). Row k is the pose of the source scan (the later one)
// in the destination scan's frame, in the dataset's frame: x forward, y right, z down, so yaw
// is clockwise seen from above. The project's frame is x forward, y left, theta CCW:
// (x, y, yaw) becomes (x, -y, -yaw).
#include <cstdint>
#include <filesystem>
#include <vector>

#include "rall/core/pose2.hpp"
#include "rall/metrics/trajectory.hpp"

namespace rall::datasets {

struct RobotCarOdometryRow {
  int64_t source_us = 0;               // the later scan
  int64_t destination_us = 0;          // the earlier scan
  double x = 0.0, y = 0.0, yaw = 0.0;  // dataset frame (y right)
};

// Throws base::InputError naming the file and line on a missing column, a row with the
// wrong number of fields or an unparsable number.
std::vector<RobotCarOdometryRow> read_robotcar_radar_odometry(const std::filesystem::path& csv);

// The dataset's y-right relative pose in the project's y-left frame.
core::Pose2 robotcar_to_project_frame(const RobotCarOdometryRow& row);

struct RobotCarTrajectory {
  std::vector<int64_t> stamps_us;  // the scans reached, from the first
  std::vector<core::Pose2> poses;  // absolute, one per stamp, project frame
  std::size_t joined = 0;          // relative poses used (= poses.size() - 1)
};

// Chains the rows joining consecutive scans of `scan_stamps_us` (strictly increasing) from
// `start`: pose[i + 1] = pose[i] ⊕ step(i -> i + 1). Stops at the first pair that no row joins
// (the trajectory then ends there). Throws std::invalid_argument when the stamps do not increase.
RobotCarTrajectory integrate_robotcar_odometry(const std::vector<RobotCarOdometryRow>& rows,
                                               const std::vector<int64_t>& scan_stamps_us,
                                               const core::Pose2& start = {});

// For the metrics: SE(3) poses on the plane, stamped at their sweeps' middles in seconds (the
// scans' names + 125 ms; sweep_instant.hpp).
metrics::Trajectory to_metrics_trajectory(const RobotCarTrajectory& trajectory);

}  // namespace rall::datasets
