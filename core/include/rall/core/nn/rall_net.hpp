#pragma once
// The whole measurement model F_{m,r,l,p}: embeddings, cost volume, similarity network and the
// offset distribution, configured by a ModelConfig. Model files are safetensors holding the
// embedding networks under the official state-dict names, the similarity network under
// "patch_net." (with its batch-norm buffers) and the config JSON in the metadata.
#include <torch/torch.h>

#include <filesystem>
#include <optional>

#include "rall/core/model_config.hpp"
#include "rall/core/nn/cost_volume.hpp"
#include "rall/core/nn/embedding.hpp"
#include "rall/core/nn/offset_distribution.hpp"
#include "rall/core/nn/patch_net.hpp"

namespace rall::core::nn {

OffsetGrid offset_grid_of(const ModelConfig& config);

struct RallNetImpl : torch::nn::Module {
  explicit RallNetImpl(const ModelConfig& config);

  // scan, map: (N, 1, H, W) in [0, 1], H = W = config.image_px. Map crop at the prior pose.
  OffsetDistribution forward(const torch::Tensor& scan, const torch::Tensor& map);
  torch::Tensor difference_tensor(const torch::Tensor& scan, const torch::Tensor& map);
  // The same from embeddings already computed (the large-offset search embeds one scan once
  // for all its sub-volumes).
  torch::Tensor difference_of_features(const torch::Tensor& scan_feature,
                                       const torch::Tensor& map_feature);
  torch::Tensor similarity(const torch::Tensor& difference_tensor);  // (N, n) differences
  // The patch network, or the whole-image network of the ablation without patches.
  torch::nn::Module& similarity_network();
  // train(on), with the similarity network's batch norm as config.patch_norm asks.
  void set_training(bool on);

  ModelConfig config;
  OffsetGrid grid;
  bool fast_cost_volume = true;
  EmbeddingNet embedding{nullptr};
  PatchNet patch_net{nullptr};             // when config.use_patch_net
  WholeImageNet whole_image_net{nullptr};  // otherwise
};
TORCH_MODULE(RallNet);

void save_model(const std::filesystem::path& path, RallNet& net);
// The config comes from the file's metadata, else from `fallback` (else the paper preset).
// A file without the similarity network is refused, naming the missing tensors.
RallNet load_model(const std::filesystem::path& path,
                   const std::optional<ModelConfig>& fallback = std::nullopt);
// Only the embedding networks (e.g. the official weights as a starting point).
void load_embedding_weights(RallNet& net, const std::filesystem::path& path);

}  // namespace rall::core::nn
