#include "rall/core/model_inputs.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace rall::core {

int supersampling_factor(double model_res_m, double source_res_m) {
  if (!(model_res_m > 0.0) || !(source_res_m > 0.0))
    throw std::invalid_argument("supersampling_factor: resolutions must be positive");
  return std::max(1, static_cast<int>(std::lround(model_res_m / source_res_m)));
}

cv::Mat area_downsample(const cv::Mat& fine, int image_px, int factor) {
  const int expected = image_px * factor;
  if (fine.empty() || fine.channels() != 1 || fine.rows != expected || fine.cols != expected) {
    throw std::invalid_argument(
        "area_downsample: expected a single-channel " + std::to_string(expected) + " x " +
        std::to_string(expected) + " image, got " + std::to_string(fine.cols) + " x " +
        std::to_string(fine.rows) + " with " + std::to_string(fine.channels()) + " channels");
  }
  cv::Mat as_float;
  fine.convertTo(as_float, CV_32F, fine.depth() == CV_8U ? 1.0 / 255.0 : 1.0);
  if (factor == 1) return as_float;
  cv::Mat out;
  cv::resize(as_float, out, cv::Size(image_px, image_px), 0, 0, cv::INTER_AREA);
  return out;
}

cv::Mat model_map_crop(const cv::Mat& map, const MapInfo& info, const Pose2& pose,
                       const ModelConfig& config) {
  const int factor = supersampling_factor(config.res_m_per_px, info.res_m);
  const int fine_px = config.image_px * factor;
  const CropResult crop =
      crop_map(map, info, pose, fine_px, fine_px, config.res_m_per_px / factor, config.sampling);
  return area_downsample(crop.image, config.image_px, factor);
}

Pose2 prior_for_offset(const Pose2& truth, const Pose2& d) {
  const double c = std::cos(truth.theta), s = std::sin(truth.theta);
  return {truth.x - (c * d.x - s * d.y), truth.y - (s * d.x + c * d.y),
          wrap_angle(truth.theta - d.theta)};
}

}  // namespace rall::core
