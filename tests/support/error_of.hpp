#pragma once
// The message of the exception `f` throws, or "" when it throws none: for tests that check
// what an error says (the file, the key, what was expected).
#include <exception>
#include <functional>
#include <string>

namespace rall::test {

inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace rall::test
