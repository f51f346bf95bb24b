// The int8 patch layer (onednn_int8_patch.hpp) against the fp32 first layer of the patch network
// (conv + batch norm + ReLU through LibTorch, the kept reference): the s8 gather, the bound that
// keeps every value unclipped, the layer within int8's quantisation error at one and two
// threads, and the measurement model through ConvKernel::kOneDnnInt8 close to the reference.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "rall/core/nn/inference_net.hpp"
#include "rall/core/nn/onednn_int8_patch.hpp"
#include "rall/core/nn/patch_net.hpp"
#include "rall/core/nn/rall_net.hpp"
#include "tiny_model_config.hpp"

using namespace rall::core;
using namespace rall::core::nn;

namespace {

// A patch network with weights and batch-norm statistics away from their defaults.
PatchNet trained_like_patch_net(int64_t candidates, int64_t grid) {
  torch::manual_seed(11);
  PatchNet net(candidates, grid);
  torch::NoGradGuard no_grad;
  for (const auto& m : net->net->modules(false)) {
    if (auto* bn = m->as<torch::nn::BatchNorm2d>()) {
      bn->running_mean.uniform_(-0.2, 0.2);
      bn->running_var.uniform_(0.5, 2.0);
      bn->weight.uniform_(0.5, 1.5);
      bn->bias.uniform_(-0.1, 0.1);
    }
  }
  net->eval();
  return net;
}

torch::Tensor signed_difference(int64_t candidates, int64_t size) {
  torch::manual_seed(5);
  const torch::Tensor scan = torch::relu(torch::randn({1, 1, size, size}));
  const torch::Tensor map = torch::relu(torch::randn({1, candidates, size, size}));
  return (scan - map).contiguous();
}

torch::Tensor reference_first_layer(PatchNet& net, const torch::Tensor& d) {
  torch::Tensor x = gather_patches(d, net->patch_grid, torch::kFloat32);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto m = net->net->ptr(i);
    if (auto* conv = m->as<torch::nn::Conv2d>()) x = conv->forward(x);
    if (auto* bn = m->as<torch::nn::BatchNorm2d>()) x = bn->forward(x);
    if (auto* relu = m->as<torch::nn::ReLU>()) x = relu->forward(x);
  }
  return x;
}

}  // namespace

TEST(Int8PatchGather, QuantisesEachValueToTheNearestStepAndClampsAt127) {
  // 37 candidates: two full tiles of 16 and a part; 32 px patches take the SSE2 tiles, 24 px
  // ones (not whole 16-pixel runs) the value-at-a-time loop.
  for (int64_t size : {64, 48}) {
    const torch::Tensor d = signed_difference(37, size);
    const float scale = 0.01f;  // |d| reaches ~4: many values clamp at +-127
    const torch::Tensor got = gather_patches_s8(d, 2, scale);
    ASSERT_EQ(got.scalar_type(), torch::kInt8);
    ASSERT_TRUE(got.is_contiguous(torch::MemoryFormat::ChannelsLast));
    // Nearest, ties to even, as torch::round.
    const torch::Tensor want =
        (gather_patches(d, 2, torch::kFloat32) / scale).round().clamp(-127, 127).to(torch::kInt8);
    EXPECT_TRUE(torch::equal(got.contiguous(), want.contiguous())) << size << " px";
    EXPECT_EQ(got.min().item<int>(), -127);
  }
  EXPECT_THROW(gather_patches_s8(signed_difference(8, 64), 2, 0.0f), std::invalid_argument);
}

TEST(Int8PatchGather, TheEmbeddingBoundCoversEveryDifference) {
  torch::manual_seed(2);
  const torch::Tensor scan = torch::relu(torch::randn({1, 1, 32, 32})) * 3;
  const torch::Tensor map = torch::relu(torch::randn({1, 1, 32, 32})) * 2;
  const float bound = difference_bound(scan, map);
  // The warp samples the map or zero outside it: the extremes are scan - 0 and scan - map.
  EXPECT_GE(bound, scan.max().item<float>());
  EXPECT_GE(bound, (scan.min() - map.max()).abs().item<float>());
  EXPECT_LE(bound, scan.max().item<float>() + map.max().item<float>());
}

