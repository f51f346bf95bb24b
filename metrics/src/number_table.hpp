#pragma once
// Private helper: a whitespace-separated numeric text file, read fast and checked strictly.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace rall::metrics::detail {

struct NumberRow {
  std::size_t line;            // 1-based line number in the file
  std::vector<double> values;  // finite numbers only
};

// Reads every non-blank, non-comment ('#') line. Throws base::InputError naming file:line on a
// token that is not a number or on NaN/inf. Missing or unreadable file: base::InputError naming the
// file.
std::vector<NumberRow> read_number_rows(const std::filesystem::path& path);

// Throws unless the row has exactly `expected` values; `what` describes the layout.
void require_columns(const std::filesystem::path& path, const NumberRow& row, std::size_t expected,
                     const std::string& what);

}  // namespace rall::metrics::detail
