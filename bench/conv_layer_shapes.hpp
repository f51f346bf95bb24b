#pragma once
// Every convolution of the measurement model F_{m,r,l,p} for one preset, as the networks run
// it (core/src/nn/): each distinct shape once, with how often a frame runs it. A layer is the
// convolution and the ops that follow it in the network (instance norm + ReLU in the U-Nets
// and feature heads, batch norm + ReLU in the patch network, a sigmoid after the mask head):
// that is the unit a fused kernel replaces. FLOP count the convolution only.
#include <cstdint>
#include <string>
#include <vector>

#include "rall/core/model_config.hpp"

namespace rall::bench {

enum class PostOp { kInstanceNormRelu, kBatchNormRelu, kSigmoid };
enum class Layout { kContiguous, kChannelsLast };  // as the network holds the activations

struct ConvLayerShape {
  std::string name;    // first layer of this shape, e.g. "unet.down_1.b"
  int64_t batch = 1;   // images (the patch network: patches)
  int64_t in = 1;      // input channels
  int64_t out = 1;     // output channels
  int64_t kernel = 3;  // square kernel side [px]
  int64_t stride = 1;
  int64_t padding = 1;
  int64_t height = 0;  // input side [px] (square)
  PostOp post = PostOp::kInstanceNormRelu;
  Layout layout = Layout::kContiguous;
  int uses_per_frame = 0;  // how many layers of one frame have this shape

  int64_t out_height() const { return (height + 2 * padding - kernel) / stride + 1; }
  double flop() const {  // 2 per multiply-add
    const int64_t o = out_height();
    return 2.0 * static_cast<double>(batch * in * out * kernel * kernel * o * o);
  }
  // Compulsory traffic: input, weights and output once each, at `element_bytes`.
  double bytes(int element_bytes) const {
    const int64_t o = out_height();
    return static_cast<double>(element_bytes) *
           static_cast<double>(batch * in * height * height + in * out * kernel * kernel +
                               batch * out * o * o);
  }
};

inline std::vector<ConvLayerShape> conv_layer_shapes(const core::ModelConfig& config) {
  std::vector<ConvLayerShape> layers;
  const auto add = [&layers](ConvLayerShape layer, int uses) {
    for (ConvLayerShape& l : layers) {
      if (l.batch == layer.batch && l.in == layer.in && l.out == layer.out &&
          l.kernel == layer.kernel && l.stride == layer.stride && l.padding == layer.padding &&
          l.height == layer.height && l.post == layer.post && l.layout == layer.layout) {
        l.uses_per_frame += uses;
        return;
      }
    }
    layer.uses_per_frame = uses;
    layers.push_back(layer);
  };
  // The three U-Nets of core/src/nn/unet.cpp (mask, radar, lidar): two 3x3 layers a level.
  struct Level {
    const char* name;
    int64_t in, mid, out, div;
  };
  const Level levels[] = {
      {"down_1", 1, 8, 8, 1},    {"down_2", 8, 16, 16, 2},   {"down_3", 16, 32, 32, 4},
      {"down_4", 32, 64, 64, 8}, {"down_5", 64, 64, 64, 16}, {"up_5", 128, 64, 32, 8},
      {"up_4", 64, 32, 16, 4},   {"up_3", 32, 16, 8, 2},     {"up_2", 16, 8, 8, 1}};
  const int64_t s = config.image_px;
  const int unets = config.use_mask_net ? 3 : 2;
  for (const Level& l : levels) {
    const std::string name = std::string("unet.") + l.name;
    add({name + ".a", 1, l.in, l.mid, 3, 1, 1, s / l.div}, unets);
    add({name + ".b", 1, l.mid, l.out, 3, 1, 1, s / l.div}, unets);
  }
  add({"feature_head", 1, 8, 1, 3, 1, 1, s}, 2);
  if (config.use_mask_net) add({"mask_head", 1, 8, 1, 1, 1, 0, s, PostOp::kSigmoid}, 1);
  if (!config.use_patch_net) return layers;
  // The patch network (core/src/nn/patch_net.cpp) on every 32 px patch, channels-last.
  const int64_t n = config.candidates(), patches = config.patch_grid * config.patch_grid;
  const int64_t p = config.patch_px();
  for (int i = 0; i < 3; ++i)
    add({"patch_net.down_" + std::to_string(i + 1), patches, n, n, 4, 2, 1, p >> i,
         PostOp::kBatchNormRelu, Layout::kChannelsLast},
        1);
  add({"patch_net.score", patches, n, n, 4, 1, 0, p >> 3, PostOp::kBatchNormRelu,
       Layout::kChannelsLast},
      1);
  return layers;
}

}  // namespace rall::bench
