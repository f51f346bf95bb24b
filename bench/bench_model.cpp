// The learned front end on the CPU: U-Net, similarity network and the whole measurement model
// F_{m,r,l,p} for one frame. Args: image size, candidates, threads. Peak RSS is reported as a
// counter (process-wide maximum so far: run one benchmark per process for a clean figure).
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <torch/torch.h>

#include "network_flops.hpp"
#include "rall/core/nn/inference_net.hpp"
#include "rall/core/nn/onednn_unet.hpp"

namespace {

using namespace rall::core;

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

void BM_UNet(benchmark::State& state) {
  const int64_t size = state.range(0);
  torch::set_num_threads(static_cast<int>(state.range(1)));
  torch::NoGradGuard no_grad;
  nn::UNet unet;
  unet->eval();
  const torch::Tensor input = torch::rand({1, 1, size, size});
  for (auto _ : state) benchmark::DoNotOptimize(unet(input).data_ptr());
  state.SetItemsProcessed(state.iterations() * size * size);
  rall::bench::set_gflop_rate(state, rall::bench::unet_flop(size));
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_UNet)
    ->ArgsProduct({{128, 256, 512}, {1, 2}})
    ->ArgNames({"H", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(0.5)
    ->UseRealTime();

// BM_UNetKernel/H/threads/<dtype>/<kernel>: one U-Net as nn::InferenceNet runs it, through
// LibTorch (strided max pool) and through oneDNN's primitives directly (nn/onednn_unet.hpp),
// fp32 and bf16, side by side in one run.
void unet_kernel(benchmark::State& state, int64_t size, int threads, torch::Dtype dtype,
                 ConvKernel kernel) {
  torch::set_num_threads(threads);
  torch::NoGradGuard no_grad;
  nn::UNet unet;
  unet->eval();
  unet->to(dtype);
  unet->strided_max_pool = true;
  if (kernel == ConvKernel::kOneDnn)
    unet->onednn = std::make_shared<nn::OneDnnUNet>(*unet, size, size, dtype);
  const torch::Tensor input = torch::rand({1, 1, size, size}).to(dtype);
  for (auto _ : state) benchmark::DoNotOptimize(unet(input).data_ptr());
  state.SetItemsProcessed(state.iterations() * size * size);
  rall::bench::set_gflop_rate(state, rall::bench::unet_flop(size));
  state.counters["peak_rss_mb"] = peak_rss_mb();
}

const bool unet_kernels_registered = [] {
  for (int64_t size : {128, 256, 512})
    for (int threads : {1, 2})
      for (const auto& [dtype, dtype_name] :
           {std::make_pair(torch::kFloat32, "fp32"), std::make_pair(torch::kBFloat16, "bf16")})
        for (ConvKernel kernel : {ConvKernel::kLibTorch, ConvKernel::kOneDnn}) {
          const std::string name = "BM_UNetKernel/H:" + std::to_string(size) +
                                   "/threads:" + std::to_string(threads) + "/" + dtype_name + "/" +
                                   conv_kernel_name(kernel);
          benchmark::RegisterBenchmark(name.c_str(), unet_kernel, size, threads, dtype, kernel)
              ->Unit(benchmark::kMillisecond)
              ->MinWarmUpTime(0.5)
              ->UseRealTime();
        }
  return true;
}();

void BM_PatchNet(benchmark::State& state) {
  const int64_t size = state.range(0), n = state.range(1);
  torch::set_num_threads(static_cast<int>(state.range(2)));
  torch::NoGradGuard no_grad;
  nn::PatchNet net(n, size / 32);
  net->eval();
  const torch::Tensor difference = torch::randn({1, n, size, size});
  for (auto _ : state) benchmark::DoNotOptimize(net(difference).data_ptr());
  state.SetItemsProcessed(state.iterations() * n * size * size);
  rall::bench::set_gflop_rate(state, rall::bench::patch_net_flop((size / 32) * (size / 32), n));
  state.counters["peak_rss_mb"] = peak_rss_mb();
}
BENCHMARK(BM_PatchNet)
    ->ArgsProduct({{256, 512}, {27, 125, 343}, {2}})
    ->ArgNames({"H", "n", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->MinWarmUpTime(1.0)
    ->UseRealTime();

enum class Path {
  kReference,
  kFp32,
  kFp32Concurrent,
  kBf16,
  kBf16Concurrent,
  kFp32OneDnn,
  kBf16OneDnn,
  kBf16OneDnnConcurrent,
  kFp32OneDnnInt8,
  kBf16OneDnnInt8,
  kDefault
};

InferenceOptions options_of(Path path) {
  switch (path) {
    case Path::kFp32Concurrent:
      return {Precision::kFp32, true};
    case Path::kBf16:
      return {Precision::kBf16, false};
    case Path::kBf16Concurrent:
      return {Precision::kBf16, true};
    case Path::kFp32OneDnn:
      return {Precision::kFp32, false, ConvKernel::kOneDnn};
    case Path::kBf16OneDnn:
      return {Precision::kBf16, false, ConvKernel::kOneDnn};
    case Path::kBf16OneDnnConcurrent:
      return {Precision::kBf16, true, ConvKernel::kOneDnn};
    case Path::kFp32OneDnnInt8:
      return {Precision::kFp32, false, ConvKernel::kOneDnnInt8};
    case Path::kBf16OneDnnInt8:
      return {Precision::kBf16, false, ConvKernel::kOneDnnInt8};
    case Path::kDefault:
      return default_inference_options();
    default:
      return {};
  }
}

// One frame of F_{m,r,l,p}: kReference is RallNetImpl::forward, fp32, one branch after the
// other (the path every speed-up is a ratio against); the others run nn::InferenceNet.
void measurement_model(benchmark::State& state, const std::string& preset, Path path) {
  ModelConfig config = preset_config(preset);
  torch::set_num_threads(static_cast<int>(state.range(0)));
  torch::NoGradGuard no_grad;
  nn::RallNet net(config);
  net->eval();
  const int64_t s = config.image_px;
  const torch::Tensor scan = torch::rand({1, 1, s, s});
  const torch::Tensor map = (torch::rand({1, 1, s, s}) > 0.9).to(torch::kFloat32);
  if (path == Path::kReference) {
    for (auto _ : state) benchmark::DoNotOptimize(net->forward(scan, map).mean.data_ptr());
  } else {
    nn::InferenceNet inference(net, options_of(path));
    for (auto _ : state) benchmark::DoNotOptimize(inference.forward(scan, map).mean.data_ptr());
  }
  state.SetItemsProcessed(state.iterations());  // frames
  rall::bench::set_gflop_rate(state, rall::bench::measurement_model_flop(config));
  state.counters["peak_rss_mb"] = peak_rss_mb();
}

// Warm-up first: oneDNN builds its kernels on the first call of each shape.
#define RALL_MEASUREMENT_BENCH(name, preset, path, warmup) \
  BENCHMARK_CAPTURE(measurement_model, name, preset, path) \
      ->Name("BM_MeasurementModel" name)                   \
      ->Arg(1)                                             \
      ->Arg(2)                                             \
      ->ArgName("threads")                                 \
      ->Unit(benchmark::kMillisecond)                      \
      ->MinWarmUpTime(warmup)                              \
      ->UseRealTime()

RALL_MEASUREMENT_BENCH("_Reference/quick", "quick", Path::kReference, 2.0);
RALL_MEASUREMENT_BENCH("/quick", "quick", Path::kDefault, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/fp32", "quick", Path::kFp32, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/fp32_concurrent", "quick", Path::kFp32Concurrent, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/bf16", "quick", Path::kBf16, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/bf16_concurrent", "quick", Path::kBf16Concurrent, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/fp32_onednn", "quick", Path::kFp32OneDnn, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/bf16_onednn", "quick", Path::kBf16OneDnn, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/bf16_onednn_concurrent", "quick", Path::kBf16OneDnnConcurrent,
                       2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/fp32_onednn_int8", "quick", Path::kFp32OneDnnInt8, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/quick/bf16_onednn_int8", "quick", Path::kBf16OneDnnInt8, 2.0);
RALL_MEASUREMENT_BENCH("_Lever/paper/bf16_onednn", "paper", Path::kBf16OneDnn, 1.0);
RALL_MEASUREMENT_BENCH("_Lever/paper/bf16_onednn_int8", "paper", Path::kBf16OneDnnInt8, 1.0);
RALL_MEASUREMENT_BENCH("_Reference/paper", "paper", Path::kReference, 1.0);
RALL_MEASUREMENT_BENCH("/paper", "paper", Path::kDefault, 1.0);

}  // namespace
