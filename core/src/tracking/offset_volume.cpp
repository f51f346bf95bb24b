#include "rall/core/tracking/offset_volume.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rall::core {
namespace {

// How far (in grid cells) an offset may round past the grid's edge and still count as on it.
constexpr double kGridEdgeTolerance = 1e-9;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

// Continuous grid index of value v on linspace(-range, range, steps); nullopt off the grid.
std::optional<double> grid_coordinate(double v, double range, int steps) {
  const double last = steps - 1;
  const double g = (v + range) / (2.0 * range) * last;
  if (!(g >= -kGridEdgeTolerance && g <= last + kGridEdgeTolerance)) return std::nullopt;
  return std::clamp(g, 0.0, last);
}

struct Cell {
  int lower;        // index of the lower neighbour, at most steps - 2
  double fraction;  // position between lower and lower + 1, in [0, 1]
};

Cell cell_of(double g, int steps) {
  const int lower = std::min(static_cast<int>(std::floor(g)), steps - 2);
  return {lower, g - lower};
}

}  // namespace

void validate(const OffsetVolume& volume) {
  const std::string where = "OffsetVolume";
  if (!is_finite(volume.at)) fail(where, "pose `at` is not finite");
  if (volume.steps < 2)
    fail(where, "steps must be at least 2, got " + std::to_string(volume.steps));
  if (!(std::isfinite(volume.range_m) && volume.range_m > 0.0)) fail(where, "range_m must be > 0");
  if (!(std::isfinite(volume.range_rad) && volume.range_rad > 0.0)) {
    fail(where, "range_rad must be > 0");
  }
  const size_t n = static_cast<size_t>(volume.steps);
  if (volume.probability.size() != n * n * n) {
    fail(where, "has " + std::to_string(volume.probability.size()) +
                    " probabilities, steps^3 = " + std::to_string(n * n * n));
  }
  for (const float p : volume.probability) {
    if (!(std::isfinite(p) && p >= 0.0f)) fail(where, "probability is negative or not finite");
  }
}

std::optional<double> interpolate(const OffsetVolume& volume, const Pose2& offset) {
  const int n = volume.steps;
  const auto gx = grid_coordinate(offset.x, volume.range_m, n);
  const auto gy = grid_coordinate(offset.y, volume.range_m, n);
  const auto gt = grid_coordinate(offset.theta, volume.range_rad, n);
  if (!gx || !gy || !gt) return std::nullopt;
  const Cell cx = cell_of(*gx, n);
  const Cell cy = cell_of(*gy, n);
  const Cell ct = cell_of(*gt, n);
  double value = 0.0;
  for (int i = 0; i < 2; ++i) {
    const double wx = i ? cx.fraction : 1.0 - cx.fraction;
    for (int j = 0; j < 2; ++j) {
      const double wy = j ? cy.fraction : 1.0 - cy.fraction;
      for (int k = 0; k < 2; ++k) {
        const double wt = k ? ct.fraction : 1.0 - ct.fraction;
        const size_t index =
            (static_cast<size_t>(cx.lower + i) * n + (cy.lower + j)) * n + (ct.lower + k);
        value += wx * wy * wt * volume.probability[index];
      }
    }
  }
  return value;
}

}  // namespace rall::core
