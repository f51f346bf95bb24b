#pragma once
// The embedding networks on one scan image and one map image, without LibTorch in the
// interface: what `rall embed` runs. Inputs are 8-bit single-channel images (value / 255) whose
// sides are divisible by 16; outputs are float32 images of the same size.
#include <filesystem>
#include <opencv2/core.hpp>

namespace rall::core {

struct EmbedResult {
  cv::Mat mask;          // F_m(R)
  cv::Mat scan_masked;   // R ⊙ F_m(R)
  cv::Mat scan_feature;  // E^r
  cv::Mat map_feature;   // E^l
};

// Loads the embedding networks from a safetensors file (official state-dict names; a patch
// network in the file is ignored) and runs them on `threads` CPU threads.
EmbedResult embed_images(const std::filesystem::path& weights, const cv::Mat& scan,
                         const cv::Mat& map, int threads);

}  // namespace rall::core
