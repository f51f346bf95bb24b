#include "onednn_conv_layer.hpp"

#include <memory>
#include <oneapi/dnnl/dnnl.hpp>
#include <unordered_map>
#include <vector>

namespace rall::bench {

namespace {

using dnnl::memory;
using Tag = memory::format_tag;

struct Layer {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  std::vector<std::pair<dnnl::primitive, std::unordered_map<int, memory>>> steps;
  memory dst;
  int64_t dst_elements = 0;
  torch::Dtype dtype = torch::kFloat32;
};

// A memory of `desc` holding the values of `t` (any shape with the same element count).
memory filled(Layer& l, const memory::desc& desc, const torch::Tensor& t,
              const memory::desc& plain) {
  memory user(plain, l.engine, t.data_ptr());
  memory m(desc, l.engine);
  dnnl::reorder(user, m).execute(l.stream, user, m);
  l.stream.wait();
  return m;
}

}  // namespace

std::function<torch::Tensor()> make_onednn_layer(const ConvLayerShape& shape, torch::Dtype dtype) {
  auto l = std::make_shared<Layer>();
  l->dtype = dtype;
  const memory::data_type type =
      dtype == torch::kBFloat16 ? memory::data_type::bf16 : memory::data_type::f32;
  const int64_t o = shape.out_height();
  const memory::dims src_dims{shape.batch, shape.in, shape.height, shape.height};
  const memory::dims wei_dims{shape.out, shape.in, shape.kernel, shape.kernel};
  const memory::dims dst_dims{shape.batch, shape.out, o, o};
  const bool norm = shape.post == PostOp::kInstanceNormRelu;
  const Tag dst_tag = norm && type == memory::data_type::bf16 ? Tag::nChw16c : Tag::any;
  dnnl::primitive_attr attr;
  if (!norm) {
    dnnl::post_ops ops;
    ops.append_eltwise(1.0f,
                       shape.post == PostOp::kSigmoid ? dnnl::algorithm::eltwise_logistic
                                                      : dnnl::algorithm::eltwise_relu,
                       0.0f, 0.0f);
    attr.set_post_ops(ops);
  }
  const dnnl::convolution_forward::desc desc(
      dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct,
      memory::desc(src_dims, type, Tag::any), memory::desc(wei_dims, type, Tag::any),
      memory::desc({shape.out}, memory::data_type::f32, Tag::a),
      memory::desc(dst_dims, type, dst_tag), {shape.stride, shape.stride},
      {shape.padding, shape.padding}, {shape.padding, shape.padding});
  const dnnl::convolution_forward::primitive_desc pd(desc, attr, l->engine);
  const torch::Tensor x =
      torch::rand({shape.batch, shape.in, shape.height, shape.height}).to(dtype);
  const torch::Tensor w = (torch::randn(wei_dims) * 0.1).to(dtype);
  const torch::Tensor b = torch::randn({shape.out});
  const memory src = filled(*l, pd.src_desc(), x, memory::desc(src_dims, type, Tag::nchw));
  const memory weights = filled(*l, pd.weights_desc(), w, memory::desc(wei_dims, type, Tag::oihw));
  const memory bias = filled(*l, memory::desc({shape.out}, memory::data_type::f32, Tag::a), b,
                             memory::desc({shape.out}, memory::data_type::f32, Tag::a));
  l->dst = memory(pd.dst_desc(), l->engine);
  l->dst_elements =
      static_cast<int64_t>(pd.dst_desc().get_size()) / (type == memory::data_type::bf16 ? 2 : 4);
  l->steps.push_back({dnnl::convolution_forward(pd),
                      {{DNNL_ARG_SRC, src},
                       {DNNL_ARG_WEIGHTS, weights},
                       {DNNL_ARG_BIAS, bias},
                       {DNNL_ARG_DST, l->dst}}});
  if (norm) {
    const dnnl::batch_normalization_forward::desc bn(dnnl::prop_kind::forward_training,
                                                     pd.dst_desc(), 1e-5f,
                                                     dnnl::normalization_flags::fuse_norm_relu);
    const dnnl::batch_normalization_forward::primitive_desc bn_pd(bn, l->engine);
    l->steps.push_back({dnnl::batch_normalization_forward(bn_pd),
                        {{DNNL_ARG_SRC, l->dst},
                         {DNNL_ARG_DST, l->dst},
                         {DNNL_ARG_MEAN, memory(bn_pd.mean_desc(), l->engine)},
                         {DNNL_ARG_VARIANCE, memory(bn_pd.variance_desc(), l->engine)},
                         {DNNL_ARG_WORKSPACE, memory(bn_pd.workspace_desc(), l->engine)}}});
  }
  return [l] {
    for (auto& [primitive, args] : l->steps) primitive.execute(l->stream, args);
    l->stream.wait();
    return torch::from_blob(l->dst.get_data_handle(), {l->dst_elements},
                            torch::TensorOptions().dtype(l->dtype));
  };
}

}  // namespace rall::bench
