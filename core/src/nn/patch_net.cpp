#include "rall/core/nn/patch_net.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rall::core::nn {

namespace {

using namespace torch::nn;

void add_down_layer(Sequential& seq, int64_t n, bool batch_norm) {
  seq->push_back(Conv2d(Conv2dOptions(n, n, 4).stride(2).padding(1)));
  if (batch_norm) seq->push_back(BatchNorm2d(BatchNorm2dOptions(n)));
  seq->push_back(ReLU());
}

void check_difference(const torch::Tensor& d, int64_t candidates, int64_t size_multiple) {
  if (d.dim() != 4 || d.size(1) != candidates || d.size(2) % size_multiple != 0 ||
      d.size(3) % size_multiple != 0) {
    throw std::invalid_argument("difference tensor must be (N, " + std::to_string(candidates) +
                                ", H, W) with H, W multiples of " + std::to_string(size_multiple) +
                                ", got " + std::string(c10::str(d.sizes())));
  }
}

}  // namespace

PatchNetImpl::PatchNetImpl(int64_t candidates_, int64_t patch_grid_)
    : candidates(candidates_), patch_grid(patch_grid_) {
  Sequential seq;
  for (int i = 0; i < 3; ++i) add_down_layer(seq, candidates, true);
  seq->push_back(Conv2d(Conv2dOptions(candidates, candidates, 4)));
  seq->push_back(BatchNorm2d(BatchNorm2dOptions(candidates)));
  seq->push_back(ReLU());
  net = register_module("net", seq);
  // Channels-last (NHWC) lets oneDNN run these n-to-n convolutions about twice as fast as the
  // default layout (171 -> 89 ms for the quick preset's 64 patches x 125 candidates, 2 threads).
  for (auto& p : net->parameters())
    if (p.dim() == 4) p.set_data(p.contiguous(torch::MemoryFormat::ChannelsLast));
}

void PatchNetImpl::init_as_mismatch_detector() {
  torch::NoGradGuard no_grad;
  for (const auto& m : net->modules(/*include_self=*/false)) {
    auto* conv = m->as<Conv2d>();
    if (!conv) continue;
    torch::Tensor& w = conv->weight;
    const double taps = static_cast<double>(w.size(2) * w.size(3));
    w.zero_();
    const torch::Tensor eye =
        torch::eye(candidates, w.options()).view({candidates, candidates, 1, 1});
    w.add_(eye * (1.0 / taps));
    if (conv->bias.defined()) conv->bias.zero_();
  }
}

void PatchNetImpl::zero_threshold_batch_norm() {
  torch::NoGradGuard no_grad;
  for (const auto& m : net->modules(/*include_self=*/false)) {
    auto* bn = m->as<BatchNorm2d>();
    if (!bn) continue;
    // One mean and variance for every candidate: per-candidate statistics would rescale each
    // candidate's score differently and favour some candidates whatever the input.
    bn->running_mean.fill_(bn->running_mean.mean().item<double>());
    bn->running_var.fill_(bn->running_var.mean().item<double>());
    const torch::Tensor std = (bn->running_var + bn->options.eps()).sqrt();
    bn->bias.copy_(bn->weight * bn->running_mean / std);
  }
}

void PatchNetImpl::scale_scores(double factor) {
  torch::NoGradGuard no_grad;
  torch::nn::BatchNorm2dImpl* last = nullptr;
  for (const auto& m : net->modules(/*include_self=*/false))
    if (auto* bn = m->as<BatchNorm2d>()) last = bn;
  last->weight.mul_(factor);
  last->bias.mul_(factor);
}

torch::Tensor PatchNetImpl::patches_of(const torch::Tensor& d) const {
  const int64_t k = patch_grid, n = d.size(0), p = d.size(1) / k;
  return d.reshape({n, k, p, k, p}).permute({1, 3, 0, 2, 4}).reshape({k * k, n, p, p});
}

