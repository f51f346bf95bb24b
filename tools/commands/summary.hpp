#pragma once
// A few human-readable lines from an evaluation report.
#include <nlohmann/json.hpp>
#include <ostream>

namespace rall::tools {

void print_summary(std::ostream& out, const nlohmann::json& report);

}  // namespace rall::tools
