#include "rall/core/nn/onednn_unet.hpp"

#include <omp.h>

#include <cstring>
#include <map>
#include <oneapi/dnnl/dnnl.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "rall/core/nn/unet.hpp"

namespace rall::core::nn {

namespace {

using dnnl::memory;
using Tag = memory::format_tag;
using Type = memory::data_type;

Type dnnl_type(torch::Dtype dtype) {
  if (dtype == torch::kFloat32) return Type::f32;
  if (dtype == torch::kBFloat16) return Type::bf16;
  throw std::invalid_argument("OneDnnUNet: dtype must be float32 or bfloat16, got " +
                              std::string(c10::toString(dtype)));
}

// One convolution's parameters: OIHW weights at the compute dtype, fp32 bias.
struct ConvParams {
  torch::Tensor weight, bias;
};

std::vector<ConvParams> conv_params(const DoubleConv& block, torch::Dtype dtype) {
  std::vector<ConvParams> out;
  for (std::size_t i : {0, 3}) {  // conv, norm, relu, conv, norm, relu
    const auto* conv = block->net->ptr(i)->as<torch::nn::Conv2dImpl>();
    if (!conv)
      throw std::runtime_error("OneDnnUNet: DoubleConv layer " + std::to_string(i) +
                               " is not a Conv2d");
    out.push_back({conv->weight.detach().to(dtype).contiguous(),
                   conv->bias.detach().to(torch::kFloat32).contiguous()});
  }
  return out;
}

struct Step {
  dnnl::primitive primitive;
  std::unordered_map<int, memory> args;
};

}  // namespace

struct OneDnnUNet::Impl {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  torch::Dtype dtype;
  Type type;
  int64_t height, width;
  std::vector<ConvParams> down[5], up[4];  // conv_down_1..5, conv_up_5..2 (a, b)
  // Kernels balance their work over the thread count they are built for: one plan per count
  // (the concurrent branches run the U-Nets on one thread, the search's batch on all).
  struct Plan {
    memory input, output;  // the caller's tensors, handles set per call
    std::vector<Step> steps;
  };
  std::map<int, Plan> plans;
  memory input, output;  // of the plan being built
  std::vector<Step> steps;

  memory::desc any(int64_t c, int64_t h, int64_t w) const {
    return memory::desc({1, c, h, w}, type, Tag::any);
  }

  memory reorder_to(const memory& src, const memory::desc& want) {
    if (src.get_desc() == want) return src;
    memory dst(want, engine);
    steps.push_back({dnnl::reorder(src, dst), {{DNNL_ARG_FROM, src}, {DNNL_ARG_TO, dst}}});
    return dst;
  }

