#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "rall/base/input_error.hpp"
#include "rall/tools/report_check.hpp"

namespace rall::tools {

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    base::throw_input_error(path, 0, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

int run_check(const CheckArgs& args) {
  CheckOptions options;
  options.tolerance = {args.rel, args.abs};
  for (const std::string& o : args.overrides)
    options.overrides.push_back(parse_tolerance_override(o));
  for (const std::string& pattern : args.ignore) options.ignore.push_back(pattern);

  const CheckResult result =
      compare_reports(read_json(args.baseline), read_json(args.report), options);
  for (const std::string& key : result.new_keys) {
    std::cout << "note: new key not in the baseline: " << key << "\n";
  }
  for (const KeyDifference& d : result.differences) {
    std::cout << "MOVED " << d.key << ": baseline " << d.baseline << ", report " << d.report << " ("
              << d.reason << ")\n";
  }
  std::cout << "rall check: " << result.keys_compared << " keys compared, "
            << result.differences.size() << " moved";
  if (result.differences.empty()) {
    std::cout << "; report matches " << args.baseline << "\n";
    return 0;
  }
  std::cout << "; FAILED against " << args.baseline << "\n";
  return 3;
}

}  // namespace rall::tools
