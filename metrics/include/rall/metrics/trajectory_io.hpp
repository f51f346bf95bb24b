#pragma once
// Reading and writing trajectories in the formats the project exchanges:
//   rall      x y theta                      (absolute, metres and radians, one pose per line)
//   rall-rel  dx dy dtheta                   (release odometry: step i moves frame i to i+1 in
//                                             frame i's body frame)
//   kitti     12 numbers, 3x4 row-major      (full SE(3))
//   tum       t x y z qx qy qz qw
// Covariances (cov.txt): 9 numbers per line, row-major 3x3 over (x, y, theta).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rall/base/named_choices.hpp"
#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

enum class TrajectoryFormat { kRall, kRallRel, kKitti, kTum };

TrajectoryFormat parse_trajectory_format(const std::string& name);  // throws on unknown
std::string format_name(TrajectoryFormat format);

struct OdometryStep {
  double dx, dy, dtheta;
};

// Format detection from column counts: 12 -> kitti, 8 -> tum; anything else needs --format.
TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path);

// Absolute trajectories (rall, kitti, tum). rall-rel is refused here: use read_odometry_steps.
Trajectory read_trajectory(const std::filesystem::path& path, TrajectoryFormat format);
std::vector<OdometryStep> read_odometry_steps(const std::filesystem::path& path);
std::vector<Cov3> read_covariances(const std::filesystem::path& path);

// The unit of a stamps file's numbers.
enum class StampUnit { kSeconds, kMilliseconds, kMicroseconds, kNanoseconds };  // s ms us ns
const base::NamedChoices<StampUnit>& stamp_units();                             // s | ms | us | ns
double seconds_per(StampUnit unit);
// One stamp per non-empty, non-comment line: its first number times `seconds_per_unit` (a
// RobotCar radar.timestamps file in us, a list of stamps, a TUM file). Errors name file and line.
std::vector<double> read_stamps_file(const std::filesystem::path& path, double seconds_per_unit);
// Sets trajectory.stamps_s from a stamps file, which must hold one stamp per pose.
void attach_stamps(Trajectory& trajectory, const std::filesystem::path& path,
                   double seconds_per_unit);

// Dead reckoning as the release's filter does it: x' = x + R(theta) [dx dy], theta' = theta +
// dtheta. Returns steps.size() + 1 poses starting at `start`.
Trajectory integrate_odometry(const Pose3& start, const std::vector<OdometryStep>& steps);

// Atomic writes: the file appears complete or not at all.
void write_trajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                      TrajectoryFormat format);
void write_covariances(const std::filesystem::path& path, const std::vector<Cov3>& covariances);

}  // namespace rall::metrics
