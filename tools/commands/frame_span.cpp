#include "commands/frame_span.hpp"

#include <exception>
#include <stdexcept>

namespace rall::tools {

std::pair<int, int> parse_frame_span(const std::string& text, int size) {
  if (text.empty()) return {0, size};
  const auto colon = text.find(':');
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument("--frames '" + text + "': " + why);
  };
  if (colon == std::string::npos) bad("expected A:B (half-open, A included, B not)");
  auto number = [&](const std::string& part, int fallback) {
    if (part.empty()) return fallback;
    std::size_t used = 0;
    int v = 0;
    try {
      v = std::stoi(part, &used);
    } catch (const std::exception&) {
      bad("'" + part + "' is not a whole number");
    }
    if (used != part.size()) bad("'" + part + "' is not a whole number");
    return v;
  };
  const int a = number(text.substr(0, colon), 0), b = number(text.substr(colon + 1), size);
  if (a < 0 || b > size || b <= a)
    bad("must satisfy 0 <= A < B <= " + std::to_string(size) + " (the route's poses)");
  return {a, b};
}

}  // namespace rall::tools