  // 3x3 same-padded convolution of `src` with weight[:, in_from : in_from + C_src]; with bias
  // into a new output, or (accumulate) summed into an existing one.
  memory conv(const memory& src, const ConvParams& p, int64_t in_from, memory* accumulate) {
    const memory::dims d = src.get_desc().dims();
    const int64_t ic = d[1], h = d[2], w = d[3], oc = p.weight.size(0);
    const torch::Tensor weight =
        p.weight.narrow(1, in_from, ic).contiguous();  // kept alive until reordered below
    const memory::desc bias_md =
        accumulate ? memory::desc() : memory::desc({oc}, Type::f32, Tag::a);
    // bf16: oneDNN's brgemm kernels would pick channels-last, for which its bf16 batch norm
    // has only a slow generic kernel (5x the convolutions' time); the 16-channel blocked layout
    // has jit kernels for both.
    const memory::desc dst_md =
        accumulate
            ? accumulate->get_desc()
            : memory::desc({1, oc, h, w}, type, type == Type::bf16 ? Tag::nChw16c : Tag::any);
    dnnl::primitive_attr attr;
    if (accumulate) {
      dnnl::post_ops ops;
      ops.append_sum(1.0f);
      attr.set_post_ops(ops);
    }
    const auto make = [&](const memory::desc& src_md) {
      const dnnl::convolution_forward::desc desc(
          dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct, src_md,
          memory::desc({oc, ic, 3, 3}, type, Tag::any), bias_md, dst_md, {1, 1}, {1, 1}, {1, 1});
      return dnnl::convolution_forward::primitive_desc(desc, attr, engine);
    };
    // Taking the activation in the layout it is in saves a reorder of it on every call (for
    // 8 channels oneDNN would rather read NCHW), unless only a reference kernel takes it so.
    dnnl::convolution_forward::primitive_desc pd;
    try {
      pd = make(src.get_desc());
      if (std::string(pd.impl_info_str()).find("ref") != std::string::npos)
        pd = make(any(ic, h, w));
    } catch (const dnnl::error&) {
      pd = make(any(ic, h, w));
    }
    const memory conv_src = reorder_to(src, pd.src_desc());
    memory user_weight({{oc, ic, 3, 3}, type, Tag::oihw}, engine, weight.data_ptr());
    memory weights(pd.weights_desc(), engine);
    dnnl::reorder(user_weight, weights).execute(stream, user_weight, weights);
    stream.wait();
    memory dst = accumulate ? *accumulate : memory(pd.dst_desc(), engine);
    std::unordered_map<int, memory> args{
        {DNNL_ARG_SRC, conv_src}, {DNNL_ARG_WEIGHTS, weights}, {DNNL_ARG_DST, dst}};
    if (!accumulate) {
      memory bias(bias_md, engine);
      std::memcpy(bias.get_data_handle(), p.bias.data_ptr(), sizeof(float) * oc);
      args[DNNL_ARG_BIAS] = bias;
    }
    steps.push_back({dnnl::convolution_forward(pd), std::move(args)});
    return dst;
  }

  // Instance norm (no affine, eps 1e-5) and ReLU in place: batch normalisation's statistics
  // over a batch of one image are the instance's.
  void norm_relu(const memory& data) {
    const dnnl::batch_normalization_forward::desc desc(dnnl::prop_kind::forward_training,
                                                       data.get_desc(), 1e-5f,
                                                       dnnl::normalization_flags::fuse_norm_relu);
    const dnnl::batch_normalization_forward::primitive_desc pd(desc, engine);
    steps.push_back({dnnl::batch_normalization_forward(pd),
                     {{DNNL_ARG_SRC, data},
                      {DNNL_ARG_DST, data},
                      {DNNL_ARG_MEAN, memory(pd.mean_desc(), engine)},
                      {DNNL_ARG_VARIANCE, memory(pd.variance_desc(), engine)},
                      {DNNL_ARG_WORKSPACE, memory(pd.workspace_desc(), engine)}}});
  }

  memory double_conv(const memory& src, const std::vector<ConvParams>& p) {
    const memory mid = conv(src, p[0], 0, nullptr);
    norm_relu(mid);
    const memory out = conv(mid, p[1], 0, nullptr);
    norm_relu(out);
    return out;
  }

  memory pool(const memory& src) {
    const memory::dims d = src.get_desc().dims();
    const dnnl::pooling_forward::desc desc(
        dnnl::prop_kind::forward_inference, dnnl::algorithm::pooling_max, src.get_desc(),
        any(d[1], d[2] / 2, d[3] / 2), {2, 2}, {2, 2}, {0, 0}, {0, 0});
    const dnnl::pooling_forward::primitive_desc pd(desc, engine);
    memory dst(pd.dst_desc(), engine);
    steps.push_back({dnnl::pooling_forward(pd), {{DNNL_ARG_SRC, src}, {DNNL_ARG_DST, dst}}});
    return dst;
  }

  // Nearest x2 upsampling of `coarse`, joined after `skip` and convolved: the first layer of an
  // up level, as conv(skip part of the weights) + conv(upsampled part) into one output.
  memory up_level(const memory& coarse, const memory& skip, const std::vector<ConvParams>& p) {
    const memory::dims d = coarse.get_desc().dims();
    const dnnl::resampling_forward::desc desc(dnnl::prop_kind::forward_inference,
                                              dnnl::algorithm::resampling_nearest, {2.0f, 2.0f},
                                              coarse.get_desc(), any(d[1], d[2] * 2, d[3] * 2));
    const dnnl::resampling_forward::primitive_desc pd(desc, engine);
    memory upsampled(pd.dst_desc(), engine);
    steps.push_back(
        {dnnl::resampling_forward(pd), {{DNNL_ARG_SRC, coarse}, {DNNL_ARG_DST, upsampled}}});
    memory mid = conv(skip, p[0], 0, nullptr);
    conv(upsampled, p[0], skip.get_desc().dims()[1], &mid);
    norm_relu(mid);
    const memory out = conv(mid, p[1], 0, nullptr);
    norm_relu(out);
    return out;
  }

