// `rall odometry`: ICP radar odometry over a sequence folder, written in the release's format.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands/commands.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/base/json_reader.hpp"
#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/core/progress.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/sequence.hpp"
#include "rall/metrics/report.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

core::RadarOdometryParams load_odometry_params(const std::string& path) {
  if (path.empty()) return {};
  return core::radar_odometry_params_from_json(base::read_json_file(path), path);
}

}  // namespace

int run_odometry(const OdometryArgs& args) {
  const datasets::Sequence sequence = datasets::Sequence::open(args.sequence);
  core::RadarOdometry odometry(load_odometry_params(args.params));
  std::vector<core::Pose2> steps, poses = {sequence.frame(0).gt};
  std::vector<metrics::Cov3> covariances;
  nlohmann::json status_counts = nlohmann::json::object();
  double features_ms = 0.0, icp_ms = 0.0;
  core::Progress progress("odometry: frame", core::progress_mode(args.quiet));
  for (std::size_t i = 0; i < sequence.size(); ++i) {
    const core::PolarScan scan = sequence.scan(i);
    const core::OdometryStep step = odometry.process(scan);
    if (i > 0) {
      steps.push_back(step.step);
      covariances.push_back(step.covariance);
      poses.push_back(core::compose(poses.back(), step.step));
      status_counts[core::to_string(step.status)] =
          status_counts.value(core::to_string(step.status), 0) + 1;
      features_ms += step.features_ms;
      icp_ms += step.icp_ms;
    }
    progress.update(static_cast<long long>(i + 1), static_cast<long long>(sequence.size()));
  }
  progress.finish();
  datasets::write_odometry_steps_file(args.out, steps);
  if (!args.cov.empty()) metrics::write_covariances(args.cov, covariances);
  if (!args.tum.empty() || !args.kitti.empty()) {
    metrics::Trajectory stamped = datasets::to_trajectory(poses);
    for (std::size_t i = 0; i < poses.size(); ++i)
      stamped.stamps_s.push_back(static_cast<double>(sequence.frame(i).stamp_ns) * 1e-9);
    if (!args.tum.empty())
      metrics::write_trajectory(args.tum, stamped, metrics::TrajectoryFormat::kTum);
    if (!args.kitti.empty())
      metrics::write_trajectory(args.kitti, stamped, metrics::TrajectoryFormat::kKitti);
  }
  std::cout << "rall odometry: " << steps.size() << " steps of " << sequence.description().name
            << " -> " << args.out << "\n";
  if (!args.report.empty()) {
    nlohmann::json report = metrics::evaluate_trajectory(
        datasets::to_trajectory(sequence.gt_poses()), datasets::to_trajectory(poses), std::nullopt,
        metrics::EvaluationOptions{});
    const double n = std::max<std::size_t>(1, steps.size());
    report["odometry"] = {{"status_counts", status_counts},
                          {"features_ms_per_frame", features_ms / n},
                          {"icp_ms_per_frame", icp_ms / n},
                          {"params", core::to_json(odometry.params())}};
    report["sequence"] = sequence.description().name;
    report["provenance"] = make_provenance({fs::path(args.sequence) / "sequence.json"},
                                           datasets::name_of(sequence.description().radar_source));
    base::write_text_atomically(args.report, report.dump(2) + "\n");
    std::cout << "wrote " << args.report
              << " (radar_source: " << datasets::name_of(sequence.description().radar_source)
              << ")\n";
  }
  return 0;
}

}  // namespace rall::tools
