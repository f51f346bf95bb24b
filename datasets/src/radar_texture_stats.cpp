#include "rall/datasets/radar_texture_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

namespace rall::datasets {

namespace {

struct BinWindow {
  int first = 0;
  int end = 0;  // exclusive
};

BinWindow bin_window(const core::PolarScan& scan, const TextureWindow& window) {
  const double max_range =
      window.max_range_m > 0.0 ? window.max_range_m : scan.bin_count() * scan.range_res_m;
  BinWindow w;
  w.first = std::max(0, static_cast<int>(std::ceil(window.min_range_m / scan.range_res_m - 0.5)));
  w.end = std::min(scan.bin_count(), static_cast<int>(std::floor(max_range / scan.range_res_m)));
  return w;
}

// Sums for a normalised autocorrelation about the pooled mean: sum (x - m)(y - m) per lag.
struct LagSums {
  std::vector<double> cross;
  double variance = 0.0;
};

double energy_on_map(const core::PolarScan& scan, const BinWindow& w, const MapReference& ref,
                     double* total) {
  const double c = std::cos(ref.pose.theta), s = std::sin(ref.pose.theta);
  const double sign = scan.azimuth_ccw ? 1.0 : -1.0;
  double on = 0.0;
  for (int a = 0; a < scan.azimuth_count(); ++a) {
    const double fwd = std::cos(scan.azimuths_rad[a]);
    const double left = sign * std::sin(scan.azimuths_rad[a]);
    const uint8_t* row = scan.intensities.ptr<uint8_t>(a);
    for (int j = w.first; j < w.end; ++j) {
      if (row[j] == 0) continue;
      const double r = (j + 0.5) * scan.range_res_m;
      const double bx = r * fwd, by = r * left;
      const Eigen::Vector2i cell =
          core::world_to_cell(ref.info, ref.pose.x + c * bx - s * by, ref.pose.y + s * bx + c * by);
      *total += row[j];
      if (cell.x() >= 0 && cell.y() >= 0 && cell.x() < ref.occupied.cols &&
          cell.y() < ref.occupied.rows && ref.occupied.at<uint8_t>(cell.y(), cell.x()) > 0)
        on += row[j];
    }
  }
  return on;
}

}  // namespace

cv::Mat dilate_occupied(const cv::Mat& map, double res_m, double radius_m) {
  cv::Mat occupied = map > 0, dilated;
  const int r = std::max(0, static_cast<int>(std::lround(radius_m / res_m)));
  if (r == 0) return occupied;
  const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  cv::dilate(occupied, dilated, disc);
  return dilated;
}

RadarTextureStats compute_texture_stats(const std::vector<core::PolarScan>& scans,
                                        const TextureWindow& window,
                                        const std::vector<MapReference>& maps) {
  if (scans.empty()) throw std::invalid_argument("compute_texture_stats: no scans");
  if (!maps.empty() && maps.size() != scans.size())
    throw std::invalid_argument("compute_texture_stats: one map reference per scan expected");
  RadarTextureStats stats;
  double sum = 0.0;
  for (const core::PolarScan& scan : scans) {
    const BinWindow w = bin_window(scan, window);
    for (int a = 0; a < scan.azimuth_count(); ++a) {
      const uint8_t* row = scan.intensities.ptr<uint8_t>(a);
      for (int j = w.first; j < w.end; ++j) {
        stats.histogram[row[j]] += 1.0;
        sum += row[j];
      }
    }
    stats.bins += static_cast<long long>(std::max(0, w.end - w.first)) * scan.azimuth_count();
  }
  if (stats.bins == 0)
    throw std::invalid_argument("compute_texture_stats: the window holds no bins");
  for (double& h : stats.histogram) h /= static_cast<double>(stats.bins);
  stats.mean_intensity = sum / static_cast<double>(stats.bins);
  stats.empty_fraction = stats.histogram[0];

  const double m = stats.mean_intensity;
  LagSums az{std::vector<double>(kAzimuthLags.size(), 0.0), 0.0};
  LagSums rg{std::vector<double>(kRangeLags.size(), 0.0), 0.0};
  for (const core::PolarScan& scan : scans) {
    const BinWindow w = bin_window(scan, window);
    const int rows = scan.azimuth_count();
    for (int a = 0; a < rows; ++a) {
      const uint8_t* row = scan.intensities.ptr<uint8_t>(a);
      for (int j = w.first; j < w.end; ++j) az.variance += (row[j] - m) * (row[j] - m);
      for (std::size_t k = 0; k < kAzimuthLags.size(); ++k) {
        const uint8_t* other = scan.intensities.ptr<uint8_t>((a + kAzimuthLags[k]) % rows);
        for (int j = w.first; j < w.end; ++j) az.cross[k] += (row[j] - m) * (other[j] - m);
      }
      for (std::size_t k = 0; k < kRangeLags.size(); ++k)
        for (int j = w.first; j + kRangeLags[k] < w.end; ++j)
          rg.cross[k] += (row[j] - m) * (row[j + kRangeLags[k]] - m);
    }
  }
  rg.variance = az.variance;
  for (std::size_t k = 0; k < kAzimuthLags.size(); ++k)
    stats.azimuth_autocorr[k] = az.variance > 0.0 ? az.cross[k] / az.variance : 0.0;
  for (std::size_t k = 0; k < kRangeLags.size(); ++k)
    stats.range_autocorr[k] = rg.variance > 0.0 ? rg.cross[k] / rg.variance : 0.0;

  if (!maps.empty()) {
    double on = 0.0, total = 0.0;
    for (std::size_t i = 0; i < scans.size(); ++i)
      on += energy_on_map(scans[i], bin_window(scans[i], window), maps[i], &total);
    stats.map_energy_fraction = total > 0.0 ? on / total : 0.0;
  }
  return stats;
}

double histogram_jsd_bits(const std::array<double, 256>& p, const std::array<double, 256>& q) {
  double jsd = 0.0;
  for (int i = 0; i < 256; ++i) {
    const double mid = 0.5 * (p[i] + q[i]);
    if (p[i] > 0.0) jsd += 0.5 * p[i] * std::log2(p[i] / mid);
    if (q[i] > 0.0) jsd += 0.5 * q[i] * std::log2(q[i] / mid);
  }
  return std::max(0.0, jsd);
}

TextureComparison compare_texture(const RadarTextureStats& real, const RadarTextureStats& other,
                                  const TextureThresholds& t) {
  TextureComparison c;
  c.histogram_jsd_bits = histogram_jsd_bits(real.histogram, other.histogram);
  c.empty_fraction_abs_diff = std::abs(real.empty_fraction - other.empty_fraction);
  for (std::size_t k = 0; k < kAzimuthLags.size(); ++k)
    c.azimuth_autocorr_max_abs_diff =
        std::max(c.azimuth_autocorr_max_abs_diff,
                 std::abs(real.azimuth_autocorr[k] - other.azimuth_autocorr[k]));
  for (std::size_t k = 0; k < kRangeLags.size(); ++k)
    c.range_autocorr_max_abs_diff = std::max(
        c.range_autocorr_max_abs_diff, std::abs(real.range_autocorr[k] - other.range_autocorr[k]));
  c.histogram_ok = c.histogram_jsd_bits <= t.histogram_jsd_bits_max;
  c.empty_ok = c.empty_fraction_abs_diff <= t.empty_fraction_abs_max;
  c.azimuth_ok = c.azimuth_autocorr_max_abs_diff <= t.azimuth_autocorr_abs_max;
  c.range_ok = c.range_autocorr_max_abs_diff <= t.range_autocorr_abs_max;
  c.map_energy_ok = true;
  if (real.map_energy_fraction && other.map_energy_fraction) {
    const double a = *real.map_energy_fraction, b = *other.map_energy_fraction;
    c.map_energy_ratio = (a > 0.0 && b > 0.0) ? std::max(a / b, b / a) : INFINITY;
    c.map_energy_ok = *c.map_energy_ratio <= t.map_energy_ratio_max;
  }
  return c;
}

nlohmann::json to_json(const RadarTextureStats& s) {
  nlohmann::json j;
  j["bins"] = s.bins;
  j["mean_intensity_level"] = s.mean_intensity;
  j["empty_fraction"] = s.empty_fraction;
  for (std::size_t k = 0; k < kAzimuthLags.size(); ++k)
    j["azimuth_autocorr"]["lag_" + std::to_string(kAzimuthLags[k]) + "_azimuths"] =
        s.azimuth_autocorr[k];
  for (std::size_t k = 0; k < kRangeLags.size(); ++k)
    j["range_autocorr"]["lag_" + std::to_string(kRangeLags[k]) + "_bins"] = s.range_autocorr[k];
  if (s.map_energy_fraction) j["map_energy_fraction"] = *s.map_energy_fraction;
  j["histogram"] = std::vector<double>(s.histogram.begin(), s.histogram.end());
  return j;
}

nlohmann::json to_json(const TextureComparison& c) {
  nlohmann::json j;
  j["histogram_jsd_bits"] = c.histogram_jsd_bits;
  j["empty_fraction_abs_diff"] = c.empty_fraction_abs_diff;
  j["azimuth_autocorr_max_abs_diff"] = c.azimuth_autocorr_max_abs_diff;
  j["range_autocorr_max_abs_diff"] = c.range_autocorr_max_abs_diff;
  j["map_energy_ratio"] =
      c.map_energy_ratio ? nlohmann::json(*c.map_energy_ratio) : nlohmann::json();
  j["pass"] = {{"histogram", c.histogram_ok},      {"empty_fraction", c.empty_ok},
               {"azimuth_autocorr", c.azimuth_ok}, {"range_autocorr", c.range_ok},
               {"map_energy", c.map_energy_ok},    {"all", c.all_ok()}};
  return j;
}

nlohmann::json to_json(const TextureThresholds& t) {
  return {{"histogram_jsd_bits_max", t.histogram_jsd_bits_max},
          {"empty_fraction_abs_max", t.empty_fraction_abs_max},
          {"azimuth_autocorr_abs_max", t.azimuth_autocorr_abs_max},
          {"range_autocorr_abs_max", t.range_autocorr_abs_max},
          {"map_energy_ratio_max", t.map_energy_ratio_max}};
}

}  // namespace rall::datasets
