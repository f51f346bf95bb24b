// `rall`: the command line of the radar-localization harness.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "cli_registry.hpp"
#include "commands/commands.hpp"
#include "rall/core/allocator_tuning.hpp"
#include "rall/metrics/input_error.hpp"
#include "rall/tools/data_home.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/tracking_table.hpp"

#include <nlohmann/json.hpp>

int main(int argc, char** argv) {
  using namespace rall::tools;
  namespace fs = std::filesystem;
  rall::core::keep_freed_memory_for_reuse();
  set_command_line(argc, argv);
  CLI::App app{"rall: radar localization on lidar maps, evaluation and benchmark harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_line(), "Print the version and the commit, then exit");

  EvaluateArgs ev;
  auto* evaluate = app.add_subcommand("evaluate", "Evaluate an estimated trajectory against GT");
  evaluate->add_option("--gt", ev.gt, "Ground-truth trajectory")
      ->required()
      ->check(CLI::ExistingFile);
  evaluate->add_option("--est", ev.est, "Estimated trajectory")
      ->required()
      ->check(CLI::ExistingFile);
  evaluate->add_option("--format", ev.format, "rall | rall-rel | kitti | tum (default: detect)");
  evaluate->add_option("--gt-format", ev.gt_format, "GT format when it differs from --format");
  evaluate->add_option("--cov", ev.cov, "Per-frame covariances (9 numbers per line)")
      ->check(CLI::ExistingFile);
  evaluate->add_option("--align", ev.align, "ATE alignment: none | first | se2 | se3 | sim3")
      ->capture_default_str();
  evaluate->add_option("--rpg-align", ev.rpg_align, "Alignment whose scale RPG uses")
      ->capture_default_str();
  evaluate->add_option("--lengths", ev.lengths, "KITTI segment lengths in metres")->delimiter(',');
  evaluate->add_flag("--strict", ev.strict, "Different lengths of GT and estimate are an error");
  evaluate->add_option("--plot", ev.plot_dir,
                       "Write the trajectory coloured by error, error against distance and KITTI "
                       "drift against segment length (PNG + CSV) into this folder");
  evaluate->add_option("--map", ev.map, "map.json: draw the trajectory plot over this map")
      ->check(CLI::ExistingFile);
  evaluate
      ->add_option("--gt-stamps", ev.gt_stamps, "Stamps of the GT poses (first number per line)")
      ->check(CLI::ExistingFile);
  evaluate->add_option("--est-stamps", ev.est_stamps, "Stamps of the estimated poses")
      ->check(CLI::ExistingFile);
  evaluate
      ->add_option("--stamps-unit", ev.stamps_unit, "Unit of the stamps files: s | ms | us | ns")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}))
      ->capture_default_str();
  evaluate
      ->add_option("--t-max-diff", ev.t_max_diff_s,
                   "Largest stamp difference of a pair [s] (pairing by time, as evo's t_max_diff)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  evaluate->add_option("--t-offset", ev.t_offset_s, "Added to the estimate's stamps [s]")
      ->capture_default_str();
  evaluate->add_option("--rpe-delta", ev.rpe_delta, "RPE pair distance (in --rpe-unit)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  evaluate->add_option("--rpe-unit", ev.rpe_unit, "frames | m (metres of GT path)")
      ->check(CLI::IsMember({"frames", "m"}))
      ->capture_default_str();
  evaluate->add_flag("--all-pairs", ev.rpe_all_pairs,
                     "RPE from every pose, not consecutive pairs (evo's --all_pairs)");
  evaluate->add_option("--out", ev.out, "Write the JSON report here");

  ConvertArgs cv;
  auto* convert = app.add_subcommand("convert", "Convert a trajectory between formats");
  convert->add_option("--in", cv.in, "Input trajectory")->required()->check(CLI::ExistingFile);
  convert->add_option("--from", cv.from, "rall | rall-rel | kitti | tum (default: detect)")
      ->check(CLI::IsMember({"rall", "rall-rel", "kitti", "tum"}));
  convert->add_option("--to", cv.to, "rall | rall-rel | kitti | tum")
      ->required()
      ->check(CLI::IsMember({"rall", "rall-rel", "kitti", "tum"}));
  convert->add_option("--out", cv.out, "Output file (written atomically)")->required();
  convert->add_option("--stamps", cv.stamps, "Stamps of the poses (first number per line)")
      ->check(CLI::ExistingFile);
  convert->add_option("--stamps-unit", cv.stamps_unit, "s | ms | us | ns")
      ->check(CLI::IsMember({"s", "ms", "us", "ns"}))
      ->capture_default_str();
  convert->add_option("--start", cv.start, "X Y THETA_DEG where rall-rel steps begin")
      ->expected(3)
      ->capture_default_str();

  TableRoArgs ro;
  auto* table = app.add_subcommand("table", "Regenerate one of the paper's tables");
  table->require_subcommand(1);
  auto* table_ro = table->add_subcommand("ro", "Release odometry vs GT (the 'Our RO' columns)");
  table_ro->add_option("--data", ro.data, "The release's data folder (rall-official)")
      ->required()
      ->check(CLI::ExistingDirectory);
  table_ro->add_option("--out", ro.out, "Output folder for ro_table.json and ro_table.md")
      ->required();
  table_ro->add_option("--paper", ro.paper, "paper_values.json (default: results/ of the source)");
  table_ro->add_option("--threads", ro.threads, "Worker threads")->capture_default_str();
  std::string tracking_runs, tracking_out, tracking_paper;
  auto* table_tracking =
      table->add_subcommand("tracking", "Global-trajectory table from `rall track` runs");
  table_tracking->add_option("--runs", tracking_runs, "Folder of run folders (report.json each)")
      ->required()
      ->check(CLI::ExistingDirectory);
  table_tracking->add_option("--out", tracking_out, "Folder for tracking_table.json and .md")
      ->required();
  table_tracking->add_option("--paper", tracking_paper,
                             "paper_values.json (default: results/ of the source)");

  TableRealArgs tr;
  auto* table_real = table->add_subcommand(
      "real", "The measurement model on real radar, beside MAD, zero and simulated scans");
  table_real
      ->add_option("--data", tr.data,
                   "Folder holding rall-official/, robotcar-sample/ and mulran-sample/")
      ->required()
      ->check(CLI::ExistingDirectory);
  table_real->add_option("--weights", tr.weights, "Model files (one row each)")
      ->required()
      ->check(CLI::ExistingFile);
  table_real->add_option("--sequence", tr.sequences, "A real sequence folder (repeatable)")
      ->check(CLI::ExistingDirectory);
  table_real->add_option("--out", tr.out, "Folder for real_radar.json and .md")
      ->capture_default_str();
  table_real->add_option("--offsets-per-scan", tr.offsets_per_scan, "Per scan of a multi-scan set")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  table_real->add_option("--single-scan-offsets", tr.single_scan_offsets, "For the MulRan frame")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  table_real->add_option("--sequence-frames", tr.sequence_frames, "Frames used per --sequence")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  table_real->add_option("--seed", tr.seed, "Offsets and simulated scans")->capture_default_str();
  table_real->add_option("--threads", tr.threads, "Torch threads")->capture_default_str();
  table_real
      ->add_option(
          "--precision", tr.precision,
          "Network arithmetic: fp32 (reference) | bf16 (oneDNN) | auto (bf16 where the CPU "
          "has it natively; see results/bench/README.md)")
      ->check(CLI::IsMember({"fp32", "bf16", "auto"}))
      ->capture_default_str();
  table_real->add_flag("--quiet", tr.quiet, "No progress lines");
  table_real->add_flag("--check-ground-truth", tr.check_ground_truth,
                       "Record where map correlation would move each scan's pose (slow)");

  CheckArgs ck;
  auto* check = app.add_subcommand("check", "Compare a report with a committed baseline");
  check->add_option("--baseline", ck.baseline, "Baseline JSON")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--report", ck.report, "Fresh JSON report")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--rel-tol", ck.rel, "Relative tolerance")->capture_default_str();
  check->add_option("--abs-tol", ck.abs, "Absolute tolerance")->capture_default_str();
  check->add_option("--tolerance", ck.overrides, "Per-key override PATTERN=REL[,ABS]");
  check->add_option("--ignore", ck.ignore, "Key pattern to skip (provenance always is)");

  EmbedArgs em;
  auto* embed = app.add_subcommand("embed", "Run the embedding networks on a scan and a map image");
  embed->add_option("--weights", em.weights, "safetensors weights (official names)")
      ->required()
      ->check(CLI::ExistingFile);
  embed->add_option("--scan", em.scan, "8-bit radar image, sides divisible by 16")
      ->required()
      ->check(CLI::ExistingFile);
  embed->add_option("--map", em.map, "8-bit map image, sides divisible by 16")
      ->required()
      ->check(CLI::ExistingFile);
  embed->add_option("--out", em.out, "Output folder for the four .npy files")->required();
  embed->add_option("--threads", em.threads, "CPU threads")->capture_default_str();

  DemoArgs demo;
  auto* demo_cmd = app.add_subcommand(
      "demo", "The built-in main job: procedural world, simulated radar, report (no downloads)");
  demo_cmd->add_option("--out", demo.out, "Output folder")->capture_default_str();
  demo_cmd->add_option("--seed", demo.seed, "Random seed")->capture_default_str();
  demo_cmd->add_option("--frames", demo.frames, "Frames at 4 Hz (300 or more)")
      ->capture_default_str();
  demo_cmd->add_option("--threads", demo.threads, "Render and torch threads")
      ->capture_default_str();
  demo_cmd
      ->add_option(
          "--precision", demo.precision,
          "Network arithmetic: fp32 (reference) | bf16 (oneDNN) | auto (bf16 where the CPU "
          "has it natively; see results/bench/README.md)")
      ->check(CLI::IsMember({"fp32", "bf16", "auto"}))
      ->capture_default_str();
  demo_cmd->add_flag("--quiet", demo.quiet, kQuietHelp);
  demo_cmd->add_option("--weights", demo.weights,
                       "Model for the localization (default: the committed quick model)");

  RadarToCartArgs rc;
  auto* radar_to_cart =
      app.add_subcommand("radar-to-cart", "Convert a polar radar scan to a cartesian 8-bit PNG");
  radar_to_cart->add_option("--input", rc.input, "RobotCar PNG, MulRan polar PNG or MulRan ray CSV")
      ->required()
      ->check(CLI::ExistingFile);
  radar_to_cart->add_option("--size", rc.size, "Output width and height in pixels")
      ->capture_default_str()
      ->check(CLI::Range(1, 16384));
  radar_to_cart->add_option("--res", rc.res, "Output resolution in metres per pixel")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  radar_to_cart->add_option("--out", rc.out, "Output PNG (written atomically)")->required();
  radar_to_cart
      ->add_option("--format", rc.format, "robotcar | mulran-polar | mulran-ray (default: detect)")
      ->check(CLI::IsMember({"robotcar", "mulran-polar", "mulran-ray"}));
  radar_to_cart->add_option("--sampling", rc.sampling, "bilinear | nearest")
      ->capture_default_str()
      ->check(CLI::IsMember({"bilinear", "nearest"}));
  radar_to_cart
      ->add_option("--range-res", rc.range_res,
                   "Metres per range bin (default: 0.0432 RobotCar, 0.05952 MulRan)")
      ->check(CLI::PositiveNumber);
  radar_to_cart->add_option("--gain", rc.gain, "Multiply intensities (saturating), for viewing")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);

  auto registered_commands = register_dataset_commands(app);
  for (auto& c : register_localization_commands(app)) registered_commands.push_back(c);
  for (auto& c : register_reproduce_commands(app)) registered_commands.push_back(c);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every parse or validation error is bad input (exit 2).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& registered : registered_commands)
      if (*registered.command) return registered.run();
    if (*evaluate) return run_evaluate(ev);
    if (*convert) return run_convert(cv);
    if (*table_ro) return run_table_ro(ro);
    if (*table_tracking)
      return run_table_tracking(
          tracking_runs, tracking_out,
          tracking_paper.empty() ? results_file("paper_values.json") : fs::path(tracking_paper));
    if (*table_real) return run_table_real(tr);
    if (*check) return run_check(ck);
    if (*embed) return run_embed(em);
    if (*demo_cmd) return run_demo(demo);
    if (*radar_to_cart) return run_radar_to_cart(rc);
  } catch (const rall::metrics::InputError& e) {
    std::cerr << "rall: bad input: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "rall: bad input: " << e.what() << "\n";
    return 2;
  } catch (const nlohmann::json::parse_error& e) {
    std::cerr << "rall: bad input: a JSON file does not parse: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rall: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