TEST(OneDnnInt8PatchLayer, MatchesTheFp32LayerWithinQuantisationErrorOnOneAndTwoThreads) {
  torch::NoGradGuard no_grad;
  const int64_t n = 27, grid = 2;
  PatchNet net = trained_like_patch_net(n, grid);
  const torch::Tensor d = signed_difference(n, 32 * grid);
  const torch::Tensor want = reference_first_layer(net, d);
  const float bound = d.abs().max().item<float>();
  for (int threads : {1, 2}) {
    torch::set_num_threads(threads);
    OneDnnInt8PatchLayer layer(*net, grid * grid, torch::kFloat32);
    ASSERT_TRUE(layer.accepts(d));
    const torch::Tensor got = layer.forward(d, bound);
    ASSERT_EQ(got.sizes(), want.sizes());
    const double peak = want.abs().max().item<double>();
    const torch::Tensor error = (got - want).abs();
    // 8-bit steps on inputs and weights: a per-output error around 1 % of the peak.
    EXPECT_LE(error.max().item<double>(), 0.03 * peak) << threads << " threads";
    EXPECT_LE(error.mean().item<double>(), 0.005 * peak) << threads << " threads";
    EXPECT_GE(torch::relu(want).gt(0).logical_and(got.gt(0)).sum().item<int64_t>(),
              want.gt(0.05 * peak).sum().item<int64_t>() * 95 / 100);
  }
  torch::set_num_threads(1);
  OneDnnInt8PatchLayer layer(*net, grid * grid, torch::kFloat32);
  EXPECT_FALSE(layer.accepts(d.narrow(1, 0, n - 1).contiguous()));
  EXPECT_THROW(layer.forward(torch::zeros({2, n, 64, 64}), 1.0f), std::invalid_argument);
}

TEST(OneDnnInt8PatchLayer, TheMeasurementModelThroughItStaysCloseToTheReference) {
  torch::NoGradGuard no_grad;
  torch::set_num_threads(1);
  torch::manual_seed(5);
  RallNet net(rall::test::tiny_model_config());
  net->patch_net->init_as_mismatch_detector();
  net->eval();
  const int64_t s = net->config.image_px;
  torch::manual_seed(7);
  const torch::Tensor scan = (torch::rand({1, 1, s, s}) > 0.9).to(torch::kFloat32) * 0.8 +
                             0.1 * torch::rand({1, 1, s, s});
  const torch::Tensor map = torch::roll(scan, {2, -1}, {2, 3}).clamp(0, 1);
  const OffsetDistribution want = net->forward(scan, map);
  const torch::Tensor difference = net->difference_tensor(scan, map);
  const torch::Tensor want_scores = net->similarity(difference);
  InferenceOptions options;
  options.conv_kernel = ConvKernel::kOneDnnInt8;
  InferenceNet inference(net, options);
  ASSERT_EQ(inference.conv_kernels(), "onednn_int8");
  const OffsetDistribution got = inference.forward(scan, map);
  const torch::Tensor got_scores = inference.similarity(difference);
  const double spread = (want_scores.max() - want_scores.min()).item<double>();
  ASSERT_GT(spread, 0.0);
  EXPECT_LE((got_scores - want_scores).abs().max().item<double>(), 0.02 * spread);
  EXPECT_EQ(got_scores.argmin().item<int64_t>(), want_scores.argmin().item<int64_t>());
  // Offsets in metres / radians on a grid of 1 m steps: well under a tenth of a step.
  EXPECT_LE((got.mean - want.mean).abs().max().item<double>(), 0.05);
  EXPECT_LE(((got.variance - want.variance).abs() / want.variance).max().item<double>(), 0.1);
}

