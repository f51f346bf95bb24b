#include "rall/datasets/scan_augmentation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "rall/base/random.hpp"

namespace rall::datasets {

namespace {

constexpr uint64_t kArtefactStream = 0x61727466;
constexpr uint64_t kSimParamStream = 0x73696d70;

uint8_t clamp_level(double v) {
  return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

int uniform_int(base::Random& rng, int lo, int hi) {  // [lo, hi]
  return lo +
         static_cast<int>(std::min<double>(hi - lo, std::floor(rng.uniform() * (hi - lo + 1))));
}

void raise_to(uint8_t& bin, double level) {
  bin = std::max(bin, clamp_level(level));
}

// Thin arcs at the range of strong returns, as a reflector's azimuth sidelobes draw them.
void add_range_arcs(cv::Mat& img, base::Random& rng, const ArtefactRanges& r, double deg_per_az) {
  const int arcs = uniform_int(rng, 0, r.max_range_arcs);
  if (arcs == 0) return;
  std::vector<std::pair<uint8_t, int>> peaks;  // (level, azimuth * cols + bin), per-azimuth max
  for (int a = 0; a < img.rows; ++a) {
    const uint8_t* row = img.ptr<uint8_t>(a);
    const int j = static_cast<int>(std::max_element(row, row + img.cols) - row);
    peaks.emplace_back(row[j], a * img.cols + j);
  }
  const std::size_t top = std::min<std::size_t>(peaks.size(), 20);
  std::partial_sort(peaks.begin(), peaks.begin() + top, peaks.end(),
                    [](const auto& l, const auto& q) { return l.first > q.first; });
  for (int i = 0; i < arcs; ++i) {
    const auto [level, where] = peaks[uniform_int(rng, 0, static_cast<int>(top) - 1)];
    const int a0 = where / img.cols, j0 = where % img.cols;
    const int half = static_cast<int>(
        rng.uniform(r.arc_halfwidth_min_deg, r.arc_halfwidth_max_deg) / deg_per_az);
    const double arc = level - rng.uniform(r.arc_drop_min_levels, r.arc_drop_max_levels);
    for (int da = -half; da <= half; ++da) {
      uint8_t* row = img.ptr<uint8_t>(((a0 + da) % img.rows + img.rows) % img.rows);
      for (int j = std::max(0, j0 - 2); j <= std::min(img.cols - 1, j0 + 2); ++j)
        raise_to(row[j], arc - 3.0 * std::abs(j - j0) + 2.0 * rng.normal());
    }
  }
}

void add_radial_streaks(cv::Mat& img, base::Random& rng, const ArtefactRanges& r) {
  const double prob = rng.uniform(0.0, r.streak_prob_max);
  for (int a = 0; a < img.rows; ++a) {
    if (rng.uniform() >= prob) continue;
    const double level = rng.uniform(r.streak_min_levels, r.streak_max_levels);
    uint8_t* row = img.ptr<uint8_t>(a);
    for (int j = 0; j < img.cols; ++j) raise_to(row[j], level + 4.0 * rng.normal());
  }
}

void add_clutter_blobs(cv::Mat& img, base::Random& rng, const ArtefactRanges& r, double res_m) {
  const int blobs = uniform_int(rng, 0, r.max_clutter_blobs);
  for (int b = 0; b < blobs; ++b) {
    const int a0 = uniform_int(rng, 0, img.rows - 1), width = uniform_int(rng, 1, 4);
    const int j0 = uniform_int(rng, static_cast<int>(5.0 / res_m), img.cols - 1);
    const int extent = std::max(1, static_cast<int>(rng.uniform(0.3, r.blob_max_extent_m) / res_m));
    const double level = rng.uniform(r.blob_min_levels, r.blob_max_levels);
    for (int da = 0; da < width; ++da) {
      uint8_t* row = img.ptr<uint8_t>((a0 + da) % img.rows);
      for (int j = j0; j < std::min(img.cols, j0 + extent); ++j)
        raise_to(row[j], level + 5.0 * rng.normal());
    }
  }
}

}  // namespace

std::string augmentation_name(Augmentation a) {
  switch (a) {
    case Augmentation::kArtefacts:
      return "artefacts";
    case Augmentation::kSimParams:
      return "sim_params";
    case Augmentation::kBoth:
      return "both";
    default:
      return "none";
  }
}

Augmentation augmentation_from_name(const std::string& name) {
  for (Augmentation a : {Augmentation::kNone, Augmentation::kArtefacts, Augmentation::kSimParams,
                         Augmentation::kBoth})
    if (augmentation_name(a) == name) return a;
  throw std::invalid_argument("unknown augmentation '" + name +
                              "' (known: none, artefacts, sim_params, both)");
}

core::PolarScan augment_artefacts(const core::PolarScan& scan, uint64_t key,
                                  const ArtefactRanges& r) {
  base::Random rng(base::stream_seed(key, kArtefactStream, 0));
  core::PolarScan out = scan;
  cv::Mat img = scan.intensities.clone();
  const double gain = rng.uniform(-r.gain_levels, r.gain_levels);
  for (int a = 0; a < img.rows; ++a) {
    uint8_t* row = img.ptr<uint8_t>(a);
    for (int j = 0; j < img.cols; ++j)
      if (row[j] > 0) row[j] = clamp_level(row[j] + gain);
  }
  const double deg_per_az = 360.0 / img.rows;
  add_range_arcs(img, rng, r, deg_per_az);
  add_radial_streaks(img, rng, r);
  add_clutter_blobs(img, rng, r, scan.range_res_m);
  if (rng.uniform() < r.occlusion_prob) {
    const int a0 = uniform_int(rng, 0, img.rows - 1);
    const int width = static_cast<int>(rng.uniform(5.0, 45.0) / deg_per_az);
    for (int da = 0; da < width; ++da) {
      uint8_t* row = img.ptr<uint8_t>((a0 + da) % img.rows);
      for (int j = 0; j < img.cols; ++j)
        row[j] = std::min(row[j], clamp_level(r.occlusion_level + 4.0 * rng.normal()));
    }
  }
  if (rng.uniform() < r.ring_prob) {
    const int bins = std::min(img.cols, static_cast<int>(rng.uniform(1.0, 3.0) / scan.range_res_m));
    const double level = rng.uniform(60.0, 100.0);
    for (int a = 0; a < img.rows; ++a) {
      uint8_t* row = img.ptr<uint8_t>(a);
      for (int j = 0; j < bins; ++j) raise_to(row[j], level + 3.0 * rng.normal());
    }
  }
  out.intensities = img;
  return out;
}

sim::RadarSimParams randomize_sim_params(const sim::RadarSimParams& base, uint64_t key,
                                         const RandomizedSimRanges& r) {
  base::Random rng(base::stream_seed(key, kSimParamStream, 0));
  sim::RadarSimParams p = base;
  p.beam_width_deg *= rng.uniform(r.beam_width_scale_min, r.beam_width_scale_max);
  p.facet_sigma_db = rng.uniform(r.facet_sigma_min_db, r.facet_sigma_max_db);
  p.incidence_exponent = rng.uniform(r.incidence_exponent_min, r.incidence_exponent_max);
  p.incidence_floor = rng.uniform(r.incidence_floor_min, r.incidence_floor_max);
  p.attenuation_ref_m *= rng.uniform(r.attenuation_ref_scale_min, r.attenuation_ref_scale_max);
  p.structure_transmission =
      rng.uniform(r.structure_transmission_min, r.structure_transmission_max);
  p.azimuth_sidelobe_db += rng.uniform(-r.azimuth_sidelobe_db, r.azimuth_sidelobe_db);
  p.azimuth_sidelobe_halfwidth_deg =
      rng.uniform(r.sidelobe_halfwidth_min_deg, r.sidelobe_halfwidth_max_deg);
  p.range_sidelobe_db += rng.uniform(-r.range_sidelobe_db, r.range_sidelobe_db);
  p.streak_db += rng.uniform(r.streak_db_min, r.streak_db_max);
  p.gain_db += rng.uniform(-r.gain_db, r.gain_db);
  p.noise_floor_db += rng.uniform(-r.noise_floor_db, r.noise_floor_db);
  return p;
}

}  // namespace rall::datasets
