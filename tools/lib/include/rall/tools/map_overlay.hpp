#pragma once
// Pictures on a map: trajectories drawn over the map image around them, and a radar image
// overlaid on the map crop at its pose (map in blue, radar in yellow).
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"

namespace rall::tools {

struct MapTrack {
  MapTrack(std::string label_, std::vector<core::Pose2> poses_, cv::Scalar bgr_)
      : label(std::move(label_)), poses(std::move(poses_)), bgr(bgr_) {}
  std::string label;
  std::vector<core::Pose2> poses;  // map frame
  cv::Scalar bgr;
  // When one value per pose is given, the track is drawn in a colour scale from 0 (blue) to
  // colour_max (red; larger values clip) instead of bgr, with a colour bar labelled colour_label.
  std::vector<double> colour_values;
  double colour_max = 0.0;
  std::string colour_label;
};

// Places marked on the picture (where a recovery ran, the frames of a fault): a circle of
// radius_px at each position, and a legend entry.
struct MapMarkers {
  std::string label;
  std::vector<core::Pose2> at;  // map frame
  cv::Scalar bgr;
  int radius_px = 8;
  int thickness = 2;  // cv::FILLED fills
};

// The map window around every track (plus margin_m), scaled to about size_px on its long side,
// with the tracks, a legend and a 100 m scale bar. BGR.
cv::Mat draw_tracks_on_map(const cv::Mat& map, const core::MapInfo& info,
                           const std::vector<MapTrack>& tracks, const std::string& title,
                           int size_px = 900, double margin_m = 30.0,
                           const std::vector<MapMarkers>& markers = {});

// radar (CV_8UC1, vehicle frame, forward up) blended over the map crop at `pose` with the same
// size and resolution. BGR.
cv::Mat overlay_radar_on_map(const cv::Mat& radar, const cv::Mat& map, const core::MapInfo& info,
                             const core::Pose2& pose, double res_m, const std::string& title);

}  // namespace rall::tools
