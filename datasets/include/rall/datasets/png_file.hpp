#pragma once
// PNG files read strictly (core/png_write.hpp writes them).
//
// read_png checks the structure before decoding: the 8-byte signature, IHDR first, and every
// chunk inside the file up to IEND. A truncated download therefore fails with a message that
// names the file and the missing bytes, instead of decoding to a partial image.
#include <filesystem>

#include <opencv2/core.hpp>

namespace rall::datasets {

struct PngHeader {
  int width = 0;
  int height = 0;
  int bit_depth = 0;
  int color_type = 0;  // 0 gray, 2 RGB, 3 palette, 4 gray + alpha, 6 RGBA
};

// The IHDR fields, read without decoding the image. Throws base::InputError naming the file.
PngHeader read_png_header(const std::filesystem::path& path);

// kLibdeflate inflates 8-bit grayscale images with libdeflate and unfilters them here (about a
// third of OpenCV's time on a radar scan, BM_DecodePng); other PNG kinds go through OpenCV.
// kOpenCv is the reference: cv::imdecode for every image.
enum class PngDecoder { kLibdeflate, kOpenCv };

// The decoded image as stored (cv::IMREAD_UNCHANGED). Throws base::InputError naming the
// file when it is missing, not a PNG, truncated or undecodable.
cv::Mat read_png(const std::filesystem::path& path, PngDecoder decoder = PngDecoder::kLibdeflate);

}  // namespace rall::datasets
