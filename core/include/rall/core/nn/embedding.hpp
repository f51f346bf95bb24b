#pragma once
// The embedding networks of RaLL (paper Sec. III-A and appendix): masking U-Net F_m with its
// 1x1 + sigmoid head, radar U-Net F_r and lidar U-Net F_l with 3x3 + InstanceNorm + ReLU heads.
// Names follow the official state dict: radar_pre_nn, mask_net, radar_nn, lidar_nn,
// feat_net_radar, feat_net_lidar. The heads pad their 3x3 conv by 1 (the official weights and
// the golden outputs require it, although the appendix table says padding 0).
#include <torch/torch.h>

#include "rall/core/nn/unet.hpp"

namespace rall::core::nn {

struct FeatureHeadImpl : torch::nn::Module {
  FeatureHeadImpl();
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Sequential net;
};
TORCH_MODULE(FeatureHead);

struct EmbeddingOutputs {
  torch::Tensor mask;          // F_m(R), (N, 1, H, W) in [0, 1]
  torch::Tensor scan_masked;   // R ⊙ F_m(R)
  torch::Tensor scan_feature;  // E^r
  torch::Tensor map_feature;   // E^l
};

struct EmbeddingNetImpl : torch::nn::Module {
  explicit EmbeddingNetImpl(bool use_mask = true);
  EmbeddingOutputs forward(const torch::Tensor& scan, const torch::Tensor& map);
  torch::Tensor embed_scan(const torch::Tensor& scan, torch::Tensor* mask = nullptr,
                           torch::Tensor* masked = nullptr);
  torch::Tensor embed_map(const torch::Tensor& map);

  bool use_mask;  // false: the ablation without F_m (R^m = R)
  UNet radar_pre_nn{nullptr};
  torch::nn::Sequential mask_net{nullptr};
  UNet radar_nn{nullptr}, lidar_nn{nullptr};
  FeatureHead feat_net_radar{nullptr}, feat_net_lidar{nullptr};
};
TORCH_MODULE(EmbeddingNet);

}  // namespace rall::core::nn
