// CLI11 wiring of `rall evaluate`, `rall convert` and `rall check`.
#include <memory>

#include "cli_registry.hpp"
#include "commands/commands.hpp"

namespace rall::tools {

std::vector<RegisteredCommand> register_evaluation_commands(CLI::App& app) {
  auto ev = std::make_shared<EvaluateArgs>();
  auto* evaluate = app.add_subcommand("evaluate", "Evaluate an estimated trajectory against GT");
  evaluate->add_option("--gt", ev->gt, "Ground-truth trajectory")
      ->required()
      ->check(CLI::ExistingFile);
  evaluate->add_option("--est", ev->est, "Estimated trajectory")
      ->required()
      ->check(CLI::ExistingFile);
  evaluate->add_option("--format", ev->format,
                       "rall | rall-rel | kitti | tum | robotcar-ro (RobotCar radar_odometry.csv) "
                       "| mulran-global (MulRan global_pose.csv) (default: detect)");
  evaluate->add_option("--gt-format", ev->gt_format, "GT format when it differs from --format");
  evaluate
      ->add_option("--gt-start", ev->gt_start,
                   "X Y THETA_DEG: the map pose of a robotcar-ro GT's first scan (default 0 0 0)")
      ->expected(3);
  evaluate->add_option("--cov", ev->cov, "Per-frame covariances (9 numbers per line)")
      ->check(CLI::ExistingFile);
  const auto& alignments = metrics::alignments();
  add_choice(evaluate, "--align", ev->align, alignments, "ATE alignment");
  add_choice(evaluate, "--rpg-align", ev->rpg_align, alignments, "Alignment whose scale RPG uses");
  evaluate->add_option("--lengths", ev->lengths, "KITTI segment lengths in metres")->delimiter(',');
  evaluate->add_flag("--strict", ev->strict, "Different lengths of GT and estimate are an error");
  evaluate->add_option("--plot", ev->plot_dir,
                       "Write the trajectory coloured by error, error against distance and KITTI "
                       "drift against segment length (PNG + CSV) into this folder");
  evaluate->add_option("--map", ev->map, "map.json: draw the trajectory plot over this map")
      ->check(CLI::ExistingFile);
  evaluate
      ->add_option("--gt-stamps", ev->gt_stamps, "Stamps of the GT poses (first number per line)")
      ->check(CLI::ExistingFile);
  evaluate->add_option("--est-stamps", ev->est_stamps, "Stamps of the estimated poses")
      ->check(CLI::ExistingFile);
  add_choice(evaluate, "--stamps-unit", ev->stamps_unit, metrics::stamp_units(),
             "Unit of the stamps files");
  const auto& sweep_stamps = datasets::sweep_stamps();
  add_choice(evaluate, "--gt-stamps-at", ev->gt_stamps_at, sweep_stamps,
             "The sweep instant the GT's stamps name; moved to mid-sweep before pairing "
             "(first-azimuth: RobotCar scan names, last-azimuth: MulRan radar files)");
  add_choice(evaluate, "--est-stamps-at", ev->est_stamps_at, sweep_stamps,
             "The sweep instant the estimate's stamps name (rall's own outputs: mid-sweep)");
  evaluate
      ->add_option("--t-max-diff", ev->t_max_diff_s,
                   "Largest stamp difference of a pair [s] (pairing by time, as evo's t_max_diff)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  evaluate->add_option("--t-offset", ev->t_offset_s, "Added to the estimate's stamps [s]")
      ->capture_default_str();
  evaluate->add_option("--rpe-delta", ev->rpe_delta, "RPE pair distance (in --rpe-unit)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add_choice(evaluate, "--rpe-unit", ev->rpe_unit, metrics::rpe_units(),
             "Unit of --rpe-delta: frames, or metres of GT path");
  evaluate->add_flag("--all-pairs", ev->rpe_all_pairs,
                     "RPE from every pose, not consecutive pairs (evo's --all_pairs)");
  evaluate->add_option("--out", ev->out, "Write the JSON report here");

  auto cv = std::make_shared<ConvertArgs>();
  auto* convert = app.add_subcommand("convert", "Convert a trajectory between formats");
  convert->add_option("--in", cv->in, "Input trajectory")->required()->check(CLI::ExistingFile);
  convert
      ->add_option("--from", cv->from,
                   "rall | rall-rel | kitti | tum | robotcar-ro | mulran-global (default: detect)")
      ->check(CLI::IsMember({"rall", "rall-rel", "kitti", "tum", "robotcar-ro", "mulran-global"}));
  convert->add_option("--to", cv->to, "rall | rall-rel | kitti | tum")
      ->required()
      ->check(CLI::IsMember({"rall", "rall-rel", "kitti", "tum"}));
  convert->add_option("--out", cv->out, "Output file (written atomically)")->required();
  convert->add_option("--stamps", cv->stamps, "Stamps of the poses (first number per line)")
      ->check(CLI::ExistingFile);
  add_choice(convert, "--stamps-unit", cv->stamps_unit, metrics::stamp_units(),
             "Unit of the stamps file");
  convert
      ->add_option("--start", cv->start,
                   "X Y THETA_DEG where rall-rel steps (or robotcar-ro's first scan) begin")
      ->expected(3)
      ->capture_default_str();

  auto ck = std::make_shared<CheckArgs>();
  auto* check = app.add_subcommand("check", "Compare a report with a committed baseline");
  check->add_option("--baseline", ck->baseline, "Baseline JSON")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--report", ck->report, "Fresh JSON report")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--rel-tol", ck->rel, "Relative tolerance")->capture_default_str();
  check->add_option("--abs-tol", ck->abs, "Absolute tolerance")->capture_default_str();
  check->add_option("--tolerance", ck->overrides, "Per-key override PATTERN=REL[,ABS]");
  check->add_option("--ignore", ck->ignore, "Key pattern to skip (provenance always is)");
  return {{evaluate, [ev] { return run_evaluate(*ev); }},
          {convert, [cv] { return run_convert(*cv); }},
          {check, [ck] { return run_check(*ck); }}};
}

}  // namespace rall::tools
