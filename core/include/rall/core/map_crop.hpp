#pragma once
// The one map crop every later part uses: a window of the map in the vehicle frame.
//
// Output pixel (r, c) of an H x W crop has its centre at body coordinates
//   forward = (H / 2 - (r + 0.5)) * res,  left = (W / 2 - (c + 0.5)) * res,
// so the vehicle sits at the image centre, body +x (forward) points up (towards row 0) and
// body +y (left) points left (towards column 0). That body point is taken to the world by
// pose ⊕ point and the map is sampled there:
//   kNearest:  the map cell containing it (world_to_cell, the official formula);
//   kBilinear: OpenCV's bilinear interpolation between pixel centres (cv::remap).
// When res differs from the map's this is still point sampling (no area averaging): a crop
// coarser than the map skips map pixels. Blur or INTER_AREA-resize the map first if the
// caller needs averaging.
//
// Pixels whose sample point lies outside the map (continuous pixel coordinates outside
// [0, width) x [0, height)) are 0 and counted in outside_px.
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"

namespace rall::core {

enum class Sampling { kNearest, kBilinear };

// kSameAsMap keeps the map's depth (CV_8U for the official maps; bilinear values are then
// rounded); kFloat32 returns CV_32F holding the same value scale (0..255 for 8-bit maps).
enum class CropType { kSameAsMap, kFloat32 };

struct CropResult {
  cv::Mat image;       // height_px x width_px, single channel
  int outside_px = 0;  // pixels sampled outside the map (set to 0)
};

// Throws std::invalid_argument on an empty or multi-channel map, a map whose size
// disagrees with info's (when info has one), non-positive sizes or resolution, or a
// non-finite pose.
CropResult crop_map(const cv::Mat& map, const MapInfo& info, const Pose2& pose, int height_px,
                    int width_px, double res_m_per_px, Sampling sampling,
                    CropType type = CropType::kSameAsMap);

}  // namespace rall::core
