// The reference difference tensor: affine_grid + grid_sample + subtraction, LibTorch ops only.
#include <cstddef>
#include <list>
#include <mutex>

#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {
namespace {

struct GridKey {
  std::vector<double> dx_m, dy_m, dtheta_rad;
  int64_t height = 0, width = 0;
  double res_m = 0.0;
  torch::ScalarType dtype = torch::kFloat32;

  bool operator==(const GridKey& o) const {
    return dx_m == o.dx_m && dy_m == o.dy_m && dtheta_rad == o.dtheta_rad && height == o.height &&
           width == o.width && res_m == o.res_m && dtype == o.dtype;
  }
};

// Computed in double and rounded once, so the reference carries no more float error than
// grid_sample's own coordinate arithmetic.
torch::Tensor build_sampling_grid(const GridKey& key) {
  const OffsetGrid grid{key.dx_m, key.dy_m, key.dtheta_rad};
  const int64_t n = grid.size();
  torch::Tensor theta = torch::empty({n, 2, 3}, torch::kFloat64);
  auto acc = theta.accessor<double, 3>();
  for (int64_t m = 0; m < n; ++m) {
    const auto t = candidate_theta(grid, m, key.height, key.width, key.res_m);
    for (int i = 0; i < 6; ++i) acc[m][i / 3][i % 3] = t[i];
  }
  namespace F = torch::nn::functional;
  return F::affine_grid(theta, {n, 1, key.height, key.width}, /*align_corners=*/false)
      .to(key.dtype);
}

// The last few grids, as a training or tracking loop reuses one grid for every frame. An
// (n, H, W, 2) grid is big (343 candidates at 512 x 512: 720 MB), hence the byte budget.
class GridCache {
 public:
  torch::Tensor get(const GridKey& key) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if (it->first == key) {
        entries_.splice(entries_.begin(), entries_, it);
        return it->second;
      }
    }
    torch::Tensor g = build_sampling_grid(key);
    const size_t bytes = g.numel() * g.element_size();
    if (bytes > kMaxBytes) return g;
    while (!entries_.empty() && (entries_.size() >= kMaxEntries || bytes_ + bytes > kMaxBytes)) {
      bytes_ -= entries_.back().second.numel() * entries_.back().second.element_size();
      entries_.pop_back();
    }
    entries_.emplace_front(key, g);
    bytes_ += bytes;
    return g;
  }

 private:
  static constexpr size_t kMaxEntries = 4;
  static constexpr size_t kMaxBytes = size_t{1} << 30;
  std::mutex mutex_;
  std::list<std::pair<GridKey, torch::Tensor>> entries_;
  size_t bytes_ = 0;
};

GridCache& grid_cache() {
  static GridCache cache;
  return cache;
}

}  // namespace

torch::Tensor difference_reference(const torch::Tensor& scan_feat, const torch::Tensor& map_feat,
                                   const OffsetGrid& grid, double res_m, Sampling sampling) {
  detail::check_difference_inputs("difference_reference", scan_feat, map_feat, grid, res_m);
  const int64_t batch = map_feat.size(0), height = map_feat.size(2), width = map_feat.size(3);
  const int64_t n = grid.size();
  const torch::Tensor sampling_grid = grid_cache().get(
      {grid.dx_m, grid.dy_m, grid.dtheta_rad, height, width, res_m, map_feat.scalar_type()});

  // The batch rides in grid_sample's channels so that one call covers every candidate of every
  // sample with no copy of the map: input (n, N, H, W) is an expanded view.
  const torch::Tensor input =
      map_feat.contiguous().view({1, batch, height, width}).expand({n, batch, height, width});
  namespace F = torch::nn::functional;
  auto options = F::GridSampleFuncOptions().padding_mode(torch::kZeros).align_corners(false);
  if (sampling == Sampling::kNearest) {
    options.mode(torch::kNearest);
  } else {
    options.mode(torch::kBilinear);
  }
  const torch::Tensor warped = F::grid_sample(input, sampling_grid, options);  // (n, N, H, W)
  return (scan_feat - warped.permute({1, 0, 2, 3})).contiguous();
}

}  // namespace rall::core::nn
