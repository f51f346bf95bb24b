#include "rall/tools/box_plot.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "rall/tools/picture_file.hpp"

#include "rall/tools/line_plot.hpp"

namespace rall::tools {

namespace {

// Linear interpolation between order statistics (numpy's default).
double quantile(const std::vector<double>& sorted, double q) {
  const double pos = q * (sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - lo) * (sorted[hi] - sorted[lo]);
}

}  // namespace

void plot_boxes(const std::filesystem::path& png, const std::vector<BoxGroup>& groups,
                const BoxPlotOptions& o) {
  auto ty = [&](double v) { return o.log_y ? std::log10(v) : v; };
  std::vector<std::vector<double>> values(groups.size());
  double lo = 1e300, hi = -1e300;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    for (double v : groups[g].values)
      if (std::isfinite(v) && (!o.log_y || v > 0)) values[g].push_back(ty(v));
    std::sort(values[g].begin(), values[g].end());
    if (values[g].empty()) continue;
    lo = std::min(lo, values[g].front());
    hi = std::max(hi, values[g].back());
  }
  if (lo > hi) throw std::invalid_argument("plot_boxes: nothing to draw in " + png.string());
  const double pad = std::max(0.06 * (hi - lo), 1e-6);
  lo -= pad;
  hi += pad;
  if (!o.log_y) lo = std::min(lo, 0.0);

  const int left = 80, right = 20, top = 45, bottom = 90;
  const int w = o.width_px, h = o.height_px;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar grid(230, 230, 230), ink(60, 60, 60), box(200, 120, 40);
  auto y_px = [&](double v) {
    return static_cast<int>(std::lround(h - bottom - (v - lo) / (hi - lo) * (h - top - bottom)));
  };
  std::vector<double> ticks;
  if (o.log_y) {
    for (int e = static_cast<int>(std::floor(lo)); e <= static_cast<int>(std::ceil(hi)); ++e)
      for (double m : {1.0, 2.0, 5.0})
        if (e + std::log10(m) >= lo && e + std::log10(m) <= hi) ticks.push_back(e + std::log10(m));
  } else {
    const double step = plot_tick_step(hi - lo);
    for (double g = std::ceil(lo / step) * step; g <= hi + 1e-9; g += step) ticks.push_back(g);
  }
  for (double g : ticks) {
    cv::line(img, {left, y_px(g)}, {w - right, y_px(g)}, grid, 1);
    cv::putText(img, plot_tick_text(o.log_y ? std::pow(10.0, g) : g), {8, y_px(g) + 5},
                cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {left, top}, {w - right, h - bottom}, ink, 1);
  const double slot =
      static_cast<double>(w - left - right) / std::max<std::size_t>(groups.size(), 1);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const int cx = static_cast<int>(left + (g + 0.5) * slot);
    const int half = static_cast<int>(std::min(30.0, slot * 0.3));
    cv::putText(img, groups[g].label,
                {cx - half - 10, h - bottom + 22 + 18 * static_cast<int>(g % 2)},
                cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1, cv::LINE_AA);
    const auto& v = values[g];
    if (v.empty()) continue;
    const double q1 = quantile(v, 0.25), q2 = quantile(v, 0.5), q3 = quantile(v, 0.75);
    const double iqr = q3 - q1;
    const auto low =
        std::find_if(v.begin(), v.end(), [&](double x) { return x >= q1 - 1.5 * iqr; });
    const auto high =
        std::find_if(v.rbegin(), v.rend(), [&](double x) { return x <= q3 + 1.5 * iqr; });
    cv::line(img, {cx, y_px(*low)}, {cx, y_px(q1)}, ink, 1);
    cv::line(img, {cx, y_px(q3)}, {cx, y_px(*high)}, ink, 1);
    cv::line(img, {cx - half / 2, y_px(*low)}, {cx + half / 2, y_px(*low)}, ink, 1);
    cv::line(img, {cx - half / 2, y_px(*high)}, {cx + half / 2, y_px(*high)}, ink, 1);
    cv::rectangle(img, {cx - half, y_px(q3)}, {cx + half, y_px(q1)}, box, cv::FILLED);
    cv::rectangle(img, {cx - half, y_px(q3)}, {cx + half, y_px(q1)}, ink, 1);
    cv::line(img, {cx - half, y_px(q2)}, {cx + half, y_px(q2)}, cv::Scalar(0, 0, 200), 2);
    for (double x : v)
      if (x < *low || x > *high) cv::circle(img, {cx, y_px(x)}, 3, ink, 1, cv::LINE_AA);
    cv::putText(img, "n=" + std::to_string(v.size()), {cx - half, top + 16},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, ink, 1, cv::LINE_AA);
  }
  cv::putText(img, o.title, {left, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(img, o.y_label + (o.log_y ? " (log)" : ""), {left + 6, top + 34},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1, cv::LINE_AA);
  write_picture_png(png, img);
}

}  // namespace rall::tools
