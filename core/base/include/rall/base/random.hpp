#pragma once
// The project's one random generator (xoshiro256** seeded by splitmix64) with its own uniform,
// normal and exponential draws, and the one Box-Muller transform every normal draw goes through.
// std::*_distribution is implementation-defined, so a simulated frame or a training sample made
// with it could change bytes between standard libraries.
#include <cmath>
#include <cstdint>
#include <utility>

namespace rall::base {

inline uint64_t splitmix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// One stream per (seed, purpose, index): frames and world edits draw from their own streams,
// so frame i is the same whichever frames were rendered before it.
inline uint64_t stream_seed(uint64_t seed, uint64_t purpose, uint64_t index) {
  uint64_t s = seed;
  uint64_t h = splitmix64(s) ^ (purpose * 0xD1B54A32D192ED03ULL);
  h = splitmix64(h) ^ (index * 0x8CB92BA72F3D8DD7ULL);
  return splitmix64(h);
}

// Box-Muller: two uniforms, u1 in (0, 1] and u2 in [0, 1), to two independent standard normals
// (r cos, r sin) with r = sqrt(-2 ln u1). Callers that use one value take `first`.
inline std::pair<double, double> box_muller(double u1, double u2) {
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double angle = 6.283185307179586 * u2;
  return {r * std::cos(angle), r * std::sin(angle)};
}

class Random {
 public:
  explicit Random(uint64_t seed) {
    for (uint64_t& s : state_) s = splitmix64(seed);
  }
  uint64_t next() {
    const uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  // [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    return box_muller(u1, uniform()).first;
  }
  // Exponential with mean 1.
  double exponential() { return -std::log(1.0 - uniform()); }
  // Poisson by counting exponential gaps (fine for the small means the simulator uses).
  int poisson(double mean) {
    int k = 0;
    for (double t = exponential(); t < mean; t += exponential()) ++k;
    return k;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t state_[4];
};

}  // namespace rall::base
