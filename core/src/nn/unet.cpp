#include "rall/core/nn/unet.hpp"

#include "rall/core/nn/onednn_unet.hpp"

namespace rall::core::nn {

namespace F = torch::nn::functional;

DoubleConvImpl::DoubleConvImpl(int64_t in, int64_t mid, int64_t out) {
  using namespace torch::nn;
  net = register_module("net", Sequential(Conv2d(Conv2dOptions(in, mid, 3).padding(1)),
                                          InstanceNorm2d(InstanceNorm2dOptions(mid)), ReLU(),
                                          Conv2d(Conv2dOptions(mid, out, 3).padding(1)),
                                          InstanceNorm2d(InstanceNorm2dOptions(out)), ReLU()));
}

torch::Tensor DoubleConvImpl::forward(const torch::Tensor& x) {
  return net->forward(x);
}

UNetImpl::UNetImpl() {
  conv_down_1 = register_module("conv_down_1", DoubleConv(1, 8, 8));
  conv_down_2 = register_module("conv_down_2", DoubleConv(8, 16, 16));
  conv_down_3 = register_module("conv_down_3", DoubleConv(16, 32, 32));
  conv_down_4 = register_module("conv_down_4", DoubleConv(32, 64, 64));
  conv_down_5 = register_module("conv_down_5", DoubleConv(64, 64, 64));
  conv_up_5 = register_module("conv_up_5", DoubleConv(128, 64, 32));
  conv_up_4 = register_module("conv_up_4", DoubleConv(64, 32, 16));
  conv_up_3 = register_module("conv_up_3", DoubleConv(32, 16, 8));
  conv_up_2 = register_module("conv_up_2", DoubleConv(16, 8, 8));
}

namespace {

torch::Tensor pool(const torch::Tensor& x, bool strided) {
  if (!strided || (torch::GradMode::is_enabled() && x.requires_grad()))
    return F::max_pool2d(x, F::MaxPool2dFuncOptions(2));
  using torch::indexing::None;
  using torch::indexing::Slice;
  const torch::Tensor rows = torch::maximum(x.index({"...", Slice(0, None, 2), Slice()}),
                                            x.index({"...", Slice(1, None, 2), Slice()}));
  return torch::maximum(rows.index({"...", Slice(), Slice(0, None, 2)}),
                        rows.index({"...", Slice(), Slice(1, None, 2)}));
}

// Nearest x2 upsampling of the coarser level, joined after the skip connection: the official
// weights need [skip, upsampled] (the other order misses the golden outputs by ~1).
torch::Tensor up_and_join(const torch::Tensor& coarse, const torch::Tensor& skip) {
  const torch::Tensor up = F::interpolate(coarse, F::InterpolateFuncOptions()
                                                      .scale_factor(std::vector<double>{2.0, 2.0})
                                                      .mode(torch::kNearest));
  return torch::cat({skip, up}, 1);
}

}  // namespace

torch::Tensor UNetImpl::forward(const torch::Tensor& x) {
  if (onednn && !(torch::GradMode::is_enabled() && x.requires_grad()) && onednn->accepts(x))
    return onednn->forward(x);
  const torch::Tensor d1 = conv_down_1(x);
  const bool s = strided_max_pool;
  const torch::Tensor d2 = conv_down_2(pool(d1, s));
  const torch::Tensor d3 = conv_down_3(pool(d2, s));
  const torch::Tensor d4 = conv_down_4(pool(d3, s));
  const torch::Tensor d5 = conv_down_5(pool(d4, s));
  torch::Tensor u = conv_up_5(up_and_join(d5, d4));
  u = conv_up_4(up_and_join(u, d3));
  u = conv_up_3(up_and_join(u, d2));
  return conv_up_2(up_and_join(u, d1));
}

}  // namespace rall::core::nn
