// BM_ConvLayer/<preset>/<layer>/<dtype>/threads:<t>/<kernel>: every convolution shape of the
// quick and paper measurement models (conv_layer_shapes.hpp), each kernel under test beside
// `libtorch` (the layer as core/src/nn runs it: the kept reference). Counters: gflop_per_s,
// roofline_fraction (against a 128-channel 3x3 convolution at 64 px of the same dtype and
// thread count, measured once in this process), bytes_per_second (compulsory traffic), and
// uses_per_frame. scripts/bench_table.py --conv-layers RECORD renders the suite.
// To add a kernel: a ConvKernel value, its name, and a case in make_layer() (onednn_conv_layer
// is one).
#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include "conv_layer_shapes.hpp"
#include "rall/core/nn/onednn_int8_patch.hpp"
#include "rall/core/nn/patch_net.hpp"
#include "onednn_conv_layer.hpp"

namespace {

using rall::bench::ConvLayerShape;
using rall::bench::Layout;
using rall::bench::PostOp;

enum class ConvKernel {
  kLibTorch,              // torch conv2d + the network's post-ops, in the network's layout
  kLibTorchChannelsLast,  // the same ops on NHWC tensors (oneDNN's preferred layout)
  kOneDnn,                // oneDNN's primitives, blocked layout, post-ops fused (onednn_conv_layer)
  kOneDnnInt8,            // the patch network's first layer as nn::OneDnnInt8PatchLayer runs it:
                          // s8 gather from the difference tensor included, output at the dtype
};

const char* kernel_name(ConvKernel kernel) {
  switch (kernel) {
    case ConvKernel::kLibTorch:
      return "libtorch";
    case ConvKernel::kLibTorchChannelsLast:
      return "libtorch_channels_last";
    case ConvKernel::kOneDnn:
      return "onednn";
    case ConvKernel::kOneDnnInt8:
      return "onednn_int8";
  }
  return "?";
}

using LayerFn = std::function<torch::Tensor(const torch::Tensor&)>;

torch::Tensor post_op(const torch::Tensor& y, PostOp post, const torch::Tensor& bn_scale,
                      const torch::Tensor& bn_shift) {
  switch (post) {
    case PostOp::kInstanceNormRelu:
      return torch::relu(torch::instance_norm(y, {}, {}, {}, {}, true, 0.1, 1e-5, false));
    case PostOp::kBatchNormRelu:
      return torch::relu(torch::batch_norm(y, bn_scale, bn_shift, torch::zeros_like(bn_scale),
                                           torch::ones_like(bn_scale), false, 0.1, 1e-5, false));
    case PostOp::kSigmoid:
      return torch::sigmoid(y);
  }
  return y;
}

torch::MemoryFormat format_of(const ConvLayerShape& shape, ConvKernel kernel) {
  const bool nhwc =
      kernel == ConvKernel::kLibTorchChannelsLast || shape.layout == Layout::kChannelsLast;
  return nhwc ? torch::MemoryFormat::ChannelsLast : torch::MemoryFormat::Contiguous;
}

// The layer's function with its (random) weights bound, for `kernel` at `dtype`.
LayerFn make_layer(const ConvLayerShape& shape, ConvKernel kernel, torch::Dtype dtype) {
  if (kernel == ConvKernel::kOneDnn) {
    std::function<torch::Tensor()> run = rall::bench::make_onednn_layer(shape, dtype);
    return [run](const torch::Tensor&) { return run(); };
  }
  if (kernel == ConvKernel::kOneDnnInt8) {
    const int64_t grid = std::lround(std::sqrt(static_cast<double>(shape.batch)));
    rall::core::nn::PatchNet net(shape.in, grid);
    net->eval();
    auto layer = std::make_shared<rall::core::nn::OneDnnInt8PatchLayer>(*net, shape.batch, dtype);
    const torch::Tensor d = torch::randn({1, shape.in, grid * shape.height, grid * shape.height});
    const float bound = d.abs().max().item<float>();
    return [layer, d, bound](const torch::Tensor&) { return layer->forward(d, bound); };
  }
  const torch::MemoryFormat format = format_of(shape, kernel);
  const auto options = torch::TensorOptions().dtype(dtype);
  const torch::Tensor weight =
      (torch::randn({shape.out, shape.in, shape.kernel, shape.kernel}) * 0.1)
          .to(dtype)
          .contiguous(format);
  const torch::Tensor bias = torch::randn({shape.out}, options);
  const torch::Tensor scale = torch::rand({shape.out}, options) + 0.5;
  const torch::Tensor shift = torch::randn({shape.out}, options);
  return [=](const torch::Tensor& x) {
    return post_op(torch::conv2d(x, weight, bias, shape.stride, shape.padding), shape.post, scale,
                   shift);
  };
}

// GFLOP/s of a compute-bound 3x3 convolution (128 -> 128 channels, 64 px) at this dtype and
// thread count, the faster of NCHW and NHWC: the denominator of roofline_fraction, measured
// once per process.
double roofline_gflops(torch::Dtype dtype, int threads) {
  static std::map<std::pair<int, int>, double> measured;
  const auto key = std::make_pair(static_cast<int>(dtype), threads);
  if (const auto it = measured.find(key); it != measured.end()) return it->second;
  torch::set_num_threads(threads);
  const double flop = 2.0 * 128 * 128 * 9 * 64 * 64;
  double best = 0;
  for (const auto format : {torch::MemoryFormat::Contiguous, torch::MemoryFormat::ChannelsLast}) {
    const torch::Tensor x = torch::rand({1, 128, 64, 64}).to(dtype).contiguous(format);
    const torch::Tensor w = (torch::randn({128, 128, 3, 3}) * 0.05).to(dtype).contiguous(format);
    for (int i = 0; i < 5; ++i) torch::conv2d(x, w, {}, 1, 1);  // oneDNN builds its kernel
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    int runs = 0;
    double seconds = 0;
    while (seconds < 0.5 || runs < 5) {
      benchmark::DoNotOptimize(torch::conv2d(x, w, {}, 1, 1).data_ptr());
      ++runs;
      seconds = std::chrono::duration<double>(clock::now() - start).count();
    }
    best = std::max(best, flop * runs / seconds * 1e-9);
  }
  return measured[key] = best;
}

void conv_layer(benchmark::State& state, ConvLayerShape shape, ConvKernel kernel,
                torch::Dtype dtype, int threads) {
  torch::NoGradGuard no_grad;
  const double roofline = roofline_gflops(dtype, threads);
  torch::set_num_threads(threads);
  const LayerFn layer = make_layer(shape, kernel, dtype);
  const torch::Tensor x = torch::rand({shape.batch, shape.in, shape.height, shape.height})
                              .to(dtype)
                              .contiguous(format_of(shape, kernel));
  for (auto _ : state) benchmark::DoNotOptimize(layer(x).data_ptr());
  const double iterations = static_cast<double>(state.iterations());
  const int element_bytes = dtype == torch::kBFloat16 ? 2 : 4;
  state.counters["gflop_per_s"] =
      benchmark::Counter(shape.flop() * 1e-9 * iterations, benchmark::Counter::kIsRate);
  state.counters["roofline_fraction"] =
      benchmark::Counter(shape.flop() * 1e-9 * iterations / roofline, benchmark::Counter::kIsRate);
  state.counters["roofline_gflop_per_s"] = roofline;
  state.counters["uses_per_frame"] = shape.uses_per_frame;
  state.SetBytesProcessed(static_cast<int64_t>(shape.bytes(element_bytes) * iterations));
}

// Channels-last is a candidate only where the network holds NCHW (the U-Nets and heads).
// The int8 kernel exists for the patch network's first layer only.
bool applies(const ConvLayerShape& shape, ConvKernel kernel) {
  if (kernel == ConvKernel::kOneDnnInt8) return shape.name == "patch_net.down_1";
  return kernel != ConvKernel::kLibTorchChannelsLast || shape.layout == Layout::kContiguous;
}

const bool registered = [] {
  for (const char* preset : {"quick", "paper"}) {
    for (const ConvLayerShape& shape :
         rall::bench::conv_layer_shapes(rall::core::preset_config(preset))) {
      for (const auto& [dtype, dtype_name] :
           {std::make_pair(torch::kFloat32, "fp32"), std::make_pair(torch::kBFloat16, "bf16")}) {
        for (int threads : {1, 2}) {
          for (ConvKernel kernel :
               {ConvKernel::kLibTorch, ConvKernel::kLibTorchChannelsLast, ConvKernel::kOneDnn,
                ConvKernel::kOneDnnInt8}) {
            if (!applies(shape, kernel)) continue;
            const std::string name = std::string("BM_ConvLayer/") + preset + "/" + shape.name +
                                     "/" + dtype_name + "/threads:" + std::to_string(threads) +
                                     "/" + kernel_name(kernel);
            benchmark::RegisterBenchmark(name.c_str(), conv_layer, shape, kernel, dtype, threads)
                ->Unit(benchmark::kMillisecond)
                ->MinWarmUpTime(0.2)
                ->MinTime(0.3)
                ->UseRealTime();
          }
        }
      }
    }
  }
  return true;
}();

}  // namespace
