#include "rall/core/nn/onednn_int8_patch.hpp"

#include <omp.h>

#include <algorithm>
#include <map>
#include <oneapi/dnnl/dnnl.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "rall/core/nn/patch_net.hpp"

namespace rall::core::nn {

namespace {

using dnnl::memory;
using Tag = memory::format_tag;
using Type = memory::data_type;

constexpr float kLevels = 127.0f;  // s8 values used: [-127, 127]

// The first convolution with its batch norm folded in: w' = w g / s, b' = (b - mean) g / s + beta,
// s = sqrt(var + eps).
struct Folded {
  torch::Tensor weight, bias;  // (n, n, 4, 4), (n) fp32
};

Folded fold_first_layer(const PatchNetImpl& net) {
  const auto* conv = net.net->ptr(0)->as<torch::nn::Conv2dImpl>();
  const auto* bn = net.net->ptr(1)->as<torch::nn::BatchNorm2dImpl>();
  if (!conv || !bn)
    throw std::runtime_error("OneDnnInt8PatchLayer: the patch network does not start with "
                             "Conv2d + BatchNorm2d");
  torch::NoGradGuard no_grad;
  const torch::Tensor g = bn->weight.detach().to(torch::kFloat32) /
                          (bn->running_var.to(torch::kFloat32) + bn->options.eps()).sqrt();
  const torch::Tensor w = conv->weight.detach().to(torch::kFloat32).contiguous();
  const torch::Tensor b = conv->bias.defined() ? conv->bias.detach().to(torch::kFloat32)
                                               : torch::zeros({w.size(0)});
  return {(w * g.view({-1, 1, 1, 1})).contiguous(),
          ((b - bn->running_mean.to(torch::kFloat32)) * g + bn->bias.detach().to(torch::kFloat32))
              .contiguous()};
}

}  // namespace

struct OneDnnInt8PatchLayer::Impl {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  int64_t n = 0, patches = 0, patch_px = 32, k = 0;
  torch::Dtype out_dtype = torch::kFloat32;
  torch::Tensor weight_s8;      // (n, n, 4, 4) OIHW
  torch::Tensor weight_scales;  // (n): w' ~ weight_scales[o] * weight_s8[o]
  torch::Tensor bias;           // (1, n, 1, 1), added after the scaling
  torch::Tensor input_scale;    // (1, 1, 1, 1): this call's step of the s8 input

  // Kernels balance their work over the thread count they are built for: one per count.
  struct Built {
    dnnl::convolution_forward conv;
    memory weights;
  };
  std::map<int, Built> built;

  memory::desc src_desc() const {
    return memory::desc({patches, n, patch_px, patch_px}, Type::s8, Tag::nhwc);
  }
  memory::desc dst_desc() const {
    return memory::desc({patches, n, patch_px / 2, patch_px / 2},
                        out_dtype == torch::kBFloat16 ? Type::bf16 : Type::f32, Tag::nhwc);
  }
  memory::desc bias_desc() const { return memory::desc({1, n, 1, 1}, Type::f32, Tag::nchw); }
  memory::desc scalar_desc() const { return memory::desc({1, 1, 1, 1}, Type::f32, Tag::nchw); }

  const Built& for_this_thread_count() {
    const int threads = omp_get_max_threads();
    if (auto it = built.find(threads); it != built.end()) return it->second;
    dnnl::primitive_attr attr;
    // oneDNN 2.6's int8 kernels take no runtime output scales: the weights' (per output
    // channel) are fixed here, the input's (per call) is a post-op multiplying by a tensor.
    attr.set_output_scales(1 << 1, std::vector<float>(weight_scales.data_ptr<float>(),
                                                      weight_scales.data_ptr<float>() + n));
    dnnl::post_ops ops;
    ops.append_binary(dnnl::algorithm::binary_mul, scalar_desc());
    ops.append_binary(dnnl::algorithm::binary_add, bias_desc());
    ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, 0.0f, 0.0f);
    attr.set_post_ops(ops);
    const memory::dims weight_dims{n, n, 4, 4};
    const dnnl::convolution_forward::desc desc(
        dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct, src_desc(),
        memory::desc(weight_dims, Type::s8, Tag::any), dst_desc(), {2, 2}, {1, 1}, {1, 1});
    dnnl::convolution_forward::primitive_desc pd;
    try {
      pd = dnnl::convolution_forward::primitive_desc(desc, attr, engine);
    } catch (const dnnl::error& e) {
      throw std::runtime_error(std::string("OneDnnInt8PatchLayer: no int8 convolution here (") +
                               e.what() + ")");
    }
    // The reorder into the kernel's layout also computes the s8-source compensation.
    memory user(memory::desc(weight_dims, Type::s8, Tag::oihw), engine, weight_s8.data_ptr());
    memory weights(pd.weights_desc(), engine);
    dnnl::reorder(user, weights).execute(stream, user, weights);
    stream.wait();
    return built[threads] = Built{dnnl::convolution_forward(pd), weights};
  }
};

