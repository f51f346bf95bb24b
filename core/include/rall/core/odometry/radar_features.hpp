#pragma once
// Salient points of one polar radar sweep: per azimuth the strongest range peaks above a noise
// threshold, in the body frame (x forward, y left), optionally thinned on a grid.
#include <vector>

#include <Eigen/Core>

#include "rall/core/radar/polar_scan.hpp"

namespace rall::core {

struct RadarFeatureParams {
  // At most this many peaks per azimuth, strongest first.
  int max_points_per_azimuth = 10;
  // A bin is a candidate when its intensity is >= max(min_intensity, mean + noise_sigmas * std)
  // of its azimuth's bins within [min_range_m, max_range_m] (the azimuth's noise estimate).
  int min_intensity = 50;
  double noise_sigmas = 3.0;
  // Peaks closer than this along the same azimuth to a stronger kept peak are dropped.
  double nms_radius_m = 0.5;
  // The near range holds the vehicle's own returns and multipath; the far range is sparse.
  double min_range_m = 5.0;
  double max_range_m = 60.0;
  // > 0: one point per grid cell of this side (the centroid of its points). 0: no thinning.
  double grid_size_m = 0.5;
};

// Throws std::invalid_argument naming the field.
void validate(const RadarFeatureParams& params);

struct RadarFeatures {
  std::vector<Eigen::Vector2d> points;  // body frame [m]
  std::vector<float> sweep_fraction;    // per point: (row + 0.5) / rows, time within the sweep
  int peaks = 0;                        // peaks kept before the grid thinning
};

// Throws std::invalid_argument when the sweep is not CV_8UC1 or the azimuths do not match it.
RadarFeatures extract_radar_features(const PolarScan& sweep, const RadarFeatureParams& params = {});

}  // namespace rall::core
