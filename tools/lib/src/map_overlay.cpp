#include "rall/tools/map_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "rall/core/map_crop.hpp"

namespace rall::tools {

namespace {

// Turbo colour map (OpenCV's) at fraction f of its range, clipped to [0, 1].
cv::Scalar scale_colour(double f) {
  static const cv::Mat lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1), colours;
    for (int i = 0; i < 256; ++i) ramp.at<uchar>(0, i) = static_cast<uchar>(i);
    cv::applyColorMap(ramp, colours, cv::COLORMAP_TURBO);
    return colours;
  }();
  const int i = static_cast<int>(std::lround(std::clamp(f, 0.0, 1.0) * 255.0));
  const cv::Vec3b c = lut.at<cv::Vec3b>(0, i);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

// A vertical colour bar at the right edge, 0 at the bottom, max at the top.
void draw_colour_bar(cv::Mat& canvas, double max, const std::string& label) {
  const int x = canvas.cols - 40, top = 40, height = std::max(60, canvas.rows / 3);
  for (int i = 0; i < height; ++i)
    cv::line(canvas, {x, top + i}, {x + 14, top + i},
             scale_colour(1.0 - static_cast<double>(i) / (height - 1)), 1);
  char text[32];
  std::snprintf(text, sizeof text, ">=%.3g", max);
  cv::putText(canvas, text, {x - 40, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
              cv::LINE_AA);
  cv::putText(canvas, "0", {x - 14, top + height}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
              cv::LINE_AA);
  cv::putText(canvas, label, {x - 110, top + height + 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {0, 0, 0}, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat draw_tracks_on_map(const cv::Mat& map, const core::MapInfo& info,
                           const std::vector<MapTrack>& tracks, const std::string& title,
                           int size_px, double margin_m, const std::vector<MapMarkers>& markers) {
  double c0 = 1e300, c1 = -1e300, r0 = 1e300, r1 = -1e300;
  for (const MapTrack& t : tracks)
    for (const core::Pose2& p : t.poses) {
      const Eigen::Vector2d px = core::world_to_pixel(info, p.x, p.y);
      c0 = std::min(c0, px.x());
      c1 = std::max(c1, px.x());
      r0 = std::min(r0, px.y());
      r1 = std::max(r1, px.y());
    }
  const double margin = margin_m / info.res_m;
  const cv::Rect window =
      cv::Rect(cv::Point(static_cast<int>(c0 - margin), static_cast<int>(r0 - margin)),
               cv::Point(static_cast<int>(c1 + margin), static_cast<int>(r1 + margin))) &
      cv::Rect(0, 0, map.cols, map.rows);
  const double scale = static_cast<double>(size_px) / std::max(window.width, window.height);
  cv::Mat gray, canvas;
  cv::resize(map(window), gray, cv::Size(), scale, scale, cv::INTER_AREA);
  gray = 255 - gray * 0.6;  // occupied cells dark grey on white
  cv::cvtColor(gray, canvas, cv::COLOR_GRAY2BGR);
  auto to_canvas = [&](const core::Pose2& p) {
    const Eigen::Vector2d px = core::world_to_pixel(info, p.x, p.y);
    return cv::Point(static_cast<int>((px.x() - window.x) * scale),
                     static_cast<int>((px.y() - window.y) * scale));
  };
  int legend_y = 50;
  for (const MapTrack& t : tracks) {
    std::vector<cv::Point> line;
    for (const core::Pose2& p : t.poses) line.push_back(to_canvas(p));
    const bool coloured = t.colour_values.size() == t.poses.size() && t.colour_max > 0.0;
    if (coloured) {
      for (std::size_t i = 1; i < line.size(); ++i)
        cv::line(canvas, line[i - 1], line[i], scale_colour(t.colour_values[i] / t.colour_max), 3,
                 cv::LINE_AA);
      draw_colour_bar(canvas, t.colour_max, t.colour_label);
    } else {
      cv::polylines(canvas, line, false, t.bgr, 2, cv::LINE_AA);
    }
    cv::line(canvas, {12, legend_y - 5}, {42, legend_y - 5}, coloured ? scale_colour(0.5) : t.bgr,
             3);
    cv::putText(canvas, t.label, {50, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1,
                cv::LINE_AA);
    legend_y += 24;
  }
  for (const MapMarkers& m : markers) {
    if (m.at.empty()) continue;
    for (const core::Pose2& p : m.at)
      cv::circle(canvas, to_canvas(p), m.radius_px, m.bgr, m.thickness, cv::LINE_AA);
    cv::circle(canvas, {27, legend_y - 5}, 6, m.bgr, m.thickness < 0 ? m.thickness : 2,
               cv::LINE_AA);
    cv::putText(canvas, m.label, {50, legend_y}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1,
                cv::LINE_AA);
    legend_y += 24;
  }
  const int bar = static_cast<int>(100.0 / info.res_m * scale);
  cv::line(canvas, {12, canvas.rows - 15}, {12 + bar, canvas.rows - 15}, {0, 0, 0}, 3);
  cv::putText(canvas, "100 m", {16 + bar, canvas.rows - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(canvas, title, {12, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 2, cv::LINE_AA);
  return canvas;
}

cv::Mat overlay_radar_on_map(const cv::Mat& radar, const cv::Mat& map, const core::MapInfo& info,
                             const core::Pose2& pose, double res_m, const std::string& title) {
  const auto crop =
      core::crop_map(map, info, pose, radar.rows, radar.cols, res_m, core::Sampling::kNearest);
  cv::Mat r, m;
  // Drop the noise floor (levels below 25) and stretch: Navtech levels rarely pass 128.
  radar.convertTo(r, CV_8UC1, 3.0, -75.0);
  std::vector<cv::Mat> channels = {cv::max(crop.image, r / 4), r, cv::max(r, crop.image / 3)};
  cv::Mat canvas;
  cv::merge(channels, canvas);
  cv::putText(canvas, title, {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1,
              cv::LINE_AA);
  return canvas;
}

}  // namespace rall::tools