  Plan& plan() {
    const int threads = omp_get_max_threads();
    if (auto it = plans.find(threads); it != plans.end()) return it->second;
    build();
    return plans[threads] = Plan{input, output, std::move(steps)};
  }

  void build() {
    steps.clear();
    input = memory({{1, 1, height, width}, type, Tag::nchw}, engine, nullptr);
    const memory d1 = double_conv(input, down[0]);
    const memory d2 = double_conv(pool(d1), down[1]);
    const memory d3 = double_conv(pool(d2), down[2]);
    const memory d4 = double_conv(pool(d3), down[3]);
    const memory d5 = double_conv(pool(d4), down[4]);
    memory u = up_level(d5, d4, up[0]);
    u = up_level(u, d3, up[1]);
    u = up_level(u, d2, up[2]);
    u = up_level(u, d1, up[3]);
    output = memory({u.get_desc().dims(), type, Tag::nchw}, engine, nullptr);
    steps.push_back({dnnl::reorder(u, output), {{DNNL_ARG_FROM, u}, {DNNL_ARG_TO, output}}});
  }
};

OneDnnUNet::OneDnnUNet(const UNetImpl& unet, int64_t height, int64_t width, torch::Dtype dtype)
    : impl_(std::make_unique<Impl>()) {
  if (height <= 0 || width <= 0 || height % 16 != 0 || width % 16 != 0)
    throw std::invalid_argument("OneDnnUNet: height and width must be positive multiples of 16");
  Impl& m = *impl_;
  m.dtype = dtype;
  m.type = dnnl_type(dtype);
  m.height = height;
  m.width = width;
  const DoubleConv downs[] = {unet.conv_down_1, unet.conv_down_2, unet.conv_down_3,
                              unet.conv_down_4, unet.conv_down_5};
  const DoubleConv ups[] = {unet.conv_up_5, unet.conv_up_4, unet.conv_up_3, unet.conv_up_2};
  torch::NoGradGuard no_grad;
  for (int i = 0; i < 5; ++i) m.down[i] = conv_params(downs[i], dtype);
  for (int i = 0; i < 4; ++i) m.up[i] = conv_params(ups[i], dtype);
  try {
    m.plan();
  } catch (const dnnl::error& e) {
    throw std::runtime_error(std::string("OneDnnUNet: oneDNN could not build a primitive: ") +
                             e.what());
  }
}

OneDnnUNet::~OneDnnUNet() = default;

bool OneDnnUNet::accepts(const torch::Tensor& x) const {
  const Impl& m = *impl_;
  return x.dim() == 4 && x.size(0) == 1 && x.size(1) == 1 && x.size(2) == m.height &&
         x.size(3) == m.width && x.scalar_type() == m.dtype && x.device().is_cpu();
}

torch::Tensor OneDnnUNet::forward(const torch::Tensor& x) {
  Impl& m = *impl_;
  if (!accepts(x))
    throw std::invalid_argument(
        "OneDnnUNet: input must be (1, 1, " + std::to_string(m.height) + ", " +
        std::to_string(m.width) + ") " + std::string(c10::toString(m.dtype)) + ", got " +
        std::string(c10::str(x.sizes())) + " " + std::string(c10::toString(x.scalar_type())));
  Impl::Plan& plan = m.plan();
  const torch::Tensor in = x.contiguous();
  torch::Tensor out = torch::empty({1, 8, m.height, m.width}, x.options());
  plan.input.set_data_handle(in.data_ptr());
  plan.output.set_data_handle(out.data_ptr());
  for (Step& step : plan.steps) step.primitive.execute(m.stream, step.args);
  m.stream.wait();
  return out;
}

}  // namespace rall::core::nn
