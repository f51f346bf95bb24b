#include "rall/tools/trajectory_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "rall/tools/picture_file.hpp"

namespace rall::tools {

void plot_trajectories(const std::filesystem::path& png, const std::vector<PlotSeries>& series,
                       const std::string& title, int size_px) {
  double min_x = std::numeric_limits<double>::max(), max_x = -min_x;
  double min_y = min_x, max_y = -min_x;
  for (const PlotSeries& s : series) {
    for (const auto& p : s.trajectory->poses) {
      min_x = std::min(min_x, p.translation().x());
      max_x = std::max(max_x, p.translation().x());
      min_y = std::min(min_y, p.translation().y());
      max_y = std::max(max_y, p.translation().y());
    }
  }
  if (min_x > max_x) throw std::invalid_argument("plot_trajectories: nothing to draw");
  const int margin = 60;
  const double span = std::max({max_x - min_x, max_y - min_y, 1.0});
  const double scale = (size_px - 2 * margin) / span;  // pixels per metre
  const double cx = 0.5 * (min_x + max_x), cy = 0.5 * (min_y + max_y);
  // Map frame on screen: x up, y left (as the release's maps).
  auto to_px = [&](double x, double y) {
    return cv::Point(static_cast<int>(std::lround(size_px / 2.0 - (y - cy) * scale)),
                     static_cast<int>(std::lround(size_px / 2.0 - (x - cx) * scale)));
  };

  cv::Mat img(size_px, size_px, CV_8UC3, cv::Scalar(255, 255, 255));
  // Grid every "nice" step.
  const double raw_step = span / 8.0;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw_step)));
  const double step = raw_step / magnitude < 2.5 ? 2 * magnitude
                      : raw_step / magnitude < 5 ? 5 * magnitude
                                                 : 10 * magnitude;
  for (double g = std::floor((cx - span) / step) * step; g <= cx + span; g += step) {
    const cv::Point a = to_px(g, cy - span), b = to_px(g, cy + span);
    cv::line(img, a, b, cv::Scalar(230, 230, 230), 1);
  }
  for (double g = std::floor((cy - span) / step) * step; g <= cy + span; g += step) {
    const cv::Point a = to_px(cx - span, g), b = to_px(cx + span, g);
    cv::line(img, a, b, cv::Scalar(230, 230, 230), 1);
  }

  int legend_y = 50;
  for (const PlotSeries& s : series) {
    const cv::Scalar color(s.bgr[0], s.bgr[1], s.bgr[2]);
    std::vector<cv::Point> points;
    points.reserve(s.trajectory->size());
    for (const auto& p : s.trajectory->poses)
      points.push_back(to_px(p.translation().x(), p.translation().y()));
    cv::polylines(img, points, false, color, 2, cv::LINE_AA);
    if (!points.empty()) cv::circle(img, points.front(), 6, color, 2, cv::LINE_AA);
    cv::line(img, {20, legend_y - 5}, {50, legend_y - 5}, color, 3, cv::LINE_AA);
    cv::putText(img, s.label, {58, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    legend_y += 24;
  }
  cv::putText(img, title, {20, 25}, cv::FONT_HERSHEY_SIMPLEX, 0.65, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  char scale_text[64];
  std::snprintf(scale_text, sizeof scale_text, "grid %.0f m, x up, y left", step);
  cv::putText(img, scale_text, {20, size_px - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(90, 90, 90), 1, cv::LINE_AA);

  write_picture_png(png, img);
}

}  // namespace rall::tools
