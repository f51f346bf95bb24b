// The cost volume's difference tensor D = E_r - warp(E_l), forward only, N = 1, nearest
// sampling (the release's). Args: H (= W), n candidates (3³, 5³, 7³ over ±6 m / ±6°), threads.
// The image always spans 128 m like the release's 512 px at 0.25 m/px: res = 128 m / H, so
// the 2 m (and 3 m, 4 m) grid steps are whole pixels at every size. Bytes = D written. The
// reference's sampling grid is cached, as in a tracking loop.
//
// bench_main keeps freed memory in the heap (rall/core/allocator_tuning.hpp): with glibc's
// defaults every block over 32 MB is unmapped on free, and the next call's first touch of D
// costs ~5 ms per MB in page faults, about 100x the writes themselves, in both paths.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "rall/core/nn/cost_volume.hpp"

namespace {

using rall::core::Sampling;
namespace cvol = rall::core::nn;

void run_difference(benchmark::State& state, bool fast) {
  const int64_t size = state.range(0);
  const int steps = static_cast<int>(std::lround(std::cbrt(static_cast<double>(state.range(1)))));
  torch::set_num_threads(static_cast<int>(state.range(2)));
  const cvol::OffsetGrid grid = cvol::make_offset_grid(6.0, 6.0 * M_PI / 180.0, steps);
  const double res = 128.0 / static_cast<double>(size);
  torch::manual_seed(0);
  const torch::Tensor scan = torch::rand({1, 1, size, size});
  const torch::Tensor map = torch::rand({1, 1, size, size});
  torch::NoGradGuard no_grad;
  benchmark::DoNotOptimize(cvol::difference(scan, map, grid, res, Sampling::kNearest, fast));
  for (auto _ : state) {
    torch::Tensor d = cvol::difference(scan, map, grid, res, Sampling::kNearest, fast);
    benchmark::DoNotOptimize(d.data_ptr());
  }
  state.SetBytesProcessed(state.iterations() * grid.size() * size * size *
                          static_cast<int64_t>(sizeof(float)));
}

void BM_CostVolume_Reference(benchmark::State& state) {
  run_difference(state, false);
}
void BM_CostVolume_Fast(benchmark::State& state) {
  run_difference(state, true);
}

void cost_volume_args(benchmark::internal::Benchmark* b) {
  for (int64_t threads : {2, 1}) {
    for (int64_t size : {128, 256, 512}) {
      for (int64_t n : {27, 125, 343}) b->Args({size, n, threads});
    }
  }
  // With --benchmark_repetitions, the minimum is the figure least disturbed by other load.
  b->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->ComputeStatistics("min", [](const std::vector<double>& v) {
        return *std::min_element(v.begin(), v.end());
      });
}
BENCHMARK(BM_CostVolume_Reference)->Apply(cost_volume_args);
BENCHMARK(BM_CostVolume_Fast)->Apply(cost_volume_args);

}  // namespace
