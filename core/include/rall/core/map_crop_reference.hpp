#pragma once
// The first crop_map, kept to check the fast one byte for byte and to time it against
// (bench BM_MapCrop_Reference). Same contract as crop_map (map_crop.hpp).
#include "rall/core/map_crop.hpp"

namespace rall::core {

CropResult crop_map_reference(const cv::Mat& map, const MapInfo& info, const Pose2& pose,
                              int height_px, int width_px, double res_m_per_px, Sampling sampling,
                              CropType type = CropType::kSameAsMap);

// The checks both share: throws std::invalid_argument as map_crop.hpp says.
void check_crop_inputs(const cv::Mat& map, const MapInfo& info, const Pose2& pose, int height_px,
                       int width_px, double res_m_per_px);

}  // namespace rall::core
