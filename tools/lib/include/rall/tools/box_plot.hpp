#pragma once
// Box plots (median, quartiles, whiskers at 1.5 IQR, outliers) of groups of values, written
// as PNG: the overview figure of a table group, e.g. per-sequence errors of each method.
#include <filesystem>
#include <string>
#include <vector>

namespace rall::tools {

struct BoxGroup {
  std::string label;
  std::vector<double> values;  // non-finite values (and, with log_y, non-positive) are skipped
};

struct BoxPlotOptions {
  std::string title, y_label;
  bool log_y = false;
  int width_px = 1000, height_px = 500;
};

// Throws std::invalid_argument when no group has a value; writes atomically.
void plot_boxes(const std::filesystem::path& png, const std::vector<BoxGroup>& groups,
                const BoxPlotOptions& options);

}  // namespace rall::tools
