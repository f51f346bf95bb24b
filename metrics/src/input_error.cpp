#include "rall/metrics/input_error.hpp"

namespace rall::metrics {

void throw_input_error(const std::string& file, std::size_t line, const std::string& what) {
  if (line == 0) throw InputError(file + ": " + what);
  throw InputError(file + ":" + std::to_string(line) + ": " + what);
}

}  // namespace rall::metrics
