#pragma once
// Pictures (plots, tracks on maps) as PNG at the strongest zlib level, written atomically:
// lossless, half the size of OpenCV's default for line art, so committed pictures stay small.
#include <filesystem>
#include <opencv2/core.hpp>

namespace rall::tools {

void write_picture_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace rall::tools
