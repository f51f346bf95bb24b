#pragma once
// Numbers that tell real radar from a rendering of it, and the thresholds for "hard to tell
// apart". They were fixed from the real samples alone (before any simulator tuning; see
// datasets/README.md, "Simulated versus real radar") and are not to be moved to make a
// simulator pass.
//
// All statistics are taken over the polar bins between min_range_m and max_range_m (the first
// metres hold the vehicle's own returns):
//   histogram              the 256-level intensity histogram, normalised
//   empty_fraction         bins whose intensity is exactly 0 (Navtech's floor)
//   azimuth_autocorr[k]    normalised autocorrelation of intensity between azimuths i and
//                          i + lag (circular), over all bins; lags kAzimuthLags
//   range_autocorr[k]      the same between bins j and j + lag of one azimuth; kRangeLags
//   map_energy_fraction    the share of the summed intensity that falls on bins whose world
//                          point lies within occupied_radius_m of an occupied map cell, when a
//                          map and pose are given
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "rall/core/radar/polar_scan.hpp"

namespace rall::datasets {

inline constexpr std::array<int, 4> kAzimuthLags = {1, 2, 4, 8};
inline constexpr std::array<int, 5> kRangeLags = {1, 4, 16, 32, 64};

struct TextureWindow {
  double min_range_m = 2.5;
  double max_range_m = 0.0;  // 0: the scan's whole range
};

struct RadarTextureStats {
  std::array<double, 256> histogram{};
  double mean_intensity = 0.0;
  double empty_fraction = 0.0;
  std::array<double, kAzimuthLags.size()> azimuth_autocorr{};
  std::array<double, kRangeLags.size()> range_autocorr{};
  std::optional<double> map_energy_fraction;
  long long bins = 0;  // how many polar bins the statistics pooled
};

// A map to score energy against: the occupied cells (value > 0) dilated by
// occupied_radius_m, and the scan's pose in the map's world frame.
struct MapReference {
  cv::Mat occupied;  // CV_8UC1, the map (already dilated; see dilate_occupied)
  core::MapInfo info;
  core::Pose2 pose;
};

cv::Mat dilate_occupied(const cv::Mat& map, double res_m, double radius_m);

// Pools several scans of one sensor (e.g. the eleven real Oxford scans). Throws
// std::invalid_argument on an empty list or when the window holds no bins.
RadarTextureStats compute_texture_stats(const std::vector<core::PolarScan>& scans,
                                        const TextureWindow& window,
                                        const std::vector<MapReference>& maps = {});

// Jensen-Shannon divergence in bits (0 identical .. 1 disjoint).
double histogram_jsd_bits(const std::array<double, 256>& p, const std::array<double, 256>& q);

struct TextureThresholds {
  double histogram_jsd_bits_max = 0.02;
  double empty_fraction_abs_max = 0.05;
  double azimuth_autocorr_abs_max = 0.10;
  double range_autocorr_abs_max = 0.10;
  double map_energy_ratio_max = 1.5;  // sim / real and real / sim both at most this
};

struct TextureComparison {
  double histogram_jsd_bits = 0.0;
  double empty_fraction_abs_diff = 0.0;
  double azimuth_autocorr_max_abs_diff = 0.0;
  double range_autocorr_max_abs_diff = 0.0;
  std::optional<double> map_energy_ratio;  // max(sim / real, real / sim)
  bool histogram_ok = false, empty_ok = false, azimuth_ok = false, range_ok = false;
  bool map_energy_ok = false;  // true when neither side has a map figure
  bool all_ok() const {
    return histogram_ok && empty_ok && azimuth_ok && range_ok && map_energy_ok;
  }
};

TextureComparison compare_texture(const RadarTextureStats& real, const RadarTextureStats& other,
                                  const TextureThresholds& thresholds = {});

nlohmann::json to_json(const RadarTextureStats& stats);
nlohmann::json to_json(const TextureComparison& comparison);
nlohmann::json to_json(const TextureThresholds& thresholds);

}  // namespace rall::datasets
