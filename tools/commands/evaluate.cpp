#include <cstdio>
#include <iostream>

#include <cmath>

#include "commands.hpp"
#include "commands/dataset_pose_files.hpp"
#include "evaluate_plots.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/metrics/association.hpp"
#include "rall/metrics/report.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/tools/provenance.hpp"
#include "summary.hpp"

namespace rall::tools {

namespace {

using metrics::TrajectoryFormat;

TrajectoryFormat resolve_format(const std::string& requested, const std::string& path) {
  return requested.empty() ? metrics::detect_trajectory_format(path)
                           : metrics::parse_trajectory_format(requested);
}

// Stamps that name another instant of the sweep move to its middle, as the dataset pose files'
// and rall's outputs are (a sweep of the datasets' 400 azimuths at 4 Hz).
void move_to_mid_sweep(metrics::Trajectory& trajectory, datasets::SweepStamp named) {
  const double offset_s = static_cast<double>(datasets::mid_sweep_offset_ns(named)) * 1e-9;
  for (double& stamp : trajectory.stamps_s) stamp += offset_s;
}

// By timestamp when both sides have stamps (keeping only the pairs, in place), else by index.
nlohmann::json pair_poses(metrics::Trajectory& gt, metrics::Trajectory& est,
                          std::optional<std::vector<metrics::Cov3>>& covariances,
                          const EvaluateArgs& args) {
  if (gt.stamps_s.empty() || est.stamps_s.empty())
    return {{"by", "index"},
            {"why", std::string(gt.stamps_s.empty() ? "the GT" : "the estimate") +
                        " has no stamps (pass --gt-stamps / --est-stamps to pair by time)"}};
  const metrics::AssociationOptions options{args.t_max_diff_s, args.t_offset_s};
  const metrics::Association a = metrics::associate_by_stamp(gt.stamps_s, est.stamps_s, options);
  const std::size_t shorter = std::min(gt.size(), est.size());
  if (2 * a.gt_index.size() < shorter)
    throw std::invalid_argument("only " + std::to_string(a.gt_index.size()) + " of " +
                                std::to_string(shorter) + " poses pair within --t-max-diff " +
                                std::to_string(args.t_max_diff_s) + " s (with --t-offset " +
                                std::to_string(args.t_offset_s) +
                                " s); check the stamps' units and offset");
  if (covariances) {
    std::vector<metrics::Cov3> kept;
    for (std::size_t i : a.est_index)
      if (i < covariances->size()) kept.push_back((*covariances)[i]);
    *covariances = std::move(kept);
  }
  gt = metrics::select_poses(gt, a.gt_index);
  est = metrics::select_poses(est, a.est_index);
  return {{"by", "timestamp"},
          {"matched", a.gt_index.size()},
          {"gt_unmatched", a.gt_unmatched},
          {"est_unmatched", a.est_unmatched},
          {"max_abs_diff_s", a.max_abs_diff_s},
          {"t_max_diff_s", args.t_max_diff_s},
          {"t_offset_s", args.t_offset_s},
          {"gt_stamps_at", datasets::sweep_stamp_name(args.gt_stamps_at)},
          {"est_stamps_at", datasets::sweep_stamp_name(args.est_stamps_at)},
          {"paired_at", "mid-sweep"}};
}

}  // namespace

int run_evaluate(const EvaluateArgs& args) {
  // The datasets' pose files first (dataset_pose_files.hpp), then metrics' formats.
  const std::optional<DatasetPoseFile> est_file = dataset_pose_file(args.format);
  const TrajectoryFormat est_format =
      est_file ? TrajectoryFormat::kTum : resolve_format(args.format, args.est);
  const bool est_relative = !est_file && est_format == TrajectoryFormat::kRallRel;
  const std::string gt_requested = !args.gt_format.empty() ? args.gt_format
                                   : est_relative          ? std::string()
                                                           : args.format;
  const std::optional<DatasetPoseFile> gt_file = dataset_pose_file(gt_requested);
  const TrajectoryFormat gt_format =
      gt_file ? TrajectoryFormat::kTum : resolve_format(gt_requested, args.gt);
  if (gt_format == TrajectoryFormat::kRallRel) {
    throw std::invalid_argument(
        "GT must be absolute poses; pass --gt-format rall, kitti, tum, mulran-global or "
        "robotcar-ro (with --gt-start)");
  }
  const core::Pose2 gt_start{args.gt_start[0], args.gt_start[1], args.gt_start[2] * M_PI / 180.0};
  metrics::Trajectory gt = gt_file ? read_dataset_pose_file(args.gt, *gt_file, gt_start)
                                   : metrics::read_trajectory(args.gt, gt_format);
  if (gt.poses.empty()) throw base::InputError(args.gt + ": no poses");
  const metrics::Pose3& gt_first = gt.poses.front();
  const core::Pose2 est_start{gt_first.translation().x(), gt_first.translation().y(),
                              metrics::yaw_of(gt_first)};
  metrics::Trajectory est =
      est_file       ? read_dataset_pose_file(args.est, *est_file, est_start)
      : est_relative ? metrics::integrate_odometry(gt_first, metrics::read_odometry_steps(args.est))
                     : metrics::read_trajectory(args.est, est_format);

  const double scale = metrics::seconds_per(args.stamps_unit);
  if (!args.gt_stamps.empty()) metrics::attach_stamps(gt, args.gt_stamps, scale);
  if (!args.est_stamps.empty()) metrics::attach_stamps(est, args.est_stamps, scale);
  move_to_mid_sweep(gt, args.gt_stamps_at);
  move_to_mid_sweep(est, args.est_stamps_at);
  std::optional<std::vector<metrics::Cov3>> covariances;
  std::vector<std::filesystem::path> inputs = {args.gt, args.est};
  if (!args.cov.empty()) {
    covariances = metrics::read_covariances(args.cov);
    inputs.emplace_back(args.cov);
  }
  const nlohmann::json association = pair_poses(gt, est, covariances, args);

  if (gt.size() != est.size()) {
    const std::string note =
        "GT has " + std::to_string(gt.size()) + " poses, estimate " + std::to_string(est.size());
    if (args.strict) throw std::invalid_argument(note + " (--strict)");
    std::cerr << "rall evaluate: " << note << "; evaluating the common prefix of "
              << metrics::common_length(gt, est) << "\n";
  }

  if (covariances) {
    if (covariances->size() < metrics::common_length(gt, est)) {
      const std::string note = args.cov + " has " + std::to_string(covariances->size()) +
                               " covariances for " +
                               std::to_string(metrics::common_length(gt, est)) + " poses";
      if (args.strict) throw std::invalid_argument(note + " (--strict)");
      std::cerr << "rall evaluate: " << note << "; NEES uses the first " << covariances->size()
                << "\n";
    }
  }

  metrics::EvaluationOptions options;
  options.ate_align = args.align;
  options.rpg.align = args.rpg_align;
  if (!args.lengths.empty()) options.kitti_lengths_m = args.lengths;
  options.rpe = {args.rpe_delta, args.rpe_unit, args.rpe_all_pairs};

  nlohmann::json report = metrics::evaluate_trajectory(gt, est, covariances, options);
  report["formats"] = {
      {"gt", gt_file ? dataset_pose_file_name(*gt_file) : metrics::format_name(gt_format)},
      {"est", est_file ? dataset_pose_file_name(*est_file) : metrics::format_name(est_format)}};
  if (gt_file == DatasetPoseFile::kRobotCarRadarOdometry)
    report["formats"]["gt_start"] = {
        {"x_m", gt_start.x}, {"y_m", gt_start.y}, {"theta_deg", args.gt_start[2]}};
  report["association"] = association;
  report["provenance"] = make_provenance(inputs, "none");
  print_summary(std::cout, report);
  if (!args.plot_dir.empty())
    for (const auto& file :
         write_evaluation_plots(args.plot_dir, gt, est, options.ate_align, report, args.map))
      std::cout << "plot: " << file.string() << "\n";
  if (!args.out.empty()) {
    base::write_text_atomically(args.out, report.dump(2) + "\n");
    std::cout << "report: " << args.out << "\n";
  }
  return 0;
}

}  // namespace rall::tools
