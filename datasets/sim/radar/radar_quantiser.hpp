#pragma once
// The radar's 8-bit output levels: round(20 log10(floor(counts)) - 0.25) clipped to
// [0, saturation], 0 below one count (datasets/sim_params.hpp, saturation_level).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rall::sim::detail {

inline double quantised_level(double n) {  // n = floor(counts) >= 1
  return std::round(20.0 * std::log10(n) - 0.25);
}

// round(20 log10(floor(counts)) - 0.25) clipped to [0, saturation] (0 below one count), by
// looking up floor(counts) among the counts where each level starts: the level is monotone in
// the counts, and each start is found with the formula itself, so the bytes are the formula's.
class Quantiser {
 public:
  explicit Quantiser(int saturation) {
    for (int level = 1; level <= saturation; ++level) {
      double n = std::max(1.0, std::ceil(std::pow(10.0, (level - 0.25) / 20.0)) - 2.0);
      while (quantised_level(n) < level) n += 1.0;
      while (n > 1.0 && quantised_level(n - 1.0) >= level) n -= 1.0;
      starts_.push_back(n);
    }
    // Most bins hold few counts (noise and clutter): their levels come from a table filled by
    // the same search, so the bytes are unchanged and the search runs only for strong returns.
    small_.resize(kTableCounts);
    for (std::size_t n = 1; n < kTableCounts; ++n) small_[n] = search(static_cast<double>(n));
  }
  uint8_t operator()(double counts) const {
    if (counts < 1.0) return 0;
    // Truncation is floor for positive counts, without the libm call floor is on plain x86-64.
    if (counts < static_cast<double>(kTableCounts)) return small_[static_cast<std::size_t>(counts)];
    return search(std::floor(counts));
  }

 private:
  static constexpr std::size_t kTableCounts = 1 << 16;
  uint8_t search(double n) const {
    return static_cast<uint8_t>(std::upper_bound(starts_.begin(), starts_.end(), n) -
                                starts_.begin());
  }
  std::vector<double> starts_;  // starts_[L - 1]: the fewest counts quantised to level L
  std::vector<uint8_t> small_;  // small_[n]: the level of n counts, n < kTableCounts
};

}  // namespace rall::sim::detail
