#pragma once
// The measurement model as the trackers run it: RallNetImpl::forward's steps (the reference,
// kept as it is), with inference-only kernels that give the same values (the U-Nets' strided
// max pool, the patch network's one-pass gather) and the levers of InferenceOptions.
// tests/core/test_inference_net.cpp checks fp32 against the reference to 1e-6.
//   scan, map (N, 1, H, W) fp32 -> embeddings E^r, E^l (fp32 out)
//   -> difference tensor D (fp32 warp) -> patch scores -> offset distribution (fp32).
#include <torch/torch.h>

#include <memory>
#include <string>
#include <utility>

#include "rall/core/inference_options.hpp"
#include "rall/core/nn/rall_net.hpp"

namespace rall::core::nn {

class OneDnnInt8PatchLayer;

class InferenceNet {
 public:
  // Takes the network over: with bf16 its weights are converted in place, so it must not be
  // trained afterwards. Puts it in eval mode.
  InferenceNet(RallNet net, InferenceOptions options);

  torch::Tensor embed_scan(const torch::Tensor& scan);
  torch::Tensor embed_map(const torch::Tensor& map);
  // Both embeddings; on two threads when options.concurrent_branches.
  std::pair<torch::Tensor, torch::Tensor> embed(const torch::Tensor& scan,
                                                const torch::Tensor& map);
  torch::Tensor difference(const torch::Tensor& scan_feature, const torch::Tensor& map_feature);
  // (N, n) fp32 scores. `bound` >= every |value| of the difference (difference_bound() of the
  // embeddings, cheap); <= 0: the int8 patch layer takes it from the tensor.
  torch::Tensor similarity(const torch::Tensor& difference, float bound = 0.0f);
  // The bound similarity() takes, from the embeddings; 0 (nothing computed) without the int8
  // patch layer, which alone uses it.
  float similarity_bound(const torch::Tensor& scan_feature, const torch::Tensor& map_feature) const;
  OffsetDistribution forward(const torch::Tensor& scan, const torch::Tensor& map);

  const ModelConfig& config() const { return net_->config; }
  const OffsetGrid& grid() const { return net_->grid; }
  const InferenceOptions& options() const { return options_; }
  // The convolution kernels that run: "libtorch", "onednn", "onednn_int8", or
  // "libtorch (onednn unavailable: why)" where oneDNN could not build them (and "onednn (int8
  // patch layer unavailable: why)").
  const std::string& conv_kernels() const { return conv_kernels_; }

 private:
  torch::Tensor to_compute(const torch::Tensor& t) const;

  RallNet net_;
  InferenceOptions options_;
  torch::Dtype compute_dtype_ = torch::kFloat32;
  std::string conv_kernels_;
  std::shared_ptr<OneDnnInt8PatchLayer> int8_patch_layer_;  // kOneDnnInt8, batch 1
};

}  // namespace rall::core::nn
