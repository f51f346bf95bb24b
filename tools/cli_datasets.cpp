// CLI11 wiring of the dataset-side subcommands: sim compare (more join as they land).
#include <memory>

#include "cli_registry.hpp"
#include "commands/commands.hpp"

namespace rall::tools {

std::vector<RegisteredCommand> register_dataset_commands(CLI::App& app) {
  std::vector<RegisteredCommand> out;

  auto* sim = app.add_subcommand("sim", "Radar simulator utilities");
  sim->require_subcommand(1);
  auto compare_args = std::make_shared<SimCompareArgs>();
  auto* compare = sim->add_subcommand(
      "compare", "Simulated versus real radar in numbers, with thresholds and a naive baseline");
  compare->add_option("--data", compare_args->data, "The shared data folder (../shared/data)")
      ->required()
      ->check(CLI::ExistingDirectory);
  compare->add_option("--out", compare_args->out, "Folder for sim_vs_real.json and .png")
      ->capture_default_str();
  compare->add_option("--params", compare_args->params, "Simulator parameters JSON")
      ->check(CLI::ExistingFile);
  compare->add_option("--seed", compare_args->seed, "Simulator seed")->capture_default_str();
  out.push_back({compare, [compare_args] { return run_sim_compare(*compare_args); }});
  return out;
}

}  // namespace rall::tools
