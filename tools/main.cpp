// `rall`: the command line of the radar-localization harness.
// Every command group registers itself (cli_registry.hpp); main parses, runs the one given and
// maps errors to the exit codes of tools/README.md.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "cli_registry.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/allocator_tuning.hpp"
#include "rall/tools/provenance.hpp"

int main(int argc, char** argv) {
  using namespace rall::tools;
  rall::core::keep_freed_memory_for_reuse();
  set_command_line(argc, argv);
  CLI::App app{"rall: radar localization on lidar maps, evaluation and benchmark harness"};
  app.require_subcommand(1);
  app.set_version_flag("--version", version_line(), "Print the version and the commit, then exit");

  std::vector<RegisteredCommand> registered_commands;
  for (auto* group :
       {register_evaluation_commands, register_table_commands, register_example_commands,
        register_dataset_commands, register_localization_commands, register_reproduce_commands}) {
    for (auto& c : group(app)) registered_commands.push_back(c);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every parse or validation error is bad input (exit 2).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& registered : registered_commands)
      if (*registered.command) return registered.run();
  } catch (const rall::base::InputError& e) {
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
