#pragma once
// Regression checks: a fresh report compared with a committed baseline, key by key.
// Numbers pass when |report - baseline| <= abs + rel * |baseline|; strings and booleans must be
// equal; a key of the baseline missing from the report fails. Keys are dotted paths
// ("rows.Oxford-02.ate.trans_rmse_m", arrays as "lengths_m[2]"); overrides and ignores are
// shell-style patterns on those paths, the last matching override wins.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace rall::tools {

struct Tolerance {
  double rel = 1e-6;
  double abs = 1e-9;
};

struct CheckOptions {
  Tolerance tolerance;
  std::vector<std::pair<std::string, Tolerance>> overrides;
  std::vector<std::string> ignore = {"provenance", "provenance.*"};
};

struct KeyDifference {
  std::string key;
  std::string baseline;
  std::string report;
  std::string reason;
};

struct CheckResult {
  std::size_t keys_compared = 0;
  std::vector<KeyDifference> differences;
  std::vector<std::string> new_keys;  // in the report only: noted, not a failure
};

CheckResult compare_reports(const nlohmann::json& baseline, const nlohmann::json& report,
                            const CheckOptions& options);

// "PATTERN=REL" or "PATTERN=REL,ABS" as given on the command line.
std::pair<std::string, Tolerance> parse_tolerance_override(const std::string& text);

}  // namespace rall::tools
