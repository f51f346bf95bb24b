#pragma once
// The U-Net's forward pass (unet.hpp) at inference, through oneDNN's primitives directly (the
// library LibTorch runs its convolutions on, Debian's libdnnl 2.6): activations stay in the
// blocked layout oneDNN's kernels want from the first convolution to the last, instead of
// LibTorch's reorder from NCHW and back around every convolution; weights are reordered once,
// here; instance norm is oneDNN's batch normalisation over the one image (the same statistics)
// with the ReLU fused; the skip connection's concatenation is two convolutions summing into one
// output. Same values as UNetImpl::forward to fp32 rounding (tests/core/test_onednn_unet.cpp).
#include <torch/torch.h>

#include <memory>

namespace rall::core::nn {

struct UNetImpl;

class OneDnnUNet {
 public:
  // Copies the U-Net's weights at `dtype` (kFloat32 or kBFloat16) and builds the primitives for
  // (1, 1, height, width) inputs at the current OpenMP thread count (another count, met in
  // forward(), gets primitives of its own, kept beside these). Throws std::runtime_error when oneDNN cannot build one (the caller keeps the
  // LibTorch path).
  OneDnnUNet(const UNetImpl& unet, int64_t height, int64_t width, torch::Dtype dtype);
  ~OneDnnUNet();
  OneDnnUNet(const OneDnnUNet&) = delete;
  OneDnnUNet& operator=(const OneDnnUNet&) = delete;

  // Whether x is (1, 1, height, width) of the dtype, on the CPU.
  bool accepts(const torch::Tensor& x) const;
  // (1, 1, height, width) of the dtype -> (1, 8, height, width) NCHW. Throws
  // std::invalid_argument naming the tensor otherwise.
  torch::Tensor forward(const torch::Tensor& x);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rall::core::nn
