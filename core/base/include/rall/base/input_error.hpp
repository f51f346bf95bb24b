#pragma once
// The one error type for bad input files: the message names the file, the line and what was
// expected, so a user can fix the input without reading the code.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace rall::base {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<file>:<line>: <what>" (line 0 means the file as a whole).
[[noreturn]] void throw_input_error(const std::string& file, std::size_t line,
                                    const std::string& what);

}  // namespace rall::base
