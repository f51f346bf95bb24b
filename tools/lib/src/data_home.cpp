#include "rall/tools/data_home.hpp"

#include <cstdlib>
#include <system_error>

#ifndef RALL_SOURCE_DIR
#define RALL_SOURCE_DIR "."
#endif

namespace rall::tools {

namespace fs = std::filesystem;

fs::path data_home() {
  if (const char* home = std::getenv("RALL_HOME"); home && *home) return home;
  std::error_code error;
  const fs::path binary = fs::canonical("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = binary.parent_path().parent_path() / "share" / "rall";
    if (fs::exists(installed / "results", error)) return installed;
  }
  return RALL_SOURCE_DIR;
}

fs::path results_file(const fs::path& relative) {
  return data_home() / "results" / relative;
}

}  // namespace rall::tools
