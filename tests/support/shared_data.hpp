#pragma once
// Locates ../shared/data for tests that need the real reference data.
// In CI (CI=true) a missing folder is a failure; elsewhere the test is skipped with the reason.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace rall::test {

inline std::filesystem::path shared_data_dir() {
  if (const char* env = std::getenv("RALL_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return RALL_SHARED_DATA_DIR;
}

inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) != "" && std::string(ci) != "false" &&
         std::string(ci) != "0";
}

}  // namespace rall::test

// Use at the top of a test body: yields the data folder, or fails (CI) / skips (elsewhere).
#define RALL_REQUIRE_SHARED_DATA(var, subpath)                                             \
  const std::filesystem::path var = ::rall::test::shared_data_dir() / (subpath);           \
  do {                                                                                     \
    if (!std::filesystem::exists(var)) {                                                   \
      if (::rall::test::running_in_ci()) {                                                 \
        FAIL() << "reference data missing in CI: " << var                                  \
               << " (CI must have ../shared/data beside the clone)";                       \
      } else {                                                                             \
        GTEST_SKIP() << "reference data not found at " << var                              \
                     << "; set RALL_DATA_DIR or place ../shared/data beside the checkout"; \
      }                                                                                    \
    }                                                                                      \
  } while (0)
