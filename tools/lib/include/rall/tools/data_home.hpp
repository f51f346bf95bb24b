#pragma once
// Where `rall` finds its own data at run time (results/models/, results/paper_values.json):
//   1. $RALL_HOME, when set (it must hold results/);
//   2. <prefix>/share/rall beside an installed binary (<prefix>/bin/rall), from `cmake --install`;
//   3. the source tree the binary was built from (running from a build folder).
// RALL_DATA_DIR is unrelated: the reference data the tests read.
#include <filesystem>

namespace rall::tools {

std::filesystem::path data_home();

// data_home() / "results" / relative.
std::filesystem::path results_file(const std::filesystem::path& relative);

}  // namespace rall::tools
