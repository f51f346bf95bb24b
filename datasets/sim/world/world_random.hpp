#pragma once
// The world generator's random numbers: the project's generator (rall/base/random.hpp) per named
// stream, with the uniform, normal and Poisson draws the generator uses, so a seed gives the same
// world on every standard library.
#include <cmath>
#include <cstdint>

#include "rall/base/random.hpp"

namespace rall::sim::world {

using rall::base::splitmix64;

// A stateless hash of up to three integers and a seed to [0, 1): value noise, per-cell draws.
inline double hash_unit(std::uint64_t seed, std::int64_t a, std::int64_t b = 0,
                        std::int64_t c = 0) {
  std::uint64_t s = seed ^ (static_cast<std::uint64_t>(a) * 0xD6E8FEB86659FD93ull);
  s = splitmix64(s) ^ (static_cast<std::uint64_t>(b) * 0xA0761D6478BD642Full);
  s = splitmix64(s) ^ (static_cast<std::uint64_t>(c) * 0xE7037ED1A0B428DBull);
  return static_cast<double>(splitmix64(s) >> 11) * 0x1.0p-53;
}

enum class Stream : std::uint64_t {
  kStreets = 1,
  kBuildings,
  kFacades,
  kVegetation,
  kCars,
  kPoles,
  kClutter,
  kRoute,
  kSpeed,
  kOdometry,
};

class Rng {
 public:
  // The simulator's generator (the same xoshiro256** seeded by splitmix64), on its own stream.
  Rng(std::uint64_t seed, Stream stream)
      : core_(seed ^ (static_cast<std::uint64_t>(stream) * 0x9E3779B97F4A7C15ull)) {}

  std::uint64_t next() { return core_.next(); }

  double unit() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  bool chance(double p) { return unit() < p; }
  // An integer in [0, n), n > 0 (the modulo bias is below 2^-40 for any n we use).
  int below(int n) { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }
  // Standard normal by Box-Muller (both values used).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u1 = unit();
    while (u1 <= 0.0) u1 = unit();
    const auto [first, second] = base::box_muller(u1, unit());
    spare_ = second;
    has_spare_ = true;
    return first;
  }
  // A Poisson count with mean `mean` (Knuth for small means, a rounded normal above 30).
  int poisson(double mean) {
    if (mean <= 0.0) return 0;
    if (mean > 30.0) {
      const double v = std::round(mean + std::sqrt(mean) * normal());
      return v < 0.0 ? 0 : static_cast<int>(v);
    }
    const double limit = std::exp(-mean);
    int k = 0;
    double p = unit();
    while (p > limit) {
      ++k;
      p *= unit();
    }
    return k;
  }

 private:
  base::Random core_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rall::sim::world
