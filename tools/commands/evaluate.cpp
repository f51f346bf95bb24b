#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "rall/metrics/input_error.hpp"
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

}  // namespace

int run_evaluate(const EvaluateArgs& args) {
  const TrajectoryFormat est_format = resolve_format(args.format, args.est);
  const std::string gt_requested = !args.gt_format.empty()                    ? args.gt_format
                                   : est_format == TrajectoryFormat::kRallRel ? std::string()
                                                                              : args.format;
  const TrajectoryFormat gt_format = resolve_format(gt_requested, args.gt);
  if (gt_format == TrajectoryFormat::kRallRel) {
    throw std::invalid_argument("GT must be absolute poses; pass --gt-format rall, kitti or tum");
  }
  const metrics::Trajectory gt = metrics::read_trajectory(args.gt, gt_format);
  const metrics::Trajectory est =
      est_format == TrajectoryFormat::kRallRel
          ? metrics::integrate_odometry(gt.poses.front(), metrics::read_odometry_steps(args.est))
          : metrics::read_trajectory(args.est, est_format);

  if (gt.size() != est.size()) {
    const std::string note =
        "GT has " + std::to_string(gt.size()) + " poses, estimate " + std::to_string(est.size());
    if (args.strict) throw std::invalid_argument(note + " (--strict)");
    std::cerr << "rall evaluate: " << note << "; evaluating the common prefix of "
              << metrics::common_length(gt, est) << "\n";
  }

  std::optional<std::vector<metrics::Cov3>> covariances;
  std::vector<std::filesystem::path> inputs = {args.gt, args.est};
  if (!args.cov.empty()) {
    covariances = metrics::read_covariances(args.cov);
    inputs.emplace_back(args.cov);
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
  options.ate_align = metrics::parse_alignment(args.align);
  options.rpg.align = metrics::parse_alignment(args.rpg_align);
  if (!args.lengths.empty()) options.kitti_lengths_m = args.lengths;

  nlohmann::json report = metrics::evaluate_trajectory(gt, est, covariances, options);
  report["formats"] = {{"gt", metrics::format_name(gt_format)},
                       {"est", metrics::format_name(est_format)}};
  report["provenance"] = make_provenance(inputs, "none");
  print_summary(std::cout, report);
  if (!args.out.empty()) {
    metrics::write_text_atomically(args.out, report.dump(2) + "\n");
    std::cout << "report: " << args.out << "\n";
  }
  return 0;
}

}  // namespace rall::tools