OneDnnInt8PatchLayer::OneDnnInt8PatchLayer(const PatchNetImpl& net, int64_t patches,
                                           torch::Dtype out_dtype)
    : impl_(std::make_unique<Impl>()) {
  if (out_dtype != torch::kFloat32 && out_dtype != torch::kBFloat16)
    throw std::invalid_argument("OneDnnInt8PatchLayer: out dtype must be float32 or bfloat16");
  Impl& m = *impl_;
  m.n = net.candidates;
  m.k = net.patch_grid;
  m.patches = patches;
  m.out_dtype = out_dtype;
  const Folded f = fold_first_layer(net);
  m.weight_scales = std::get<0>(f.weight.abs().flatten(1).max(1)).clamp_min(1e-12) / kLevels;
  m.weight_s8 = (f.weight / m.weight_scales.view({-1, 1, 1, 1}))
                    .round()
                    .clamp(-kLevels, kLevels)
                    .to(torch::kInt8)
                    .contiguous();
  m.bias = f.bias.view({1, -1, 1, 1}).contiguous();
  m.input_scale = torch::empty({1, 1, 1, 1});
  m.for_this_thread_count();  // fails here, not on the first frame, where int8 is unsupported
}

OneDnnInt8PatchLayer::~OneDnnInt8PatchLayer() = default;

bool OneDnnInt8PatchLayer::accepts(const torch::Tensor& d) const {
  const Impl& m = *impl_;
  return d.dim() == 4 && d.scalar_type() == torch::kFloat32 && d.is_contiguous() &&
         d.device().is_cpu() && d.size(1) == m.n && d.size(2) == m.k * m.patch_px &&
         d.size(3) == m.k * m.patch_px && d.size(0) * m.k * m.k == m.patches;
}

torch::Tensor OneDnnInt8PatchLayer::forward(const torch::Tensor& d, float bound) {
  Impl& m = *impl_;
  if (!accepts(d))
    throw std::invalid_argument(
        "OneDnnInt8PatchLayer: difference tensor must be fp32 contiguous (" +
        std::to_string(m.patches / (m.k * m.k)) + ", " + std::to_string(m.n) + ", " +
        std::to_string(m.k * m.patch_px) + ", " + std::to_string(m.k * m.patch_px) + "), got " +
        std::string(c10::str(d.sizes())) + " " + std::string(c10::toString(d.scalar_type())));
  const float scale = std::max(bound, 1e-12f) / kLevels;
  const torch::Tensor q = gather_patches_s8(d, m.k, scale);
  m.input_scale.fill_(scale);
  const Impl::Built& b = m.for_this_thread_count();
  torch::Tensor out = torch::empty({m.patches, m.n, m.patch_px / 2, m.patch_px / 2},
                                   torch::TensorOptions().dtype(m.out_dtype),
                                   torch::MemoryFormat::ChannelsLast);
  memory src(m.src_desc(), m.engine, q.data_ptr());
  memory dst(m.dst_desc(), m.engine, out.data_ptr());
  memory input_scale(m.scalar_desc(), m.engine, m.input_scale.data_ptr());
  memory bias(m.bias_desc(), m.engine, m.bias.data_ptr());
  b.conv.execute(m.stream, {{DNNL_ARG_SRC, src},
                            {DNNL_ARG_WEIGHTS, b.weights},
                            {DNNL_ARG_DST, dst},
                            {DNNL_ARG_ATTR_MULTIPLE_POST_OP(0) | DNNL_ARG_SRC_1, input_scale},
                            {DNNL_ARG_ATTR_MULTIPLE_POST_OP(1) | DNNL_ARG_SRC_1, bias}});
  m.stream.wait();
  return out;
}

float difference_bound(const torch::Tensor& scan_feature, const torch::Tensor& map_feature) {
  const float r_max = scan_feature.max().item<float>(), r_min = scan_feature.min().item<float>();
  const float l_max = std::max(map_feature.max().item<float>(), 0.0f);
  const float l_min = std::min(map_feature.min().item<float>(), 0.0f);
  return std::max(std::abs(r_max - l_min), std::abs(r_min - l_max));
}

}  // namespace rall::core::nn
