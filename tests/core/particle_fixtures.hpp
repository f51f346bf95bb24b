#pragma once
// Offset volumes of known shape and covariance shorthands for the particle filter tests.
#include <functional>

#include <Eigen/Core>

#include "rall/core/filter/particle_filter.hpp"
#include "rall/core/pose2.hpp"

namespace rall::core::test {

using OffsetFunction = std::function<double(const Pose2&)>;

inline double node(int i, int steps, double range) {
  return -range + 2.0 * range * i / (steps - 1);
}

// A volume at `at` whose value at each grid offset d is f(d).
inline OffsetVolume make_volume(const Pose2& at, int steps, double range_m, double range_rad,
                                const OffsetFunction& f) {
  OffsetVolume v;
  v.at = at;
  v.steps = steps;
  v.range_m = range_m;
  v.range_rad = range_rad;
  for (int ix = 0; ix < steps; ++ix) {
    for (int iy = 0; iy < steps; ++iy) {
      for (int it = 0; it < steps; ++it) {
        const Pose2 d{node(ix, steps, range_m), node(iy, steps, range_m),
                      node(it, steps, range_rad)};
        v.probability.push_back(static_cast<float>(f(d)));
      }
    }
  }
  return v;
}

inline OffsetVolume uniform_volume(const Pose2& at) {
  return make_volume(at, 5, 4.0, 0.1, [](const Pose2&) { return 1.0; });
}

inline Eigen::Matrix3d diagonal(double sx, double sy, double st) {
  return Eigen::Vector3d(sx * sx, sy * sy, st * st).asDiagonal();
}

}  // namespace rall::core::test
