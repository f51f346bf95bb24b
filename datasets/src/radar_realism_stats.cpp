#include "rall/datasets/radar_realism_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/radar_map_alignment.hpp"
#include "rall/datasets/scan_filter.hpp"

namespace rall::datasets {

namespace {

constexpr double kContinuityRangeM = 0.5;
constexpr double kSpectrumMinRangeM = 10.0, kSpectrumMaxRangeM = 60.0;
constexpr int kHighFrequencyDivisor = 16;
constexpr double kRingM = 2.5, kRingReferenceM = 10.0;
constexpr int kCartesianPx = 512;
constexpr double kCartesianResM = 0.25;

double wall_continuity(const core::PolarScan& scan) {
  core::ScanFilterConfig filter;
  filter.kind = core::ScanFilter::kKStrongest;
  const cv::Mat kept = apply_scan_filter(scan, filter).intensities;
  const int reach =
      std::max(1, static_cast<int>(std::lround(kContinuityRangeM / scan.range_res_m)));
  long long returns = 0, continued = 0;
  for (int a = 0; a < kept.rows; ++a) {
    const uint8_t* row = kept.ptr<uint8_t>(a);
    const uint8_t* next = kept.ptr<uint8_t>((a + 1) % kept.rows);
    for (int j = 0; j < kept.cols; ++j) {
      if (!row[j]) continue;
      ++returns;
      bool found = false;
      for (int w = std::max(0, j - reach); w <= std::min(kept.cols - 1, j + reach) && !found; ++w)
        found = next[w] != 0;
      continued += found;
    }
  }
  return returns ? static_cast<double>(continued) / static_cast<double>(returns) : 0.0;
}

double azimuth_hf_power(const core::PolarScan& scan) {
  const int first = static_cast<int>(kSpectrumMinRangeM / scan.range_res_m);
  const int last =
      std::min(scan.bin_count(), static_cast<int>(kSpectrumMaxRangeM / scan.range_res_m));
  if (last <= first) return 0.0;
  cv::Mat columns;
  scan.intensities.colRange(first, last).convertTo(columns, CV_32F);
  cv::Mat mean;
  cv::reduce(columns, mean, 0, cv::REDUCE_AVG);
  columns -= cv::repeat(mean, columns.rows, 1);
  cv::Mat spectrum;
  cv::dft(columns.t(), spectrum, cv::DFT_ROWS | cv::DFT_COMPLEX_OUTPUT);
  const int n = columns.rows, cutoff = n / kHighFrequencyDivisor;
  double high = 0.0, all = 0.0;
  for (int b = 0; b < spectrum.rows; ++b) {
    const cv::Vec2f* f = spectrum.ptr<cv::Vec2f>(b);
    for (int k = 1; k <= n / 2; ++k) {
      const double p = f[k][0] * f[k][0] + f[k][1] * f[k][1];
      all += p;
      if (k > cutoff) high += p;
    }
  }
  return all > 0.0 ? high / all : 0.0;
}

double near_ring_ratio(const core::PolarScan& scan) {
  const int ring = std::max(1, static_cast<int>(kRingM / scan.range_res_m));
  const int reference =
      std::min(scan.bin_count(), static_cast<int>(kRingReferenceM / scan.range_res_m));
  const double inner = cv::mean(scan.intensities.colRange(0, ring))[0];
  const double outer = cv::mean(scan.intensities.colRange(ring, reference))[0];
  return inner / std::max(outer, 1e-9);
}

std::array<double, kMapZnccRingEdgesM.size() - 1> map_zncc(const core::PolarScan& scan,
                                                           const cv::Mat& map,
                                                           const MapReference& ref) {
  CartesianGrid grid;
  grid.size_px = kCartesianPx;
  grid.res_m = kCartesianResM;
  cv::Mat radar;
  polar_to_cartesian(scan, grid).convertTo(radar, CV_32F);
  cv::Mat crop;
  core::crop_map(map, ref.info, ref.pose, kCartesianPx, kCartesianPx, kCartesianResM,
                 core::Sampling::kBilinear)
      .image.convertTo(crop, CV_32F);
  std::array<double, kMapZnccRingEdgesM.size() - 1> out{};
  for (std::size_t r = 0; r + 1 < kMapZnccRingEdgesM.size(); ++r) {
    std::vector<float> a, b;
    for (int y = 0; y < kCartesianPx; ++y)
      for (int x = 0; x < kCartesianPx; ++x) {
        const double rho =
            kCartesianResM * std::hypot(x + 0.5 - kCartesianPx / 2.0, y + 0.5 - kCartesianPx / 2.0);
        if (rho < kMapZnccRingEdgesM[r] || rho >= kMapZnccRingEdgesM[r + 1]) continue;
        a.push_back(radar.at<float>(y, x));
        b.push_back(crop.at<float>(y, x));
      }
    out[r] = zncc(cv::Mat(a), cv::Mat(b));
  }
  return out;
}

}  // namespace

RadarRealismStats compute_realism_stats(const std::vector<core::PolarScan>& scans,
                                        const cv::Mat& map, const std::vector<MapReference>& maps) {
  if (scans.empty()) throw std::invalid_argument("compute_realism_stats: no scans");
  if (!maps.empty() && maps.size() != scans.size())
    throw std::invalid_argument("compute_realism_stats: one map reference per scan");
  RadarRealismStats s;
  s.has_map = !maps.empty();
  for (std::size_t i = 0; i < scans.size(); ++i) {
    s.wall_continuity += wall_continuity(scans[i]);
    s.azimuth_hf_power += azimuth_hf_power(scans[i]);
    s.near_ring_ratio += near_ring_ratio(scans[i]);
    if (s.has_map) {
      const auto z = map_zncc(scans[i], map, maps[i]);
      for (std::size_t r = 0; r < z.size(); ++r) s.map_zncc_by_range[r] += z[r];
    }
  }
  const double n = static_cast<double>(scans.size());
  s.wall_continuity /= n;
  s.azimuth_hf_power /= n;
  s.near_ring_ratio /= n;
  for (double& z : s.map_zncc_by_range) z /= n;
  return s;
}

RealismComparison compare_realism(const RadarRealismStats& real, const RadarRealismStats& other,
                                  const RealismThresholds& t) {
  RealismComparison c;
  c.wall_continuity_abs_diff = std::abs(real.wall_continuity - other.wall_continuity);
  c.azimuth_hf_power_abs_diff = std::abs(real.azimuth_hf_power - other.azimuth_hf_power);
  if (real.has_map && other.has_map)
    for (std::size_t r = 0; r < real.map_zncc_by_range.size(); ++r)
      c.map_zncc_max_abs_diff =
          std::max(c.map_zncc_max_abs_diff,
                   std::abs(real.map_zncc_by_range[r] - other.map_zncc_by_range[r]));
  const double a = std::max(real.near_ring_ratio, 1e-3), b = std::max(other.near_ring_ratio, 1e-3);
  c.near_ring_ratio = std::max(a / b, b / a);
  c.continuity_ok = c.wall_continuity_abs_diff <= t.wall_continuity_abs_max;
  c.spectrum_ok = c.azimuth_hf_power_abs_diff <= t.azimuth_hf_power_abs_max;
  c.map_zncc_ok = c.map_zncc_max_abs_diff <= t.map_zncc_abs_max;
  c.ring_ok = c.near_ring_ratio <= t.near_ring_ratio_max;
  return c;
}

nlohmann::json to_json(const RadarRealismStats& s) {
  nlohmann::json j = {{"wall_continuity", s.wall_continuity},
                      {"azimuth_hf_power", s.azimuth_hf_power},
                      {"near_ring_ratio", s.near_ring_ratio}};
  if (s.has_map) {
    j["map_zncc_by_range"] = s.map_zncc_by_range;
    j["map_zncc_ring_edges_m"] = kMapZnccRingEdgesM;
  }
  return j;
}

nlohmann::json to_json(const RealismComparison& c) {
  return {{"wall_continuity_abs_diff", c.wall_continuity_abs_diff},
          {"azimuth_hf_power_abs_diff", c.azimuth_hf_power_abs_diff},
          {"map_zncc_max_abs_diff", c.map_zncc_max_abs_diff},
          {"near_ring_ratio", c.near_ring_ratio},
          {"pass",
           {{"wall_continuity", c.continuity_ok},
            {"azimuth_spectrum", c.spectrum_ok},
            {"map_zncc_by_range", c.map_zncc_ok},
            {"near_ring", c.ring_ok},
            {"all", c.all_ok()}}}};
}

nlohmann::json to_json(const RealismThresholds& t) {
  return {{"wall_continuity_abs_max", t.wall_continuity_abs_max},
          {"azimuth_hf_power_abs_max", t.azimuth_hf_power_abs_max},
          {"map_zncc_abs_max", t.map_zncc_abs_max},
          {"near_ring_ratio_max", t.near_ring_ratio_max}};
}

}  // namespace rall::datasets
