#pragma once
// A core::PolarScan from a synthetic image and its azimuths, for the odometry tests.
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/radar/polar_scan.hpp"

namespace rall::test {

inline core::PolarScan polar_sweep(const cv::Mat& image, std::vector<double> azimuths_rad,
                                   double range_res_m, bool azimuth_ccw) {
  core::PolarScan scan;
  scan.intensities = image;
  scan.azimuths_rad = std::move(azimuths_rad);
  scan.range_res_m = range_res_m;
  scan.azimuth_ccw = azimuth_ccw;
  return scan;
}

}  // namespace rall::test
