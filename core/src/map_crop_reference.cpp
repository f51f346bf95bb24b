// The map crop as first written, kept as the reference the fast crop_map is checked against
// (bytes equal; tests/core/test_map_crop.cpp) and timed against (BM_MapCrop_Reference).
#include "rall/core/map_crop_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace rall::core {
namespace {

// A remap coordinate far enough outside any ROI that even bilinear reads only the border.
constexpr float kOutsideCoord = -4.0f;

}  // namespace

void check_crop_inputs(const cv::Mat& map, const MapInfo& info, const Pose2& pose, int height_px,
                       int width_px, double res_m_per_px) {
  if (map.empty()) throw std::invalid_argument("crop_map: the map is empty");
  if (map.channels() != 1) {
    throw std::invalid_argument("crop_map: the map must have one channel, got " +
                                std::to_string(map.channels()));
  }
  if ((info.width_px != 0 || info.height_px != 0) &&
      (info.width_px != map.cols || info.height_px != map.rows)) {
    throw std::invalid_argument("crop_map: map is " + std::to_string(map.cols) + "x" +
                                std::to_string(map.rows) + " but MapInfo says " +
                                std::to_string(info.width_px) + "x" +
                                std::to_string(info.height_px));
  }
  if (height_px <= 0 || width_px <= 0) {
    throw std::invalid_argument("crop_map: crop size must be positive, got " +
                                std::to_string(height_px) + "x" + std::to_string(width_px));
  }
  if (!std::isfinite(res_m_per_px) || res_m_per_px <= 0.0) {
    throw std::invalid_argument("crop_map: resolution must be finite and > 0, got " +
                                std::to_string(res_m_per_px));
  }
  if (!is_finite(pose)) throw std::invalid_argument("crop_map: the pose is not finite");
}

CropResult crop_map_reference(const cv::Mat& map, const MapInfo& info, const Pose2& pose,
                              int height_px, int width_px, double res_m_per_px, Sampling sampling,
                              CropType type) {
  check_crop_inputs(map, info, pose, height_px, width_px, res_m_per_px);
  const int out_type = type == CropType::kFloat32 ? CV_32FC1 : map.type();
  const bool nearest = sampling == Sampling::kNearest;

  // Map coordinates in OpenCV's convention (integer = pixel centre), whole map first.
  cv::Mat map_x(height_px, width_px, CV_64FC1);
  cv::Mat map_y(height_px, width_px, CV_64FC1);
  cv::Mat inside(height_px, width_px, CV_8UC1);
  int outside = 0;
  int min_col = std::numeric_limits<int>::max(), max_col = std::numeric_limits<int>::min();
  int min_row = min_col, max_row = max_col;

  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  for (int r = 0; r < height_px; ++r) {
    const double forward = (height_px / 2.0 - (r + 0.5)) * res_m_per_px;
    for (int k = 0; k < width_px; ++k) {
      const double left = (width_px / 2.0 - (k + 0.5)) * res_m_per_px;
      const double wx = pose.x + c * forward - s * left;
      const double wy = pose.y + s * forward + c * left;
      double col = 0.0, row = 0.0;
      bool in = false;
      int lo_col = 0, hi_col = 0, lo_row = 0, hi_row = 0;  // map pixels the sample reads
      if (nearest) {
        const Eigen::Vector2i cell = world_to_cell(info, wx, wy);
        in = cell.x() >= 0 && cell.y() >= 0 && cell.x() < map.cols && cell.y() < map.rows;
        col = cell.x();
        row = cell.y();
        lo_col = hi_col = cell.x();
        lo_row = hi_row = cell.y();
      } else {
        const Eigen::Vector2d p = world_to_pixel(info, wx, wy);
        in = p.x() >= 0.0 && p.y() >= 0.0 && p.x() < map.cols && p.y() < map.rows;
        col = p.x() - 0.5;
        row = p.y() - 0.5;
        if (in) {
          lo_col = std::max(0, static_cast<int>(std::floor(col)));
          lo_row = std::max(0, static_cast<int>(std::floor(row)));
          hi_col = std::min(map.cols - 1, static_cast<int>(std::floor(col)) + 1);
          hi_row = std::min(map.rows - 1, static_cast<int>(std::floor(row)) + 1);
        }
      }
      inside.at<uchar>(r, k) = in ? 1 : 0;
      if (!in) {
        ++outside;
        continue;
      }
      map_x.at<double>(r, k) = col;
      map_y.at<double>(r, k) = row;
      min_col = std::min(min_col, lo_col);
      max_col = std::max(max_col, hi_col);
      min_row = std::min(min_row, lo_row);
      max_row = std::max(max_row, hi_row);
    }
  }

  CropResult result;
  result.outside_px = outside;
  if (outside == height_px * width_px) {
    result.image = cv::Mat::zeros(height_px, width_px, out_type);
    return result;
  }

  // Remap from the window the samples read: keeps the float coordinates small (precise and
  // inside remap's 16-bit internal range) and lets the float variant convert only that.
  const cv::Rect roi(min_col, min_row, max_col - min_col + 1, max_row - min_row + 1);
  cv::Mat source;
  map(roi).convertTo(source, out_type);

  cv::Mat fx(height_px, width_px, CV_32FC1);
  cv::Mat fy(height_px, width_px, CV_32FC1);
  for (int r = 0; r < height_px; ++r) {
    for (int k = 0; k < width_px; ++k) {
      const bool in = inside.at<uchar>(r, k) != 0;
      fx.at<float>(r, k) = in ? static_cast<float>(map_x.at<double>(r, k) - roi.x) : kOutsideCoord;
      fy.at<float>(r, k) = in ? static_cast<float>(map_y.at<double>(r, k) - roi.y) : kOutsideCoord;
    }
  }
  cv::remap(source, result.image, fx, fy, nearest ? cv::INTER_NEAREST : cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return result;
}

}  // namespace rall::core
