#pragma once
// Polar radar scan -> a square cartesian image in the vehicle frame of core's map crop, so a
// radar image and a map crop at the same pose overlay.
//
// Output pixel (r, c) of an N x N image has its centre at body coordinates
//   forward = (N / 2 - (r + 0.5)) * res,  left = (N / 2 - (c + 0.5)) * res
// (vehicle at the centre, forward up, left to the left). Its sample point has range
// rho = hypot(forward, left) and azimuth alpha, the angle from forward in the scan's azimuth
// direction (clockwise unless scan.azimuth_ccw), in [0, 2 pi).
//   Range:   bin j is centred at (j + 0.5) * range_res_m; the bin coordinate
//            rho / range_res_m - 0.5 is clamped to [0, bins - 1] (the SDK clamps the
//            centre the same way); rho > max range gives 0.
//   Azimuth: the two rows whose azimuths bracket alpha, taken from scan.azimuths_rad (not
//            assumed uniform), wrapping from the last row to the first across 2 pi.
//   kBilinear interpolates linearly in azimuth angle and in range between those rows and bins
//   (OpenCV remap, 1/32-pixel weights); kNearest takes the nearer row and the bin containing
//   rho.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/core/radar/polar_scan.hpp"

namespace rall::datasets {

struct CartesianGrid {
  int size_px = 512;    // the output is size_px x size_px
  double res_m = 0.25;  // metres per pixel
  core::Sampling sampling = core::Sampling::kBilinear;
  double max_range_m = 0.0;  // 0: the scan's whole range, bins * range_res_m
};

// The cached lookup. It keeps the per-pixel range and angle while the scan geometry (bins,
// range resolution, direction) stays, and the finished remap tables while the azimuths also
// stay, so converting a stream of frames costs one remap per frame (plus a linear pass when a
// frame's encoder azimuths differ from the previous frame's). Not thread-safe: use one per
// thread.
class PolarToCartesian {
 public:
  // Throws std::invalid_argument on a non-positive size or resolution.
  explicit PolarToCartesian(const CartesianGrid& grid);

  // CV_8UC1, grid.size_px square. Throws std::invalid_argument on an empty or non-8-bit scan,
  // azimuths that do not match the rows, lie outside [0, 2 pi) or go back, or a
  // non-positive range resolution.
  cv::Mat convert(const core::PolarScan& scan);

  const CartesianGrid& grid() const { return grid_; }

 private:
  struct Geometry {
    int bins = 0;
    double range_res_m = 0.0;
    bool azimuth_ccw = false;
    std::vector<float> range_coord;  // per pixel; < 0 outside the range
    std::vector<double> angle_rad;   // per pixel, in [0, 2 pi)
    std::vector<int32_t> by_angle;   // pixels inside the range, by increasing angle
  };

  void build_geometry(const core::PolarScan& scan);
  void build_tables(const std::vector<double>& azimuths_rad);

  CartesianGrid grid_;
  Geometry geometry_;
  std::vector<double> table_azimuths_;
  cv::Mat map1_, map2_;  // fixed-point remap tables (cv::convertMaps)
  cv::Mat padded_;       // the scan with its first row repeated below the last
};

// One-off conversion (builds the lookup each call; use PolarToCartesian for streams).
cv::Mat polar_to_cartesian(const core::PolarScan& scan, const CartesianGrid& grid);

}  // namespace rall::datasets
