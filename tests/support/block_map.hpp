#pragma once
// A square synthetic map at 0.5 m/px covered with random filled rectangles, so every place
// looks different: for tests of training, matching and tracking without real data.
#include <opencv2/imgproc.hpp>

#include "rall/core/map_info.hpp"

namespace rall::test {

struct BlockMap {
  cv::Mat image;
  core::MapInfo info;
  // side_px square, centred on the world origin; blocks up to max_w x max_h pixels.
  BlockMap(int side_px, int blocks, int max_w, int max_h, uint64_t seed) {
    image = cv::Mat::zeros(side_px, side_px, CV_8UC1);
    cv::RNG rng(seed);
    for (int k = 0; k < blocks; ++k) {
      const cv::Point a(rng.uniform(0, side_px), rng.uniform(0, side_px));
      cv::rectangle(image, a, a + cv::Point(rng.uniform(2, max_w), rng.uniform(2, max_h)),
                    cv::Scalar(255), cv::FILLED);
    }
    info.res_m = 0.5;
    const double half_m = side_px * info.res_m / 2;
    info.convention_abcd = {-half_m, half_m, -half_m, half_m};
    info.width_px = info.height_px = side_px;
  }
};

}  // namespace rall::test
