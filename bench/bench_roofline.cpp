// The roofline of this CPU as LibTorch reaches it: dense GEMM and a compute-bound convolution in
// fp32 and bf16 (oneDNN; AMX or AVX512_BF16 where present), in GFLOP/s. The networks'
// benchmarks (bench_model.cpp) report their achieved GFLOP/s with the same counter, so the
// distance of each kernel from the machine's limit is a ratio within one run.
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "network_flops.hpp"

namespace {

torch::Dtype dtype_of(int64_t code) {
  return code == 16 ? torch::kBFloat16 : torch::kFloat32;
}

void BM_Roofline_Gemm(benchmark::State& state) {
  const int64_t n = state.range(0);
  torch::set_num_threads(static_cast<int>(state.range(2)));
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::rand({n, n}).to(dtype_of(state.range(1)));
  const torch::Tensor b = torch::rand({n, n}).to(dtype_of(state.range(1)));
  for (auto _ : state) benchmark::DoNotOptimize(torch::mm(a, b).data_ptr());
  rall::bench::set_gflop_rate(state, 2.0 * static_cast<double>(n * n * n));
}
BENCHMARK(BM_Roofline_Gemm)
    ->ArgsProduct({{1024, 2048}, {32, 16}, {1, 2}})
    ->ArgNames({"n", "bits", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.5)
    ->UseRealTime();

// 3x3, c -> c channels on an h x h map: with c = 128 the arithmetic intensity is far above the
// memory bound, so this is the convolution peak; c = 8 is the U-Net's outer level.
void BM_Roofline_Conv(benchmark::State& state) {
  const int64_t c = state.range(0), h = state.range(1);
  torch::set_num_threads(static_cast<int>(state.range(3)));
  torch::NoGradGuard no_grad;
  torch::nn::Conv2d conv(torch::nn::Conv2dOptions(c, c, 3).padding(1));
  conv->to(dtype_of(state.range(2)));
  const torch::Tensor x = torch::rand({1, c, h, h}).to(dtype_of(state.range(2)));
  for (auto _ : state) benchmark::DoNotOptimize(conv(x).data_ptr());
  rall::bench::set_gflop_rate(state, rall::bench::conv_flop(c, c, 3, h, h));
}
BENCHMARK(BM_Roofline_Conv)
    ->ArgsProduct({{128}, {64}, {32, 16}, {1, 2}})
    ->ArgsProduct({{8}, {256}, {32, 16}, {2}})
    ->ArgNames({"c", "h", "bits", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.5)
    ->UseRealTime();

}  // namespace
