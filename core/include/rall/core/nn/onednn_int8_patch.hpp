#pragma once
// The patch network's first layer (conv(n, n, 4, 2, 1) + frozen batch norm + ReLU on every
// 32 x 32 patch; about three quarters of the network's arithmetic) in int8 through oneDNN's
// VNNI kernels, about twice bf16's throughput:
//  - the batch norm is folded into the convolution, whose weights are quantised per output
//    channel (s8, scale max |w| / 127);
//  - the difference tensor is quantised per call (s8, one scale for the whole tensor: its bound
//    / 127, where the bound covers every value, so nothing clips);
//  - the s32 sums are scaled back, the folded bias added and the ReLU applied in the kernel,
//    and the output is written at the compute dtype (fp32 or bf16) in channels-last, the layout
//    the rest of the patch network takes.
// Accuracy: tests/core/test_onednn_int8_patch.cpp bounds the error against the fp32 layer;
// results/bench/conv_kernel_accuracy.md measures what it does to tracking.
#include <torch/torch.h>

#include <memory>

namespace rall::core::nn {

struct PatchNetImpl;

class OneDnnInt8PatchLayer {
 public:
  // Copies and quantises the first layer of `net` (in eval mode: its batch norm's running
  // statistics) for `patches` patches per call, writing `out_dtype` (kFloat32 or kBFloat16).
  // Throws std::runtime_error when oneDNN cannot build the int8 primitive (no VNNI, say): the
  // caller keeps the other path.
  OneDnnInt8PatchLayer(const PatchNetImpl& net, int64_t patches, torch::Dtype out_dtype);
  ~OneDnnInt8PatchLayer();
  OneDnnInt8PatchLayer(const OneDnnInt8PatchLayer&) = delete;
  OneDnnInt8PatchLayer& operator=(const OneDnnInt8PatchLayer&) = delete;

  // Whether `difference` is an fp32 contiguous (N, n, H, W) tensor this layer was built for
  // (N k^2 == patches).
  bool accepts(const torch::Tensor& difference) const;
  // difference (N, n, H, W) fp32, every |value| <= bound -> the layer's output for the k x k
  // patches, (N k^2, n, 16, 16) at out_dtype, channels-last (the input of the second layer).
  // Throws std::invalid_argument naming the tensor when it is not one accepts() takes.
  torch::Tensor forward(const torch::Tensor& difference, float bound);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The bound forward() needs, from the embeddings alone (cheap: two (N, 1, H, W) tensors instead
// of the (N, n, H, W) difference): D = E_r - warp(E_l), and the warp samples E_l or zero.
float difference_bound(const torch::Tensor& scan_feature, const torch::Tensor& map_feature);

// The k x k division of an fp32 (N, n, H, W) tensor as s8 patches (N k^2, n, H/k, W/k),
// channels-last, each value round(v / scale) clamped to [-127, 127].
torch::Tensor gather_patches_s8(const torch::Tensor& difference, int64_t k, float scale);

}  // namespace rall::core::nn
