#include "rall/core/nn/inference_net.hpp"

#include "rall/core/nn/onednn_int8_patch.hpp"
#include "rall/core/nn/onednn_unet.hpp"

#include <ATen/Parallel.h>
#include <omp.h>

#include <exception>
#include <thread>

namespace rall::core::nn {

namespace {

// Runs f with this thread's OpenMP team at one thread. ATen sets a thread's team size on the
// thread's first parallel region (lazy_init_num_threads), so that must come first.
template <typename F>
void on_one_thread(F&& f) {
  at::internal::lazy_init_num_threads();
  const int before = omp_get_max_threads();
  omp_set_num_threads(1);
  try {
    f();
  } catch (...) {
    omp_set_num_threads(before);
    throw;
  }
  omp_set_num_threads(before);
}

}  // namespace

InferenceNet::InferenceNet(RallNet net, InferenceOptions options)
    : net_(std::move(net)), options_(options) {
  net_->eval();
  for (UNet* unet :
       {&net_->embedding->radar_nn, &net_->embedding->lidar_nn, &net_->embedding->radar_pre_nn})
    if (*unet) (*unet)->strided_max_pool = true;
  if (net_->patch_net) net_->patch_net->fused_gather = true;
  if (options_.precision == Precision::kBf16) {
    compute_dtype_ = torch::kBFloat16;
    net_->to(compute_dtype_);
  }
  conv_kernels_ = "libtorch";
  if (options_.conv_kernel != ConvKernel::kOneDnn &&
      options_.conv_kernel != ConvKernel::kOneDnnInt8)
    return;
  const int64_t s = net_->config.image_px;
  try {
    for (UNet* unet :
         {&net_->embedding->radar_nn, &net_->embedding->lidar_nn, &net_->embedding->radar_pre_nn})
      if (*unet) (*unet)->onednn = std::make_shared<OneDnnUNet>(**unet, s, s, compute_dtype_);
    conv_kernels_ = "onednn";
  } catch (const std::runtime_error& e) {
    for (UNet* unet :
         {&net_->embedding->radar_nn, &net_->embedding->lidar_nn, &net_->embedding->radar_pre_nn})
      if (*unet) (*unet)->onednn.reset();
    conv_kernels_ = std::string("libtorch (onednn unavailable: ") + e.what() + ")";
    return;
  }
  if (options_.conv_kernel != ConvKernel::kOneDnnInt8 || !net_->patch_net) return;
  try {
    const int64_t k = net_->config.patch_grid;
    int8_patch_layer_ =
        std::make_shared<OneDnnInt8PatchLayer>(*net_->patch_net, k * k, compute_dtype_);
    conv_kernels_ = "onednn_int8";
  } catch (const std::runtime_error& e) {
    conv_kernels_ = std::string("onednn (int8 patch layer unavailable: ") + e.what() + ")";
  }
}

torch::Tensor InferenceNet::to_compute(const torch::Tensor& t) const {
  return t.scalar_type() == compute_dtype_ ? t : t.to(compute_dtype_);
}

torch::Tensor InferenceNet::embed_scan(const torch::Tensor& scan) {
  return net_->embedding->embed_scan(to_compute(scan)).to(torch::kFloat32);
}

torch::Tensor InferenceNet::embed_map(const torch::Tensor& map) {
  return net_->embedding->embed_map(to_compute(map)).to(torch::kFloat32);
}

std::pair<torch::Tensor, torch::Tensor> InferenceNet::embed(const torch::Tensor& scan,
                                                            const torch::Tensor& map) {
  if (!options_.concurrent_branches || at::get_num_threads() < 2)
    return {embed_scan(scan), embed_map(map)};
  torch::Tensor scan_feature, map_feature;
  std::exception_ptr scan_error;
  const bool grad = torch::GradMode::is_enabled();
  std::thread scan_branch([&] {
    try {
      torch::AutoGradMode mode(grad);  // grad mode is per thread
      on_one_thread([&] { scan_feature = embed_scan(scan); });
    } catch (...) {
      scan_error = std::current_exception();
    }
  });
  try {
    on_one_thread([&] { map_feature = embed_map(map); });
  } catch (...) {
    scan_branch.join();
    throw;
  }
  scan_branch.join();
  if (scan_error) std::rethrow_exception(scan_error);
  return {scan_feature, map_feature};
}

torch::Tensor InferenceNet::difference(const torch::Tensor& scan_feature,
                                       const torch::Tensor& map_feature) {
  return net_->difference_of_features(scan_feature, map_feature);
}

torch::Tensor InferenceNet::similarity(const torch::Tensor& d, float bound) {
  if (int8_patch_layer_ && int8_patch_layer_->accepts(d) &&
      !(torch::GradMode::is_enabled() && d.requires_grad())) {
    if (bound <= 0.0f) bound = d.abs().max().item<float>();
    return net_->patch_net->forward_after_first_layer(int8_patch_layer_->forward(d, bound))
        .to(torch::kFloat32);
  }
  // The patch network converts while it cuts the patches.
  return net_->similarity(net_->patch_net ? d : to_compute(d)).to(torch::kFloat32);
}

float InferenceNet::similarity_bound(const torch::Tensor& scan_feature,
                                     const torch::Tensor& map_feature) const {
  return int8_patch_layer_ ? difference_bound(scan_feature, map_feature) : 0.0f;
}

OffsetDistribution InferenceNet::forward(const torch::Tensor& scan, const torch::Tensor& map) {
  const auto [scan_feature, map_feature] = embed(scan, map);
  return distribution_from_differences(
      similarity(difference(scan_feature, map_feature),
                 similarity_bound(scan_feature, map_feature)),
      grid());
}

}  // namespace rall::core::nn
