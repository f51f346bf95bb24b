#include "rall/core/odometry/radar_features.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rall::core {
namespace {

struct Peak {
  int value;
  int bin;
};

// The strongest local maxima of one azimuth above its threshold, at least nms_bins apart.
void azimuth_peaks(const uint8_t* row, int j0, int j1, const RadarFeatureParams& p, int nms_bins,
                   std::vector<Peak>& candidates, std::vector<int>& kept) {
  double sum = 0.0, sum_sq = 0.0;
  for (int j = j0; j < j1; ++j) {
    sum += row[j];
    sum_sq += double(row[j]) * row[j];
  }
  const double n = j1 - j0;
  const double mean = sum / n;
  const double stddev = std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
  const int threshold = std::max(p.min_intensity, int(std::ceil(mean + p.noise_sigmas * stddev)));

  candidates.clear();
  for (int j = j0; j < j1; ++j) {
    const int v = row[j];
    if (v < threshold) continue;
    // A plateau yields its last bin; the edges of the band compare with the bins beyond it.
    const int left = j > 0 ? row[j - 1] : -1;
    const int right = j + 1 < j1 ? row[j + 1] : -1;
    if (v >= left && v > right) candidates.push_back({v, j});
  }
  std::sort(candidates.begin(), candidates.end(), [](const Peak& a, const Peak& b) {
    return a.value != b.value ? a.value > b.value : a.bin < b.bin;
  });
  kept.clear();
  for (const Peak& c : candidates) {
    if (int(kept.size()) >= p.max_points_per_azimuth) break;
    const bool near_stronger = std::any_of(kept.begin(), kept.end(),
                                           [&](int b) { return std::abs(b - c.bin) <= nms_bins; });
    if (!near_stronger) kept.push_back(c.bin);
  }
}

// The centroid of the points (and of their sweep fractions) in each occupied cell. The two
// halves of the sweep are kept apart so that a cell on the seam between the last and the first
// azimuth does not average the start and the end of the sweep in time.
void thin_on_grid(RadarFeatures& f, double cell) {
  const std::size_t n = f.points.size();
  std::vector<int64_t> keys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int64_t cx = int64_t(std::floor(f.points[i].x() / cell));
    const int64_t cy = int64_t(std::floor(f.points[i].y() / cell));
    const int64_t half = f.sweep_fraction[i] >= 0.5f ? 1 : 0;
    keys[i] = (cx * 2 + half) * (int64_t(1) << 32) + (cy & 0xffffffff);
  }
  std::vector<uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });

  RadarFeatures out;
  out.peaks = f.peaks;
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double fraction = 0.0;
    while (end < n && keys[order[end]] == keys[order[begin]]) {
      sum += f.points[order[end]];
      fraction += f.sweep_fraction[order[end]];
      ++end;
    }
    const double count = double(end - begin);
    out.points.push_back(sum / count);
    out.sweep_fraction.push_back(float(fraction / count));
    begin = end;
  }
  f = std::move(out);
}

}  // namespace

void validate(const RadarFeatureParams& p) {
  auto fail = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("radar feature parameter '" + key + "': " + what);
  };
  if (p.max_points_per_azimuth < 1) fail("max_points_per_azimuth", "must be >= 1");
  if (p.min_intensity < 0 || p.min_intensity > 255) fail("min_intensity", "must be in [0, 255]");
  if (!(p.noise_sigmas >= 0)) fail("noise_sigmas", "must be >= 0");
  if (!(p.nms_radius_m >= 0)) fail("nms_radius_m", "must be >= 0");
  if (!(p.min_range_m >= 0)) fail("min_range_m", "must be >= 0");
  if (!(p.max_range_m > p.min_range_m)) fail("max_range_m", "must be > min_range_m");
  if (!(p.grid_size_m >= 0)) fail("grid_size_m", "must be >= 0");
}

RadarFeatures extract_radar_features(const PolarScan& sweep, const RadarFeatureParams& p) {
  const cv::Mat& image = sweep.intensities;
  if (image.type() != CV_8UC1)
    throw std::invalid_argument("radar sweep: intensities must be CV_8UC1");
  if (int(sweep.azimuths_rad.size()) != image.rows)
    throw std::invalid_argument("radar sweep: " + std::to_string(sweep.azimuths_rad.size()) +
                                " azimuths for " + std::to_string(image.rows) + " rows");
  if (!(sweep.range_res_m > 0)) throw std::invalid_argument("radar sweep: range_res_m <= 0");

  const double res = sweep.range_res_m;
  const int j0 = std::max(0, int(std::ceil(p.min_range_m / res - 0.5)));
  const int j1 = std::min(image.cols, int(std::floor(p.max_range_m / res - 0.5)) + 1);
  const int nms_bins = int(std::round(p.nms_radius_m / res));
  const double side = sweep.azimuth_ccw ? 1.0 : -1.0;

  RadarFeatures f;
  f.points.reserve(std::size_t(image.rows) * p.max_points_per_azimuth);
  f.sweep_fraction.reserve(f.points.capacity());
  if (j1 - j0 < 1) return f;
  std::vector<Peak> candidates;
  std::vector<int> kept;
  for (int i = 0; i < image.rows; ++i) {
    azimuth_peaks(image.ptr<uint8_t>(i), j0, j1, p, nms_bins, candidates, kept);
    const double a = sweep.azimuths_rad[i];
    const double c = std::cos(a), s = side * std::sin(a);
    const float fraction = float((i + 0.5) / image.rows);
    for (int j : kept) {
      const double r = (j + 0.5) * res;
      f.points.emplace_back(r * c, r * s);
      f.sweep_fraction.push_back(fraction);
    }
  }
  f.peaks = int(f.points.size());
  if (p.grid_size_m > 0) thin_on_grid(f, p.grid_size_m);
  return f;
}

}  // namespace rall::core
