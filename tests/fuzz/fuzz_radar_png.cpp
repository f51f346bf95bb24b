// PNG files through the libdeflate path and OpenCV, then the RobotCar and MulRan polar readers
// (datasets/png_file, robotcar_radar, mulran_radar). The fast path must agree with OpenCV on
// every image both accept.
#include <cstdlib>

#include "fuzz_input.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/datasets/robotcar_radar.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace rall::datasets;
  const auto path = rall::fuzz::write_input(data, size, ".png");
  cv::Mat fast, reference;
  rall::fuzz::refused_is_fine([&] { fast = read_png(path); });
  rall::fuzz::refused_is_fine([&] { reference = read_png(path, PngDecoder::kOpenCv); });
  if (!fast.empty() && !reference.empty() &&
      (fast.size() != reference.size() || fast.type() != reference.type() ||
       cv::norm(fast, reference, cv::NORM_INF) != 0))
    std::abort();  // the two decoders disagree on an image both accepted
  rall::fuzz::refused_is_fine([&] { read_robotcar_scan(path, rall::core::cts350x()); });
  rall::fuzz::refused_is_fine([&] { read_mulran_polar_png(path, rall::core::cir204h()); });
  return 0;
}
