#pragma once
// The appendix's U-Net (Tables DNet and U-Net), with submodule names matching the official
// PyTorch state dict: conv_down_1..5 and conv_up_5..2, each a `net` Sequential of
// conv(3x3, pad 1) + InstanceNorm + ReLU, twice (indices 0..5). Instance norms are not affine
// (the official weights hold no norm parameters); eps is PyTorch's default 1e-5.
#include <torch/torch.h>

#include <memory>

namespace rall::core::nn {

class OneDnnUNet;

struct DoubleConvImpl : torch::nn::Module {
  DoubleConvImpl(int64_t in, int64_t mid, int64_t out);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Sequential net;
};
TORCH_MODULE(DoubleConv);

struct UNetImpl : torch::nn::Module {
  UNetImpl();
  // (N, 1, H, W) -> (N, 8, H, W); H and W divisible by 16.
  torch::Tensor forward(const torch::Tensor& x);
  // Without gradients, 2x2 max pooling as two elementwise maxima of strided views: the same
  // values, about 8x faster than max_pool2d, which also computes the indices. (With gradients
  // max_pool2d stays: maxima of ties would split the gradient.) Set by nn::InferenceNet.
  bool strided_max_pool = false;
  // Without gradients, inputs it accepts run through oneDNN directly (onednn_unet.hpp). Set by
  // nn::InferenceNet for InferenceOptions' ConvKernel::kOneDnn.
  std::shared_ptr<OneDnnUNet> onednn;
  DoubleConv conv_down_1{nullptr}, conv_down_2{nullptr}, conv_down_3{nullptr}, conv_down_4{nullptr},
      conv_down_5{nullptr};
  DoubleConv conv_up_5{nullptr}, conv_up_4{nullptr}, conv_up_3{nullptr}, conv_up_2{nullptr};
};
TORCH_MODULE(UNet);

}  // namespace rall::core::nn
