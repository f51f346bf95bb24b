#include "rall/tools/line_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "rall/tools/picture_file.hpp"

namespace rall::tools {

double plot_tick_step(double span) {
  const double raw = span / 6.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;
  return (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * magnitude;
}

std::string plot_tick_text(double v) {
  char buf[32];
  if (std::abs(v) >= 1e6 || (std::abs(v) < 0.01 && v != 0))
    std::snprintf(buf, sizeof buf, "%.3g", v);
  else
    std::snprintf(buf, sizeof buf, "%g", std::round(v * 1000) / 1000);
  return buf;
}

namespace {

struct Range {
  double lo = std::numeric_limits<double>::max(), hi = -std::numeric_limits<double>::max();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

}  // namespace

void plot_lines(const std::filesystem::path& png, const std::vector<LineSeries>& series,
                const LinePlotOptions& o) {
  auto ty = [&](double v) { return o.log_y ? std::log10(v) : v; };
  auto usable = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!o.log_y || y > 0);
  };
  Range rx, ry;
  for (const LineSeries& s : series)
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (usable(s.x[i], s.y[i])) {
        rx.add(s.x[i]);
        ry.add(ty(s.y[i]));
      }
  if (rx.empty()) throw std::invalid_argument("plot_lines: nothing to draw in " + png.string());
  if (rx.hi - rx.lo < 1e-12) rx.hi = rx.lo + 1;
  if (ry.hi - ry.lo < 1e-12) ry.hi = ry.lo + 1;
  if (!o.log_y) {
    ry.lo = std::min(ry.lo, 0.0);
  } else {  // a margin, so a flat series is not drawn on the frame
    const double pad = 0.08 * (ry.hi - ry.lo);
    ry.lo -= pad;
    ry.hi += pad;
  }

  const int left = 80, right = 30, top = 45, bottom = 55;
  const int w = o.width_px, h = o.height_px;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](double x, double y) {
    return cv::Point(
        static_cast<int>(std::lround(left + (x - rx.lo) / (rx.hi - rx.lo) * (w - left - right))),
        static_cast<int>(
            std::lround(h - bottom - (y - ry.lo) / (ry.hi - ry.lo) * (h - top - bottom))));
  };
  const cv::Scalar grid(230, 230, 230), ink(60, 60, 60);
  const double sx = plot_tick_step(rx.hi - rx.lo);
  for (double g = std::ceil(rx.lo / sx) * sx; g <= rx.hi + 1e-9; g += sx) {
    cv::line(img, px(g, ry.lo), px(g, ry.hi), grid, 1);
    cv::putText(img, plot_tick_text(g), px(g, ry.lo) + cv::Point(-12, 20), cv::FONT_HERSHEY_SIMPLEX,
                0.42, ink, 1, cv::LINE_AA);
  }
  std::vector<double> y_ticks;  // in plotted units
  if (o.log_y) {
    for (int e = static_cast<int>(std::floor(ry.lo)); e <= static_cast<int>(std::ceil(ry.hi)); ++e)
      for (double m : {1.0, 2.0, 5.0}) {
        const double g = e + std::log10(m);
        if (g >= ry.lo && g <= ry.hi) y_ticks.push_back(g);
      }
  } else {
    const double sy = plot_tick_step(ry.hi - ry.lo);
    for (double g = std::ceil(ry.lo / sy) * sy; g <= ry.hi + 1e-9; g += sy) y_ticks.push_back(g);
  }
  for (double g : y_ticks) {
    cv::line(img, px(rx.lo, g), px(rx.hi, g), grid, 1);
    cv::putText(img, plot_tick_text(o.log_y ? std::pow(10.0, g) : g),
                px(rx.lo, g) + cv::Point(-70, 5), cv::FONT_HERSHEY_SIMPLEX, 0.42, ink, 1,
                cv::LINE_AA);
  }
  cv::rectangle(img, px(rx.lo, ry.hi), px(rx.hi, ry.lo), ink, 1);

  int legend_width = 0;
  for (const LineSeries& s : series)
    legend_width = std::max(
        legend_width, cv::getTextSize(s.label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, nullptr).width);
  const int legend_x = w - right - legend_width - 50;
  int legend_y = top + 18;
  for (const LineSeries& s : series) {
    const cv::Scalar color(s.bgr[0], s.bgr[1], s.bgr[2]);
    std::vector<cv::Point> points;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (usable(s.x[i], s.y[i])) points.push_back(px(s.x[i], ty(s.y[i])));
    cv::polylines(img, points, false, color, 1, cv::LINE_AA);
    cv::line(img, {legend_x, legend_y - 4}, {legend_x + 30, legend_y - 4}, color, 3);
    cv::putText(img, s.label, {legend_x + 38, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.45, ink, 1,
                cv::LINE_AA);
    legend_y += 20;
  }
  cv::putText(img, o.title, {left, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(img, o.x_label, {w / 2 - 60, h - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1,
              cv::LINE_AA);
  cv::putText(img, o.y_label + (o.log_y ? " (log)" : ""), {8, top - 6}, cv::FONT_HERSHEY_SIMPLEX,
              0.5, ink, 1, cv::LINE_AA);

  write_picture_png(png, img);
}

}  // namespace rall::tools
