#pragma once
// The images the measurement model sees, made the same way for training and tracking.
//
// A model coarser than its source (the quick preset's 0.5 m/px on the official 0.25 m/px maps)
// would otherwise point-sample and skip source pixels, so both the map crop and the radar image
// are rendered `factor` times finer and area-averaged down: every model pixel is the mean of
// factor x factor source-resolution samples, and map and scan are treated alike.
// Values are float32 in [0, 1] (8-bit value / 255), image_px square.
#include <opencv2/core.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/core/model_config.hpp"

namespace rall::core {

// round(model_res / source_res), at least 1.
int supersampling_factor(double model_res_m, double source_res_m);

// An 8-bit or float image of (image_px * factor) square -> CV_32F image_px square in [0, 1]
// (8-bit input is divided by 255). Throws std::invalid_argument naming both sizes when the
// input is not image_px * factor square.
cv::Mat area_downsample(const cv::Mat& fine, int image_px, int factor);

// The map crop at `pose` as the model's map input.
cv::Mat model_map_crop(const cv::Mat& map, const MapInfo& info, const Pose2& pose,
                       const ModelConfig& config);

// The prior x_bar with x_bar ⊞ d = truth (Eq. 1): where the map is cropped in training when the
// network must find the offset d.
Pose2 prior_for_offset(const Pose2& truth, const Pose2& d);

}  // namespace rall::core
