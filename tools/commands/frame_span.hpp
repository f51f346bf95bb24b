#pragma once
// The --frames option every sequence command shares.
#include <string>
#include <utility>

namespace rall::tools {

// "A:B" (half-open; either side may be empty: start or end of the route) within [0, size).
// Throws std::invalid_argument naming the text.
std::pair<int, int> parse_frame_span(const std::string& text, int size);

}  // namespace rall::tools
