#pragma once
// Subcommand groups register themselves with the CLI11 app; main runs the one that was given.
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace rall::tools {

// Every long command's --quiet (core/progress.hpp).
inline constexpr const char* kQuietHelp =
    "No progress output (otherwise a live line on a terminal, log lines when redirected)";

struct RegisteredCommand {
  CLI::App* command;
  std::function<int()> run;
};

// Simulation, datasets, maps and worlds (tools/cli_datasets.cpp).
std::vector<RegisteredCommand> register_dataset_commands(CLI::App& app);
// Training, tracking and search (tools/cli_localization.cpp).
std::vector<RegisteredCommand> register_localization_commands(CLI::App& app);
// Plan, merge and scale out the paper's runs (tools/cli_reproduce.cpp).
std::vector<RegisteredCommand> register_reproduce_commands(CLI::App& app);

}  // namespace rall::tools
