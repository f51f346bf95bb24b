#pragma once
// Subcommand groups register themselves with the CLI11 app; main runs the one that was given.
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "rall/core/inference_options.hpp"

namespace rall::tools {

// Every long command's --quiet (core/progress.hpp).
inline constexpr const char* kQuietHelp =
    "No progress output (otherwise a live line on a terminal, log lines when redirected)";

// The names of an enum's table, and "auto".
template <typename E>
std::vector<std::string> names_and_auto(const base::NamedChoices<E>& choices) {
  std::vector<std::string> names;
  for (const auto& [name, value] : choices) names.push_back(name);
  names.push_back("auto");
  return names;
}

// Every network command's --precision and --conv-kernel (core/inference_options.hpp).
inline void add_precision_option(CLI::App* command, std::string& precision,
                                 std::string& conv_kernel) {
  command
      ->add_option("--precision", precision,
                   "Network arithmetic: fp32 (reference) | bf16 (oneDNN) | auto (bf16 where the "
                   "CPU has it natively; see results/bench/README.md)")
      ->check(CLI::IsMember(names_and_auto(core::precision_choices())))
      ->capture_default_str();
  command
      ->add_option("--conv-kernel", conv_kernel,
                   "U-Net convolutions: libtorch (reference) | onednn (oneDNN's primitives "
                   "directly) | auto (the faster here; see results/bench/conv_layers.md)")
      ->check(CLI::IsMember(names_and_auto(core::conv_kernel_choices())))
      ->capture_default_str();
}

// An option bound straight to an enum: the names are the CLI's, any other value is a
// validation error (exit 2) that lists them, and --help shows the names and the default's.
template <typename E>
CLI::Option* add_choice(CLI::App* command, const std::string& name, E& target,
                        const std::vector<std::pair<std::string, E>>& choices,
                        const std::string& help) {
  std::map<std::string, E> by_name;
  std::string names, default_name;
  for (const auto& [text, value] : choices) {
    by_name.emplace(text, value);
    names += (names.empty() ? "" : "|") + text;
    if (value == target) default_name = text;
  }
  // CLI11 reads an enum as its underlying integer: a known name becomes that integer.
  CLI::Validator to_enum(
      [by_name, names](std::string& value) -> std::string {
        const auto it = by_name.find(value);
        if (it == by_name.end()) return "'" + value + "' is not one of " + names;
        value = std::to_string(static_cast<long long>(it->second));
        return "";
      },
      names);
  return command->add_option(name, target, help)->transform(to_enum)->default_str(default_name);
}

struct RegisteredCommand {
  CLI::App* command;
  std::function<int()> run;
};

// Trajectory evaluation, conversion and regression checks (tools/cli_evaluation.cpp).
std::vector<RegisteredCommand> register_evaluation_commands(CLI::App& app);
// The paper's single tables: ro, tracking, real (tools/cli_tables.cpp).
std::vector<RegisteredCommand> register_table_commands(CLI::App& app);
// The built-in demo, the embedding networks and radar-to-cart (tools/cli_examples.cpp).
std::vector<RegisteredCommand> register_example_commands(CLI::App& app);
// Simulation, datasets, maps and worlds (tools/cli_datasets.cpp).
std::vector<RegisteredCommand> register_dataset_commands(CLI::App& app);
// Training, tracking and search (tools/cli_localization.cpp).
std::vector<RegisteredCommand> register_localization_commands(CLI::App& app);
// Plan, merge and scale out the paper's runs (tools/cli_reproduce.cpp).
std::vector<RegisteredCommand> register_reproduce_commands(CLI::App& app);

}  // namespace rall::tools
