// `rall convert`: a trajectory from any format we read (dataset_pose_files.hpp's too) into any
// format we write.
#include <cmath>
#include <iostream>

#include "commands.hpp"
#include "commands/dataset_pose_files.hpp"
#include "rall/metrics/trajectory_io.hpp"

namespace rall::tools {

int run_convert(const ConvertArgs& args) {
  using metrics::TrajectoryFormat;
  const std::optional<DatasetPoseFile> dataset_file = dataset_pose_file(args.from);
  const TrajectoryFormat from = dataset_file        ? TrajectoryFormat::kTum
                                : args.from.empty() ? metrics::detect_trajectory_format(args.in)
                                                    : metrics::parse_trajectory_format(args.from);
  const TrajectoryFormat to = metrics::parse_trajectory_format(args.to);
  metrics::Trajectory trajectory;
  if (args.start.size() != 3) throw std::invalid_argument("--start needs X Y THETA_DEG");
  if (dataset_file) {
    trajectory = read_dataset_pose_file(
        args.in, *dataset_file, {args.start[0], args.start[1], args.start[2] * M_PI / 180.0});
  } else if (from == TrajectoryFormat::kRallRel) {
    trajectory = metrics::integrate_odometry(
        metrics::pose_from_xytheta(args.start[0], args.start[1], args.start[2] * M_PI / 180.0),
        metrics::read_odometry_steps(args.in));
  } else {
    trajectory = metrics::read_trajectory(args.in, from);
  }
  if (!args.stamps.empty())
    metrics::attach_stamps(trajectory, args.stamps, metrics::seconds_per(args.stamps_unit));
  if (to == TrajectoryFormat::kTum && trajectory.stamps_s.empty())
    throw std::invalid_argument(args.in + " has no stamps; TUM needs them (pass --stamps F)");
  metrics::write_trajectory(args.out, trajectory, to);
  std::cout << "rall convert: " << trajectory.size() << " poses, "
            << (dataset_file ? dataset_pose_file_name(*dataset_file) : metrics::format_name(from))
            << " -> " << metrics::format_name(to) << ": " << args.out << "\n";
  return 0;
}

}  // namespace rall::tools
