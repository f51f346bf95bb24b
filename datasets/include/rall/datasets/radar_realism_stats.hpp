#pragma once
// Statistics of how real radar shows structure, where the texture statistics
// (radar_texture_stats.hpp) are blind: the gaps seen between real scans and the simulator in
// results/sim_vs_real.png. Their thresholds were fixed from the real samples alone (real
// against real), before any simulator change; they are not to be moved to make a simulator
// pass.
//   wall_continuity      of each azimuth's strongest returns (the k_strongest filter: k = 12,
//                        level >= 60, beyond 2.5 m), the share with a kept return in the next
//                        azimuth within ±0.5 m of range: long continuous walls score high,
//                        speckled dots low
//   azimuth_hf_power     per range bin from 10 to 60 m, the power spectrum of intensity along
//                        azimuth (mean removed); the share above 1/16 of the azimuth count
//                        (periods under 22.5 deg): speckle and wide wedges against thin arcs
//                        and walls
//   map_zncc_by_range    zero-mean normalised cross-correlation of the cartesian scan
//                        (0.25 m/px) with the lidar map at the pose, per range ring: how far
//                        out structure still agrees with the map
//   near_ring_ratio      mean intensity within 2.5 m over that from 2.5 to 10 m (the near-range
//                        ring of the real sensors)
#include <array>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "rall/core/radar/polar_scan.hpp"
#include "rall/datasets/radar_texture_stats.hpp"

namespace rall::datasets {

inline constexpr std::array<double, 5> kMapZnccRingEdgesM = {2.5, 15.0, 30.0, 45.0, 64.0};

struct RadarRealismStats {
  double wall_continuity = 0.0;
  double azimuth_hf_power = 0.0;
  std::array<double, kMapZnccRingEdgesM.size() - 1> map_zncc_by_range{};
  bool has_map = false;
  double near_ring_ratio = 0.0;
};

// Pools the scans (means over scans). `maps` may be empty (no map_zncc_by_range) or hold one
// reference per scan; only its info and pose are used, with `map` the undilated map.
RadarRealismStats compute_realism_stats(const std::vector<core::PolarScan>& scans,
                                        const cv::Mat& map, const std::vector<MapReference>& maps);

// The largest real-against-real difference (Oxford scans 0-4 against 5-10 with their map;
// Oxford against MulRan without) rounded up: continuity 0.089, spectrum 0.049, map ZNCC 0.070,
// near ring 1.79 (results/sim_vs_real.json, realism.real_vs_real).
struct RealismThresholds {
  double wall_continuity_abs_max = 0.10;
  double azimuth_hf_power_abs_max = 0.05;
  double map_zncc_abs_max = 0.10;    // the largest difference over the rings
  double near_ring_ratio_max = 2.0;  // max(a / b, b / a)
};

struct RealismComparison {
  double wall_continuity_abs_diff = 0.0;
  double azimuth_hf_power_abs_diff = 0.0;
  double map_zncc_max_abs_diff = 0.0;  // 0 when either side has no map
  double near_ring_ratio = 1.0;
  bool continuity_ok = false, spectrum_ok = false, map_zncc_ok = false, ring_ok = false;
  bool all_ok() const { return continuity_ok && spectrum_ok && map_zncc_ok && ring_ok; }
};

RealismComparison compare_realism(const RadarRealismStats& real, const RadarRealismStats& other,
                                  const RealismThresholds& thresholds = {});

nlohmann::json to_json(const RadarRealismStats& stats);
nlohmann::json to_json(const RealismComparison& comparison);
nlohmann::json to_json(const RealismThresholds& thresholds);

}  // namespace rall::datasets
