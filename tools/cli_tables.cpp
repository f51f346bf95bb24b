// CLI11 wiring of `rall table ro | tracking | real`.
#include <memory>

#include "cli_registry.hpp"
#include "commands/commands.hpp"
#include "rall/tools/data_home.hpp"
#include "rall/tools/tracking_table.hpp"

namespace rall::tools {

std::vector<RegisteredCommand> register_table_commands(CLI::App& app) {
  auto ro = std::make_shared<TableRoArgs>();
  auto* table = app.add_subcommand("table", "Regenerate one of the paper's tables");
  table->require_subcommand(1);
  auto* table_ro = table->add_subcommand("ro", "Release odometry vs GT (the 'Our RO' columns)");
  table_ro->add_option("--data", ro->data, "The release's data folder (rall-official)")
      ->required()
      ->check(CLI::ExistingDirectory);
  table_ro->add_option("--out", ro->out, "Output folder for ro_table.json and ro_table.md")
      ->required();
  table_ro->add_option("--paper", ro->paper, "paper_values.json (default: results/ of the source)");
  table_ro->add_option("--threads", ro->threads, "Worker threads")->capture_default_str();
  auto tt = std::make_shared<TableTrackingArgs>();
  auto* table_tracking =
      table->add_subcommand("tracking", "Global-trajectory table from `rall track` runs");
  table_tracking->add_option("--runs", tt->runs, "Folder of run folders (report.json each)")
      ->required()
      ->check(CLI::ExistingDirectory);
  table_tracking->add_option("--out", tt->out, "Folder for tracking_table.json and .md")
      ->required();
  table_tracking->add_option("--paper", tt->paper,
                             "paper_values.json (default: results/ of the source)");

  auto tr = std::make_shared<TableRealArgs>();
  auto* table_real = table->add_subcommand(
      "real", "The measurement model on real radar, beside MAD, zero and simulated scans");
  table_real
      ->add_option("--data", tr->data,
                   "Folder holding rall-official/, robotcar-sample/ and mulran-sample/")
      ->required()
      ->check(CLI::ExistingDirectory);
  table_real->add_option("--weights", tr->weights, "Model files (one row each)")
      ->required()
      ->check(CLI::ExistingFile);
  table_real->add_option("--sequence", tr->sequences, "A real sequence folder (repeatable)")
      ->check(CLI::ExistingDirectory);
  table_real->add_option("--out", tr->out, "Folder for real_radar.json and .md")
      ->capture_default_str();
  table_real->add_option("--offsets-per-scan", tr->offsets_per_scan, "Per scan of a multi-scan set")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  table_real->add_option("--single-scan-offsets", tr->single_scan_offsets, "For the MulRan frame")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  table_real->add_option("--sequence-frames", tr->sequence_frames, "Frames used per --sequence")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  table_real->add_option("--seed", tr->seed, "Offsets and simulated scans")->capture_default_str();
  table_real->add_option("--threads", tr->threads, "Torch threads")->capture_default_str();
  add_precision_option(table_real, tr->precision, tr->conv_kernel);
  table_real->add_flag("--quiet", tr->quiet, "No progress lines");
  table_real->add_flag("--check-ground-truth", tr->check_ground_truth,
                       "Record where map correlation would move each scan's pose (slow)");
  return {{table_ro, [ro] { return run_table_ro(*ro); }},
          {table_tracking,
           [tt] {
             return run_table_tracking(tt->runs, tt->out,
                                       tt->paper.empty() ? results_file("paper_values.json")
                                                         : std::filesystem::path(tt->paper));
           }},
          {table_real, [tr] { return run_table_real(*tr); }}};
}

}  // namespace rall::tools
