#pragma once
// Training-time domain randomization of the radar the network sees (never at inference):
//   artefacts   photometric and artefact augmentation of a polar scan, drawn per sample: a
//               gain offset, range arcs (a strong return's azimuth sidelobes: a thin arc at its
//               range across neighbouring azimuths), thin radial range streaks, unmapped clutter
//               blobs, an occluded sector and a near-range ring;
//   sim_params  for simulated sequences, every sample's frame rendered with simulator
//               parameters drawn around the sequence's own (RandomizedSimRanges);
//   both        the two together (sim_params first, then artefacts).
// Every draw derives from the sample's key alone, so a resumed run sees the same inputs.
#include <cstdint>
#include <string>

#include "rall/core/radar/polar_scan.hpp"
#include "rall/sim/sim_params.hpp"

namespace rall::datasets {

enum class Augmentation { kNone, kArtefacts, kSimParams, kBoth };

std::string augmentation_name(Augmentation a);
// Throws std::invalid_argument naming the known choices.
Augmentation augmentation_from_name(const std::string& name);
inline bool uses_artefacts(Augmentation a) {
  return a == Augmentation::kArtefacts || a == Augmentation::kBoth;
}
inline bool uses_sim_params(Augmentation a) {
  return a == Augmentation::kSimParams || a == Augmentation::kBoth;
}

// The artefact ranges, intensities in 8-bit levels (Navtech levels are 20 log10 of amplitude
// counts, so one level is about 1 dB). Each artefact is drawn independently per sample.
struct ArtefactRanges {
  double gain_levels = 6.0;  // every non-zero bin + U(-g, g)
  int max_range_arcs = 5;    // U{0..n} arcs, at the scan's strongest returns
  double arc_halfwidth_min_deg = 2.0, arc_halfwidth_max_deg = 25.0;
  double arc_drop_min_levels = 10.0, arc_drop_max_levels = 25.0;  // below the return
  double streak_prob_max = 0.02;  // per azimuth, U(0, max) per sample
  double streak_min_levels = 40.0, streak_max_levels = 75.0;
  int max_clutter_blobs = 25;  // U{0..n} returns that no map holds
  double blob_min_levels = 60.0, blob_max_levels = 110.0;
  double blob_max_extent_m = 3.0;  // along range; 1-4 azimuths across
  double occlusion_prob = 0.3;     // one sector of U(5, 45) deg left with noise only
  double occlusion_level = 45.0;
  double ring_prob = 0.5;  // bins within U(1, 3) m at U(60, 100)
};

core::PolarScan augment_artefacts(const core::PolarScan& scan, uint64_t key,
                                  const ArtefactRanges& ranges = {});

// Multiplicative (x) or additive (+) spans around the sequence's tuned parameters, uniform per
// sample. They cover the realism gaps seen on the real scans: walls speckled into dots (facet
// spread down to 4 dB, incidence exponent down to 1), structure fading too soon (attenuation
// reference up to 2x), sidelobes and streaks (pedestal and streak levels).
struct RandomizedSimRanges {
  double beam_width_scale_min = 0.8, beam_width_scale_max = 1.3;  // x
  double facet_sigma_min_db = 4.0, facet_sigma_max_db = 15.0;     // absolute
  double incidence_exponent_min = 1.0, incidence_exponent_max = 4.0;
  double incidence_floor_min = 0.01, incidence_floor_max = 0.1;
  double attenuation_ref_scale_min = 0.7, attenuation_ref_scale_max = 2.0;  // x
  double structure_transmission_min = 0.05, structure_transmission_max = 0.3;
  double azimuth_sidelobe_db = 8.0;  // + U(-a, a)
  double sidelobe_halfwidth_min_deg = 3.0, sidelobe_halfwidth_max_deg = 15.0;
  double range_sidelobe_db = 5.0;                     // + U(-a, a)
  double streak_db_min = -10.0, streak_db_max = 3.0;  // + U(min, max)
  double gain_db = 3.0;                               // + U(-a, a)
  double noise_floor_db = 3.0;                        // + U(-a, a)
};

sim::RadarSimParams randomize_sim_params(const sim::RadarSimParams& base, uint64_t key,
                                         const RandomizedSimRanges& ranges = {});

}  // namespace rall::datasets
