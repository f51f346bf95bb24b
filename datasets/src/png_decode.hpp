#pragma once
// The fast PNG path: 8-bit grayscale, non-interlaced images (every radar scan of the supported
// layouts) inflated by libdeflate and unfiltered here. Other PNG kinds return an empty Mat and
// the caller decodes them with OpenCV.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

namespace rall::datasets::detail {

// `bytes` is a whole PNG file whose signature, IHDR and chunk bounds were checked already.
// Throws base::InputError naming `path` on a chunk CRC mismatch or corrupt image data.
cv::Mat decode_gray8_png(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);

}  // namespace rall::datasets::detail
