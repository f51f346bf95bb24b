#pragma once
// The offset distribution as a grid: what the measurement models return besides its moments,
// and what the particle filter weighs its particles by.
#include <optional>
#include <vector>

#include "rall/core/pose2.hpp"

namespace rall::core {

// The measurement model's output on one frame: probabilities over a regular grid of offsets d
// (dx, dy in metres, dtheta in rad; each axis linspace(-range, +range, steps)), computed at
// the pose `at` (the filter's reference pose). Index [ix][iy][it] flattened as
// (ix * steps + iy) * steps + it. Probabilities need not sum to 1: only ratios matter.
struct OffsetVolume {
  Pose2 at;
  std::vector<float> probability;
  int steps = 0;  // same count per axis, at least 2
  double range_m = 0.0;
  double range_rad = 0.0;
};

// Throws std::invalid_argument if the size is not steps^3, steps < 2, a range is not positive
// and finite, `at` is not finite, or a probability is negative or not finite.
void validate(const OffsetVolume& volume);

// Trilinear interpolation of the (unnormalised) volume at offset d; nullopt outside the grid.
// Does not validate the volume.
std::optional<double> interpolate(const OffsetVolume& volume, const Pose2& offset);

}  // namespace rall::core
