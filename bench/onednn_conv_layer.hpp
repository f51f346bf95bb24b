#pragma once
// One layer of conv_layer_shapes.hpp as oneDNN's primitives run it when the activations stay in
// its blocked layout (core/nn/onednn_unet.hpp's way): the convolution in the layout its kernel
// picks, then the post-ops fused where oneDNN fuses them (instance norm as batch normalisation
// with the ReLU fused; the patch network's inference batch norm folded into the convolution,
// its ReLU a post-op; the mask head's sigmoid a post-op). The `onednn` kernel of BM_ConvLayer.
#include <torch/torch.h>

#include <functional>

#include "conv_layer_shapes.hpp"

namespace rall::bench {

// Builds the primitives and random inputs once; each call runs the layer and returns its
// output's buffer as a tensor. Throws dnnl::error where oneDNN cannot build a primitive.
std::function<torch::Tensor()> make_onednn_layer(const ConvLayerShape& shape, torch::Dtype dtype);

}  // namespace rall::bench
