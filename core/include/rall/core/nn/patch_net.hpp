#pragma once
// Similarity networks over the difference tensor (N, n, H, W) -> difference vector (N, n).
//  PatchNet (appendix, Patch-Net): {conv(n, n, 4, 2, 1) + BN + ReLU} x 3, conv(n, n, 4, 1, 0) +
//   BN + ReLU on each 32 x 32 patch of a k x k division, averaged over the patches. While
//   training, batch norm uses the statistics of one sample's k^2 patches (samples are run one by
//   one); at inference, the running statistics.
//  WholeImageNet (appendix, the ablation without patches): log2(H) - 2 layers of conv(n, n, 4,
//   2, 1) + BN + ReLU, then conv(n, n, 4, 1, 0) + ReLU, so it works at 256 and 512 px.
// Parameter names: `net.<index>.*` (the model stores them under "patch_net.").
#include <torch/torch.h>

namespace rall::core::nn {

struct PatchNetImpl : torch::nn::Module {
  PatchNetImpl(int64_t candidates, int64_t patch_grid);
  torch::Tensor forward(const torch::Tensor& difference);
  torch::Tensor patches_of(const torch::Tensor& sample_difference) const;  // (k^2, n, 32, 32)
  // Inference from the first layer's output on, for a first layer run elsewhere (the int8
  // one): (N k^2, n, 16, 16) after conv + batch norm + ReLU -> (N, n) scores.
  torch::Tensor forward_after_first_layer(const torch::Tensor& first_layer_out);

  // A starting point for training (instead of the default random one): every convolution
  // averages its own candidate's channel (no weights between candidates; training adds them), so
  // the network scores each candidate by its own part of the difference tensor alone, as the
  // mean-absolute-difference baseline does. Call zero_threshold_batch_norm() once the batch-norm
  // statistics are set.
  void init_as_mismatch_detector();
  // Sets each batch norm's shift so that it maps 0 to 0 (beta = gamma mean / std): the first
  // ReLU then rectifies the signed difference itself, and the later ones, fed non-negative
  // values, pass them through, so the score grows with the candidate's mismatch.
  // Also gives every candidate the same statistics (their means over the candidates).
  void zero_threshold_batch_norm();
  // Multiplies the scores by `factor` (the last batch norm's scale and shift; after
  // zero_threshold_batch_norm the scores are proportional to that scale): the softmin's
  // temperature.
  void scale_scores(double factor);

  int64_t candidates, patch_grid;
  // Training with batch-norm statistics: per sample (each sample's patches a batch of their
  // own) or over every patch of the batch.
  bool per_sample_statistics = true;
  // Without gradients, cut the patches with gather_patches (one pass, straight into the
  // channels-last layout and the weights' dtype) instead of reshape + cat + contiguous (three
  // copies). Same values. Set by nn::InferenceNet.
  bool fused_gather = false;
  torch::nn::Sequential net{nullptr};
};
TORCH_MODULE(PatchNet);

// The k x k division of D (N, n, H, W), fp32 contiguous, as the patch network's input: a
// (N k^2, n, H/k, W/k) tensor of `dtype` (fp32 or bf16) in channels-last memory, patch
// b k^2 + i k + j holding rows i H/k.. and columns j W/k.. of sample b.
torch::Tensor gather_patches(const torch::Tensor& difference, int64_t k, torch::Dtype dtype);

struct WholeImageNetImpl : torch::nn::Module {
  WholeImageNetImpl(int64_t candidates, int64_t image_px);
  torch::Tensor forward(const torch::Tensor& difference);

  int64_t candidates;
  torch::nn::Sequential net{nullptr};
};
TORCH_MODULE(WholeImageNet);

}  // namespace rall::core::nn
