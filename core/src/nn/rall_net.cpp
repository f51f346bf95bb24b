#include "rall/core/nn/rall_net.hpp"

#include <cmath>
#include <stdexcept>

#include "rall/core/nn/weights.hpp"
#include "rall/core/safetensors.hpp"

namespace rall::core::nn {

OffsetGrid offset_grid_of(const ModelConfig& c) {
  return make_offset_grid(c.offset_range_m, c.offset_range_deg * M_PI / 180.0, c.offset_steps);
}

RallNetImpl::RallNetImpl(const ModelConfig& config_)
    : config(config_), grid(offset_grid_of(config_)) {
  validate(config);
  embedding = register_module("embedding", EmbeddingNet(config.use_mask_net));
  if (config.use_patch_net) {
    patch_net = register_module("patch_net", PatchNet(config.candidates(), config.patch_grid));
  } else {
    whole_image_net =
        register_module("patch_net", WholeImageNet(config.candidates(), config.image_px));
  }
}

torch::Tensor RallNetImpl::difference_tensor(const torch::Tensor& scan, const torch::Tensor& map) {
  const int64_t s = config.image_px;
  if (scan.dim() != 4 || scan.size(1) != 1 || scan.size(2) != s || scan.size(3) != s ||
      map.sizes() != scan.sizes()) {
    throw std::invalid_argument("scan and map must both be (N, 1, " + std::to_string(s) + ", " +
                                std::to_string(s) + ") for this config, got scan " +
                                std::string(c10::str(scan.sizes())) + " and map " +
                                std::string(c10::str(map.sizes())));
  }
  return difference_of_features(embedding->embed_scan(scan), embedding->embed_map(map));
}

torch::Tensor RallNetImpl::difference_of_features(const torch::Tensor& scan_feature,
                                                  const torch::Tensor& map_feature) {
  return difference(scan_feature, map_feature, grid, config.res_m_per_px, config.sampling,
                    fast_cost_volume);
}

torch::Tensor RallNetImpl::similarity(const torch::Tensor& d) {
  return config.use_patch_net ? patch_net(d) : whole_image_net(d);
}

torch::nn::Module& RallNetImpl::similarity_network() {
  if (config.use_patch_net) return *patch_net;
  return *whole_image_net;
}

void RallNetImpl::set_training(bool on) {
  train(on);
  if (!on) return;
  if (config.patch_norm == "frozen")
    for (const auto& m : similarity_network().modules(/*include_self=*/false))
      if (m->as<torch::nn::BatchNorm2d>()) m->eval();
  if (config.use_patch_net) patch_net->per_sample_statistics = config.patch_norm == "sample";
}

OffsetDistribution RallNetImpl::forward(const torch::Tensor& scan, const torch::Tensor& map) {
  return distribution_from_differences(similarity(difference_tensor(scan, map)), grid);
}

void save_model(const std::filesystem::path& path, RallNet& net) {
  SafetensorsFile file;
  store_module_state(*net->embedding, file, "");
  store_module_state(net->similarity_network(), file, "patch_net.");
  file.metadata["config"] = to_json(net->config).dump();
  file.metadata["format"] = "rall-cpp model: official embedding names + patch_net.*";
  write_safetensors(path, file);
}

RallNet load_model(const std::filesystem::path& path, const std::optional<ModelConfig>& fallback) {
  const SafetensorsFile file = read_safetensors(path);
  ModelConfig config = fallback.value_or(preset_config("paper"));
  if (const auto it = file.metadata.find("config"); it != file.metadata.end()) {
    config = config_from_json(nlohmann::json::parse(it->second), path.string() + " metadata");
  }
  RallNet net(config);
  load_module_state(*net->embedding, file, path.string(), "", {"patch_net."});
  load_module_state(net->similarity_network(), file, path.string(), "patch_net.");
  return net;
}

void load_embedding_weights(RallNet& net, const std::filesystem::path& path) {
  // A net without the masking network (ablation A) starts from the same warm start as the
  // others: the warm start's masking network is left out, not an error.
  std::vector<std::string> skipped = {"patch_net."};
  if (!net->config.use_mask_net) skipped.insert(skipped.end(), {"radar_pre_nn.", "mask_net."});
  load_module_state(*net->embedding, read_safetensors(path), path.string(), "", skipped);
}

}  // namespace rall::core::nn
