#include "rall/core/nn/embedding.hpp"

namespace rall::core::nn {

FeatureHeadImpl::FeatureHeadImpl() {
  using namespace torch::nn;
  net = register_module("net", Sequential(Conv2d(Conv2dOptions(8, 1, 3).padding(1)),
                                          InstanceNorm2d(InstanceNorm2dOptions(1)), ReLU()));
}

torch::Tensor FeatureHeadImpl::forward(const torch::Tensor& x) {
  return net->forward(x);
}

EmbeddingNetImpl::EmbeddingNetImpl(bool use_mask_) : use_mask(use_mask_) {
  if (use_mask) {
    radar_pre_nn = register_module("radar_pre_nn", UNet());
    mask_net = register_module(
        "mask_net", torch::nn::Sequential(torch::nn::Conv2d(torch::nn::Conv2dOptions(8, 1, 1)),
                                          torch::nn::Sigmoid()));
  }
  radar_nn = register_module("radar_nn", UNet());
  lidar_nn = register_module("lidar_nn", UNet());
  feat_net_radar = register_module("feat_net_radar", FeatureHead());
  feat_net_lidar = register_module("feat_net_lidar", FeatureHead());
}

torch::Tensor EmbeddingNetImpl::embed_scan(const torch::Tensor& scan, torch::Tensor* mask,
                                           torch::Tensor* masked) {
  torch::Tensor input = scan;
  if (use_mask) {
    const torch::Tensor m = mask_net->forward(radar_pre_nn(scan));
    input = scan * m;
    if (mask) *mask = m;
  } else if (mask) {
    *mask = torch::ones_like(scan);
  }
  if (masked) *masked = input;
  return feat_net_radar(radar_nn(input));
}

torch::Tensor EmbeddingNetImpl::embed_map(const torch::Tensor& map) {
  return feat_net_lidar(lidar_nn(map));
}

EmbeddingOutputs EmbeddingNetImpl::forward(const torch::Tensor& scan, const torch::Tensor& map) {
  EmbeddingOutputs out;
  out.scan_feature = embed_scan(scan, &out.mask, &out.scan_masked);
  out.map_feature = embed_map(map);
  return out;
}

}  // namespace rall::core::nn
