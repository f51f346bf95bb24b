// The oneDNN U-Net (onednn_unet.hpp) against UNetImpl's LibTorch forward, the kept reference:
// fp32 to rounding, bf16 within bf16's precision, at one and two threads (primitives per
// thread count), the LibTorch path for inputs it does not take, and the
// whole measurement model through InferenceOptions' ConvKernel::kOneDnn.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "rall/core/nn/inference_net.hpp"
#include "rall/core/nn/onednn_unet.hpp"
#include "rall/core/nn/unet.hpp"
#include "tiny_model_config.hpp"

using namespace rall::core;
using namespace rall::core::nn;

namespace {

UNet seeded_unet() {
  torch::manual_seed(3);
  UNet unet;
  unet->eval();
  return unet;
}

torch::Tensor structured_image(int64_t size) {
  torch::manual_seed(7);
  return (torch::rand({1, 1, size, size}) > 0.9).to(torch::kFloat32) * 0.8 +
         0.1 * torch::rand({1, 1, size, size});
}

double max_abs(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kFloat32) - b.to(torch::kFloat32)).abs().max().item<double>();
}

}  // namespace

TEST(OneDnnUNet, Fp32EqualsTheLibTorchPathToRoundingOnOneAndTwoThreads) {
  torch::NoGradGuard no_grad;
  UNet unet = seeded_unet();
  const torch::Tensor x = structured_image(64);
  torch::set_num_threads(1);
  const torch::Tensor want = unet(x);
  OneDnnUNet fast(*unet, 64, 64, torch::kFloat32);
  const torch::Tensor got = fast.forward(x);
  ASSERT_EQ(got.sizes(), want.sizes());
  const double scale = want.abs().max().item<double>();
  EXPECT_GT(scale, 1.0);  // normalised activations, not zeros
  // Eighteen convolutions and instance norms summed in another order: fp32 rounding (2^-23 =
  // 1.2e-7) grown through the network, about 1e-5 of the largest activation.
  EXPECT_LE(max_abs(got, want), 3e-5 * scale) << "largest activation " << scale;
  torch::set_num_threads(2);
  EXPECT_LE(max_abs(fast.forward(x), want), 3e-5 * scale);
  torch::set_num_threads(1);
  EXPECT_TRUE(torch::equal(fast.forward(x), got));  // back on one thread's plan: the same bytes
}

TEST(OneDnnUNet, Bf16StaysWithinBf16sPrecisionOfTheLibTorchPath) {
  torch::NoGradGuard no_grad;
  UNet unet = seeded_unet();
  torch::set_num_threads(1);
  const torch::Tensor x = structured_image(64);
  const torch::Tensor want = unet(x);  // fp32
  unet->to(torch::kBFloat16);
  const torch::Tensor libtorch_bf16 = unet(x.to(torch::kBFloat16));
  OneDnnUNet fast(*unet, 64, 64, torch::kBFloat16);
  const torch::Tensor got = fast.forward(x.to(torch::kBFloat16));
  EXPECT_EQ(got.scalar_type(), torch::kBFloat16);
  // Both bf16 paths stand as far from fp32 as each other (8 bits of mantissa over 18 layers).
  const double libtorch_error = max_abs(libtorch_bf16, want);
  EXPECT_GT(libtorch_error, 0.0);
  EXPECT_LE(max_abs(got, want), 2.0 * libtorch_error + 0.02);
}

TEST(OneDnnUNet, InputsItDoesNotTakeRunTheLibTorchPathAndBadOnesAreNamed) {
  torch::NoGradGuard no_grad;
  torch::set_num_threads(1);
  UNet unet = seeded_unet();
  const torch::Tensor pair = torch::cat({structured_image(32), structured_image(32)});
  const torch::Tensor want = unet(pair);
  unet->onednn = std::make_shared<OneDnnUNet>(*unet, 32, 32, torch::kFloat32);
  EXPECT_FALSE(unet->onednn->accepts(pair));
  EXPECT_TRUE(torch::equal(unet(pair), want));  // a batch of two: LibTorch
  EXPECT_TRUE(unet->onednn->accepts(pair.narrow(0, 0, 1)));
  try {
    unet->onednn->forward(pair);
    FAIL() << "a batch of two was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(1, 1, 32, 32)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(OneDnnUNet(*unet, 40, 32, torch::kFloat32), std::invalid_argument);
}

TEST(OneDnnUNet, TheMeasurementModelThroughItReproducesTheReference) {
  torch::NoGradGuard no_grad;
  torch::set_num_threads(1);
  torch::manual_seed(5);
  RallNet net(rall::test::tiny_model_config());
  net->eval();
  const int64_t s = net->config.image_px;
  const torch::Tensor scan = structured_image(s);
  const torch::Tensor map = torch::roll(scan, {2, -1}, {2, 3}).clamp(0, 1);
  const OffsetDistribution want = net->forward(scan, map);
  InferenceOptions options;
  options.conv_kernel = ConvKernel::kOneDnn;
  InferenceNet inference(net, options);
  EXPECT_EQ(inference.conv_kernels(), "onednn");
  const OffsetDistribution got = inference.forward(scan, map);
  EXPECT_LE(max_abs(got.mean, want.mean), 1e-5);
  EXPECT_LE(max_abs(got.variance, want.variance), 1e-5);
}
