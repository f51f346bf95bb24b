#pragma once
// The world generator's own random numbers: xoshiro256** seeded by splitmix64, with uniform and
// normal draws written out here, so a seed gives the same world on every standard library.
#include <cmath>
#include <cstdint>

namespace rall::datasets::world {

inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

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
  Rng(std::uint64_t seed, Stream stream) {
    std::uint64_t sm = seed ^ (static_cast<std::uint64_t>(stream) * 0x9E3779B97F4A7C15ull);
    for (auto& word : s_) word = splitmix64(sm);
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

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
    const double u2 = unit();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * M_PI * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * M_PI * u2);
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
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace rall::datasets::world
