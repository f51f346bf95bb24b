#include "rall/tools/report_check.hpp"

#include <fnmatch.h>

#include <cmath>
#include <stdexcept>

namespace rall::tools {

using nlohmann::json;

namespace {

bool matches(const std::string& pattern, const std::string& key) {
  return fnmatch(pattern.c_str(), key.c_str(), 0) == 0;
}

struct Comparer {
  const CheckOptions& options;
  CheckResult result;

  bool ignored(const std::string& key) const {
    for (const std::string& pattern : options.ignore)
      if (matches(pattern, key)) return true;
    return false;
  }

  Tolerance tolerance_for(const std::string& key) const {
    Tolerance t = options.tolerance;
    for (const auto& [pattern, tol] : options.overrides)
      if (matches(pattern, key)) t = tol;
    return t;
  }

  void differ(const std::string& key, const json& b, const json& r, const std::string& why) {
    result.differences.push_back({key, b.dump(), r.dump(), why});
  }

  void compare(const std::string& key, const json& b, const json& r) {
    if (!key.empty() && ignored(key)) return;
    if (b.is_object()) {
      if (!r.is_object()) return differ(key, b, r, "expected an object");
      for (const auto& [name, value] : b.items()) {
        const std::string child = key.empty() ? name : key + "." + name;
        if (!r.contains(name)) {
          if (!ignored(child)) differ(child, value, json(), "missing from the report");
          continue;
        }
        compare(child, value, r.at(name));
      }
      for (const auto& [name, value] : r.items()) {
        const std::string child = key.empty() ? name : key + "." + name;
        if (!b.contains(name) && !ignored(child)) result.new_keys.push_back(child);
      }
      return;
    }
    if (b.is_array()) {
      if (!r.is_array()) return differ(key, b, r, "expected an array");
      if (b.size() != r.size()) {
        differ(key, b.size(), r.size(), "array length changed");
        return;
      }
      for (std::size_t i = 0; i < b.size(); ++i)
        compare(key + "[" + std::to_string(i) + "]", b[i], r[i]);
      return;
    }
    ++result.keys_compared;
    if (b.is_number()) {
      if (!r.is_number()) return differ(key, b, r, "expected a number");
      const double bv = b.get<double>();
      const double rv = r.get<double>();
      const Tolerance t = tolerance_for(key);
      const double allowed = t.abs + t.rel * std::abs(bv);
      if (!(std::abs(rv - bv) <= allowed)) {
        differ(key, b, r,
               "moved by " + json(rv - bv).dump() + " (allowed " + json(allowed).dump() + ")");
      }
      return;
    }
    if (b != r) differ(key, b, r, "value changed");
  }
};

}  // namespace

CheckResult compare_reports(const json& baseline, const json& report, const CheckOptions& options) {
  Comparer comparer{options, {}};
  comparer.compare("", baseline, report);
  return comparer.result;
}

std::pair<std::string, Tolerance> parse_tolerance_override(const std::string& text) {
  const auto eq = text.rfind('=');
  if (eq == std::string::npos || eq == 0) {
    throw std::invalid_argument("tolerance override '" + text +
                                "' must look like PATTERN=REL or PATTERN=REL,ABS");
  }
  const std::string pattern = text.substr(0, eq);
  const std::string values = text.substr(eq + 1);
  Tolerance t;
  try {
    const auto comma = values.find(',');
    t.rel = std::stod(values.substr(0, comma));
    t.abs = comma == std::string::npos ? 0.0 : std::stod(values.substr(comma + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("tolerance override '" + text + "': REL and ABS must be numbers");
  }
  if (t.rel < 0 || t.abs < 0) {
    throw std::invalid_argument("tolerance override '" + text + "': tolerances must be >= 0");
  }
  return {pattern, t};
}

}  // namespace rall::tools
