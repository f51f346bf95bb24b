#pragma once
// Multiply-add work of the networks, counted by hand from their layer tables (the appendix's
// and core/src/nn/): 2 FLOP per multiply-add, convolutions only (norms, pools, activations are
// memory traffic). Used for achieved GFLOP/s against the roofline benchmarks.
#include <benchmark/benchmark.h>

#include <cstdint>

#include "rall/core/model_config.hpp"

namespace rall::bench {

// One 3x3 / kxk convolution from `in` to `out` channels producing an h x w map.
inline double conv_flop(int64_t in, int64_t out, int64_t k, int64_t h, int64_t w) {
  return 2.0 * static_cast<double>(in * out * k * k * h * w);
}

// The U-Net of core/src/nn/unet.cpp on an s x s single-channel image.
inline double unet_flop(int64_t s) {
  struct Level {
    int64_t in, mid, out, div;
  };
  const Level levels[] = {{1, 8, 8, 1},    {8, 16, 16, 2},   {16, 32, 32, 4},
                          {32, 64, 64, 8}, {64, 64, 64, 16}, {128, 64, 32, 8},
                          {64, 32, 16, 4}, {32, 16, 8, 2},   {16, 8, 8, 1}};
  double flop = 0;
  for (const Level& l : levels) {
    const int64_t r = s / l.div;
    flop += conv_flop(l.in, l.mid, 3, r, r) + conv_flop(l.mid, l.out, 3, r, r);
  }
  return flop;
}

// The patch network on `patches` 32 x 32 patches of n candidates: three 4x4 stride-2 n-to-n
// convolutions (16, 8, 4 px out) and a 4x4 valid one (1 px).
inline double patch_net_flop(int64_t patches, int64_t n) {
  const double per_patch = conv_flop(n, n, 4, 16, 16) + conv_flop(n, n, 4, 8, 8) +
                           conv_flop(n, n, 4, 4, 4) + conv_flop(n, n, 4, 1, 1);
  return per_patch * static_cast<double>(patches);
}

// F_{m,r,l,p} for one frame: three U-Nets (mask, radar, lidar), the 1x1 mask head and two
// 3x3 feature heads, and the patch network.
inline double measurement_model_flop(const core::ModelConfig& c) {
  const int64_t s = c.image_px;
  const double heads = conv_flop(8, 1, 1, s, s) + 2 * conv_flop(8, 1, 3, s, s);
  return 3 * unet_flop(s) + heads + patch_net_flop(c.patch_grid * c.patch_grid, c.candidates());
}

// The counter `gflop_per_s` of the network and roofline benchmarks: achieved GFLOP/s.
inline void set_gflop_rate(benchmark::State& state, double flop_per_iteration) {
  state.counters["gflop_per_s"] =
      benchmark::Counter(flop_per_iteration * 1e-9 * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}

}  // namespace rall::bench
