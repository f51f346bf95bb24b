#include "rall/base/input_error.hpp"

namespace rall::base {

void throw_input_error(const std::string& file, std::size_t line, const std::string& what) {
  if (line == 0) throw InputError(file + ": " + what);
  throw InputError(file + ":" + std::to_string(line) + ": " + what);
}

}  // namespace rall::base
