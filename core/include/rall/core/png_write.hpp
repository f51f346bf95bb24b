#pragma once
// PNG files written atomically: every image the project writes (maps, simulated scans, masks).
#include <filesystem>

#include <opencv2/core.hpp>

namespace rall::core {

// Encodes `image` as PNG and writes it to <path>.tmp, then renames it over `path`.
void write_png_atomically(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace rall::core
