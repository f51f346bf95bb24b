// The inference path of the measurement model against RallNetImpl::forward, the reference:
// the default options and the concurrent branches give its results; bf16 stays close to them;
// the inference-only kernels (patch gather, strided max pool) give the same values.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "rall/core/nn/inference_net.hpp"
#include "tiny_model_config.hpp"

using namespace rall::core;
using namespace rall::core::nn;

namespace {

struct Frame {
  torch::Tensor scan, map;
};

Frame structured_frame() {
  torch::manual_seed(11);
  const torch::Tensor scan = (torch::rand({1, 1, 128, 128}) > 0.97).to(torch::kFloat32) * 0.9 +
                             0.05 * torch::rand({1, 1, 128, 128});
  return {scan, torch::roll(scan, {2, -1}, {2, 3}).clamp(0, 1)};
}

// A network with non-trivial batch-norm statistics, so the scores depend on the inputs.
RallNet seeded_net() {
  torch::manual_seed(5);
  RallNet net(rall::test::tiny_model_config());
  torch::NoGradGuard no_grad;
  for (auto& buffer : net->named_buffers())
    if (buffer.key().find("running_var") != std::string::npos) buffer.value().fill_(0.5);
  net->eval();
  return net;
}

double max_abs(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

OffsetDistribution reference_of(const Frame& f) {
  torch::NoGradGuard no_grad;
  return seeded_net()->forward(f.scan, f.map);
}

OffsetDistribution inference_of(const Frame& f, InferenceOptions options, int threads) {
  torch::set_num_threads(threads);
  torch::NoGradGuard no_grad;
  InferenceNet net(seeded_net(), options);
  OffsetDistribution d = net.forward(f.scan, f.map);
  torch::set_num_threads(1);
  return d;
}

TEST(InferenceNet, DefaultOptionsReproduceTheReference) {
  const Frame f = structured_frame();
  torch::set_num_threads(1);
  const OffsetDistribution want = reference_of(f);
  const OffsetDistribution got = inference_of(f, {}, 1);
  EXPECT_LE(max_abs(got.mean, want.mean), 1e-6);
  EXPECT_LE(max_abs(got.variance, want.variance), 1e-6);
  EXPECT_LE(max_abs(got.log_volume, want.log_volume), 1e-5);
}

TEST(InferenceNet, ConcurrentBranchesMatchTheReferenceToTheIssuesTolerance) {
  const Frame f = structured_frame();
  torch::set_num_threads(2);
  const OffsetDistribution want = reference_of(f);
  const OffsetDistribution got = inference_of(f, {Precision::kFp32, true}, 2);
  EXPECT_LE(max_abs(got.mean, want.mean), 1e-4);
  EXPECT_LE(max_abs(got.variance, want.variance), 1e-4);
}

TEST(InferenceNet, Bf16StaysCloseToTheReferenceAndIsDeterministic) {
  const Frame f = structured_frame();
  torch::set_num_threads(1);
  const OffsetDistribution want = reference_of(f);
  const OffsetDistribution got = inference_of(f, {Precision::kBf16, false}, 1);
  const OffsetDistribution again = inference_of(f, {Precision::kBf16, false}, 1);
  EXPECT_EQ(got.mean.scalar_type(), torch::kFloat32);
  EXPECT_TRUE(torch::equal(got.mean, again.mean));
  // bf16 keeps 8 bits of mantissa: the expectation over a +-2 m grid moves by centimetres.
  EXPECT_LE(max_abs(got.mean.narrow(1, 0, 2), want.mean.narrow(1, 0, 2)), 0.05);
  EXPECT_LE(max_abs(got.mean.narrow(1, 2, 1), want.mean.narrow(1, 2, 1)), 0.05 * M_PI / 180.0);
  EXPECT_GT(max_abs(got.log_volume, want.log_volume), 0.0);  // it did run in bf16
}

TEST(PatchGather, CutsThePatchesPatchesOfCutsInChannelsLastAndBf16) {
  torch::manual_seed(2);
  const torch::Tensor d = torch::randn({2, 27, 128, 128});
  PatchNet net(27, 4);
  std::vector<torch::Tensor> want;
  for (int64_t b = 0; b < 2; ++b) want.push_back(net->patches_of(d[b]));
  const torch::Tensor expected = torch::cat(want);
  const torch::Tensor fp32 = gather_patches(d, 4, torch::kFloat32);
  EXPECT_TRUE(fp32.is_contiguous(torch::MemoryFormat::ChannelsLast));
  EXPECT_TRUE(torch::equal(fp32, expected));
  const torch::Tensor bf16 = gather_patches(d, 4, torch::kBFloat16);
  EXPECT_EQ(bf16.scalar_type(), torch::kBFloat16);
  EXPECT_TRUE(torch::equal(bf16, expected.to(torch::kBFloat16)));              // the same rounding
  EXPECT_THROW(gather_patches(d, 3, torch::kFloat32), std::invalid_argument);  // 128 % 3
}

TEST(UNet, StridedMaxPoolGivesTheSameFeaturesWithoutGradients) {
  torch::manual_seed(4);
  UNet unet;
  unet->eval();
  const torch::Tensor x = torch::rand({1, 1, 64, 64});
  torch::NoGradGuard no_grad;
  const torch::Tensor want = unet(x);
  unet->strided_max_pool = true;
  EXPECT_TRUE(torch::equal(unet(x), want));
}

TEST(InferenceOptions, PrecisionNamesRoundTripAndUnknownOnesAreRefused) {
  for (const Precision p : {Precision::kFp32, Precision::kBf16})
    EXPECT_EQ(precision_from_name(precision_name(p)), p);
  try {
    precision_from_name("fp16");
    FAIL() << "fp16 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fp32, bf16, auto"), std::string::npos) << e.what();
  }
}

}  // namespace
