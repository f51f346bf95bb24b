#pragma once
// The model's input transform of a polar scan (core::ScanFilterConfig), applied the same way to
// real and simulated radar, in training and at inference.
#include "rall/core/model_config.hpp"
#include "rall/core/radar/polar_scan.hpp"

namespace rall::datasets {

// k_strongest: per azimuth, the `k` strongest bins whose centre lies beyond min_range_m and
// whose value is >= min_intensity keep their value; all other bins become 0 (ties keep the
// nearer bin). none: the scan unchanged. Metadata (azimuths, stamps) is kept.
// sample_spacing_m > 0: each kept bin is widened along range to that many metres (its value the
// maximum over the kept bins it overlaps), so that a cartesian image sampled at that spacing
// cannot step over a lone kept bin.
core::PolarScan apply_scan_filter(const core::PolarScan& scan, const core::ScanFilterConfig& filter,
                                  double sample_spacing_m = 0.0);

}  // namespace rall::datasets
