#pragma once
// A plain x-y line chart (white background, axes with ticks, legend), written as PNG: the error
// along the distance travelled of a tracking run, the loss curve of a training run.
#include <filesystem>
#include <string>
#include <vector>

namespace rall::tools {

struct LineSeries {
  std::string label;
  std::vector<double> x, y;
  int bgr[3] = {200, 80, 0};
};

struct LinePlotOptions {
  std::string title, x_label, y_label;
  bool log_y = false;  // positive values only; others are skipped
  int width_px = 1000, height_px = 450;
};

// A round grid step (1, 2 or 5 times a power of ten) giving about six ticks over span, and a
// tick's label; shared by the charts.
double plot_tick_step(double span);
std::string plot_tick_text(double v);

// Throws std::invalid_argument when no series has a point; writes atomically.
void plot_lines(const std::filesystem::path& png, const std::vector<LineSeries>& series,
                const LinePlotOptions& options);

}  // namespace rall::tools
