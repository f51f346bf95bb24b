#include "number_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "rall/base/input_error.hpp"

namespace rall::metrics::detail {

namespace {

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) base::throw_input_error(path.string(), 0, "cannot open file (missing or unreadable)");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == ',';
}

}  // namespace

std::vector<NumberRow> read_number_rows(const std::filesystem::path& path) {
  const std::string text = read_all(path);
  std::vector<NumberRow> rows;
  std::size_t line_no = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line_no;
    const char* p = text.data() + pos;
    const char* const line_end = text.data() + end;
    pos = end + 1;

    while (p < line_end && is_space(*p)) ++p;
    if (p == line_end || *p == '#') continue;

    NumberRow row{line_no, {}};
    while (p < line_end) {
      const char* token = p;
      while (p < line_end && !is_space(*p)) ++p;
      double value = 0.0;
      const char* first = token;
      if (*first == '+') ++first;  // from_chars rejects a leading '+'
      const auto [ptr, ec] = std::from_chars(first, p, value);
      if (ec != std::errc() || ptr != p) {
        base::throw_input_error(path.string(), line_no,
                                "expected a number, found '" + std::string(token, p) + "'");
      }
      if (!std::isfinite(value)) {
        base::throw_input_error(path.string(), line_no,
                                "non-finite value '" + std::string(token, p) + "' (NaN or inf)");
      }
      row.values.push_back(value);
      while (p < line_end && is_space(*p)) ++p;
    }
    rows.push_back(std::move(row));
  }
  if (rows.empty()) base::throw_input_error(path.string(), 0, "file holds no data lines");
  return rows;
}

void require_columns(const std::filesystem::path& path, const NumberRow& row, std::size_t expected,
                     const std::string& what) {
  if (row.values.size() != expected) {
    base::throw_input_error(path.string(), row.line,
                            "expected " + std::to_string(expected) + " numbers (" + what +
                                "), found " + std::to_string(row.values.size()));
  }
}

}  // namespace rall::metrics::detail
