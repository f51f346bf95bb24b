#include "rall/datasets/polar_to_cartesian.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace rall::datasets {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
// A remap coordinate far enough outside the source that bilinear reads only the zero border.
constexpr float kOutsideCoord = -4.0f;

void check_scan(const core::PolarScan& scan) {
  if (scan.intensities.empty() || scan.intensities.type() != CV_8UC1) {
    throw std::invalid_argument("polar_to_cartesian: intensities must be non-empty CV_8UC1");
  }
  if (static_cast<int>(scan.azimuths_rad.size()) != scan.intensities.rows) {
    throw std::invalid_argument("polar_to_cartesian: " + std::to_string(scan.azimuths_rad.size()) +
                                " azimuths for " + std::to_string(scan.intensities.rows) + " rows");
  }
  if (!std::isfinite(scan.range_res_m) || scan.range_res_m <= 0.0) {
    throw std::invalid_argument("polar_to_cartesian: range resolution must be > 0");
  }
  for (double a : scan.azimuths_rad) {
    if (!(a >= 0.0 && a < kTwoPi)) {
      throw std::invalid_argument("polar_to_cartesian: azimuth " + std::to_string(a) +
                                  " rad is outside [0, 2 pi)");
    }
  }
  if (const int bad = core::first_azimuth_out_of_order(scan.azimuths_rad); bad >= 0) {
    throw std::invalid_argument("polar_to_cartesian: azimuth of row " + std::to_string(bad) +
                                " goes back (azimuths must increase once around the circle)");
  }
}

}  // namespace

PolarToCartesian::PolarToCartesian(const CartesianGrid& grid) : grid_(grid) {
  if (grid.size_px <= 0) {
    throw std::invalid_argument("polar_to_cartesian: size must be > 0 px, got " +
                                std::to_string(grid.size_px));
  }
  if (!std::isfinite(grid.res_m) || grid.res_m <= 0.0) {
    throw std::invalid_argument("polar_to_cartesian: resolution must be > 0 m/px, got " +
                                std::to_string(grid.res_m));
  }
  if (!std::isfinite(grid.max_range_m) || grid.max_range_m < 0.0) {
    throw std::invalid_argument("polar_to_cartesian: max range must be >= 0 m");
  }
}

void PolarToCartesian::build_geometry(const core::PolarScan& scan) {
  Geometry& g = geometry_;
  g.bins = scan.bin_count();
  g.range_res_m = scan.range_res_m;
  g.azimuth_ccw = scan.azimuth_ccw;
  const int n = grid_.size_px;
  const double full_range = g.bins * g.range_res_m;
  const double max_range =
      grid_.max_range_m > 0.0 ? std::min(grid_.max_range_m, full_range) : full_range;

  g.range_coord.assign(static_cast<std::size_t>(n) * n, -1.0f);
  g.angle_rad.assign(static_cast<std::size_t>(n) * n, 0.0);
  g.by_angle.clear();
  for (int r = 0; r < n; ++r) {
    const double forward = (n / 2.0 - (r + 0.5)) * grid_.res_m;
    for (int c = 0; c < n; ++c) {
      const double left = (n / 2.0 - (c + 0.5)) * grid_.res_m;
      const double rho = std::hypot(forward, left);
      if (rho > max_range) continue;
      const int32_t p = r * n + c;
      const double u = rho / g.range_res_m - 0.5;
      g.range_coord[p] = static_cast<float>(std::clamp(u, 0.0, g.bins - 1.0));
      double angle = std::atan2(g.azimuth_ccw ? left : -left, forward);
      if (angle < 0.0) angle += kTwoPi;
      if (angle >= kTwoPi) angle = 0.0;
      g.angle_rad[p] = angle;
      g.by_angle.push_back(p);
    }
  }
  std::sort(g.by_angle.begin(), g.by_angle.end(),
            [&](int32_t a, int32_t b) { return g.angle_rad[a] < g.angle_rad[b]; });
  table_azimuths_.clear();
}

// Row coordinate of every pixel: the bracketing rows found by one merge of the pixels (sorted
// by angle) with the azimuths (in cyclic order from the row after the wrap).
void PolarToCartesian::build_tables(const std::vector<double>& azimuths_rad) {
  const Geometry& g = geometry_;
  const int rows = static_cast<int>(azimuths_rad.size());
  int start = 0;  // the row after the wrap, where the cyclic order begins
  for (int i = 1; i < rows && start == 0; ++i) {
    if (azimuths_rad[i] < azimuths_rad[i - 1]) start = i;
  }
  std::vector<double> knots(rows + 1);
  for (int j = 0; j < rows; ++j) knots[j] = azimuths_rad[(start + j) % rows];
  knots[rows] = knots[0] + kTwoPi;

  const int n = grid_.size_px;
  cv::Mat map_x(n, n, CV_32FC1, cv::Scalar(kOutsideCoord));
  cv::Mat map_y(n, n, CV_32FC1, cv::Scalar(kOutsideCoord));
  auto* mx = map_x.ptr<float>();
  auto* my = map_y.ptr<float>();
  int j = 0;
  for (const int32_t p : g.by_angle) {
    double angle = g.angle_rad[p];
    int bracket = rows - 1;  // angles below the first azimuth lie in the wrap bracket
    if (angle >= knots[0]) {
      while (j < rows - 1 && knots[j + 1] <= angle) ++j;
      bracket = j;
    } else {
      angle += kTwoPi;
    }
    const double width = knots[bracket + 1] - knots[bracket];
    const double fraction = width > 0.0 ? (angle - knots[bracket]) / width : 0.0;
    // Row rows is the copy of row 0 below the last, so bracket rows - 1 -> 0 stays contiguous.
    const int row = (start + bracket) % rows;
    mx[p] = g.range_coord[p];
    my[p] = static_cast<float>(row + fraction);
  }
  const bool nearest = grid_.sampling == core::Sampling::kNearest;
  cv::convertMaps(map_x, map_y, map1_, map2_, CV_16SC2, nearest);
  table_azimuths_ = azimuths_rad;
}

cv::Mat PolarToCartesian::convert(const core::PolarScan& scan) {
  check_scan(scan);
  if (geometry_.range_coord.empty() || geometry_.bins != scan.bin_count() ||
      geometry_.range_res_m != scan.range_res_m || geometry_.azimuth_ccw != scan.azimuth_ccw) {
    build_geometry(scan);
  }
  if (table_azimuths_ != scan.azimuths_rad) build_tables(scan.azimuths_rad);

  const int rows = scan.azimuth_count();
  padded_.create(rows + 1, scan.bin_count(), CV_8UC1);
  scan.intensities.copyTo(padded_.rowRange(0, rows));
  scan.intensities.row(0).copyTo(padded_.row(rows));

  cv::Mat out;
  const bool nearest = grid_.sampling == core::Sampling::kNearest;
  cv::remap(padded_, out, map1_, map2_, nearest ? cv::INTER_NEAREST : cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return out;
}

cv::Mat polar_to_cartesian(const core::PolarScan& scan, const CartesianGrid& grid) {
  PolarToCartesian converter(grid);
  return converter.convert(scan);
}

}  // namespace rall::datasets