torch::Tensor PatchNetImpl::forward(const torch::Tensor& difference) {
  check_difference(difference, candidates, patch_grid);
  const int64_t p = difference.size(2) / patch_grid;
  if (p != 32 || difference.size(3) / patch_grid != 32) {
    throw std::invalid_argument("patch network needs 32 x 32 patches; the " +
                                std::to_string(patch_grid) + " x " + std::to_string(patch_grid) +
                                " division of " + std::string(c10::str(difference.sizes())) +
                                " gives " + std::to_string(p));
  }
  std::vector<torch::Tensor> scores;
  scores.reserve(static_cast<std::size_t>(difference.size(0)));
  if (is_training() && per_sample_statistics) {
    for (int64_t b = 0; b < difference.size(0); ++b) {
      const torch::Tensor patches =
          patches_of(difference[b]).contiguous(torch::MemoryFormat::ChannelsLast);
      const torch::Tensor out = net->forward(patches);  // (k^2, n, 1, 1)
      scores.push_back(out.mean(0).flatten());
    }
    return torch::stack(scores);
  }
  const int64_t batch = difference.size(0), k2 = patch_grid * patch_grid;
  if (fused_gather && !(torch::GradMode::is_enabled() && difference.requires_grad())) {
    const torch::Dtype dtype = net->parameters().front().scalar_type();
    const torch::Tensor out =
        net->forward(gather_patches(difference.contiguous(), patch_grid, dtype));
    return out.reshape({batch, k2, candidates}).mean(1);
  }
  std::vector<torch::Tensor> all;
  for (int64_t b = 0; b < batch; ++b) all.push_back(patches_of(difference[b]));
  const torch::Tensor out =
      net->forward(torch::cat(all).contiguous(torch::MemoryFormat::ChannelsLast));
  return out.reshape({batch, k2, candidates}).mean(1);
}

torch::Tensor PatchNetImpl::forward_after_first_layer(const torch::Tensor& first_layer_out) {
  const int64_t k2 = patch_grid * patch_grid;
  if (first_layer_out.dim() != 4 || first_layer_out.size(0) % k2 != 0 ||
      first_layer_out.size(1) != candidates)
    throw std::invalid_argument("patch network: the first layer's output must be (N " +
                                std::to_string(k2) + ", " + std::to_string(candidates) +
                                ", 16, 16), got " + std::string(c10::str(first_layer_out.sizes())));
  torch::Tensor x = first_layer_out;
  for (std::size_t i = 3; i < net->size(); ++i) {  // 0-2: the first conv, batch norm, ReLU
    const std::shared_ptr<torch::nn::Module> m = net->ptr(i);
    if (auto* conv = m->as<Conv2d>())
      x = conv->forward(x);
    else if (auto* bn = m->as<BatchNorm2d>())
      x = bn->forward(x);
    else if (auto* relu = m->as<ReLU>())
      x = relu->forward(x);
    else
      throw std::logic_error("patch network: unexpected module " + std::to_string(i));
  }
  return x.reshape({first_layer_out.size(0) / k2, k2, candidates}).mean(1);
}

WholeImageNetImpl::WholeImageNetImpl(int64_t candidates_, int64_t image_px)
    : candidates(candidates_) {
  const int layers = static_cast<int>(std::lround(std::log2(static_cast<double>(image_px)))) - 2;
  if (layers < 1 || (int64_t{4} << layers) != image_px) {
    throw std::invalid_argument("whole-image network needs a power-of-two size >= 8, got " +
                                std::to_string(image_px));
  }
  Sequential seq;
  for (int i = 0; i < layers; ++i) add_down_layer(seq, candidates, true);
  seq->push_back(Conv2d(Conv2dOptions(candidates, candidates, 4)));
  seq->push_back(ReLU());
  net = register_module("net", seq);
}

torch::Tensor WholeImageNetImpl::forward(const torch::Tensor& difference) {
  check_difference(difference, candidates, 1);
  return net->forward(difference).flatten(1);  // (N, n)
}

}  // namespace rall::core::nn
