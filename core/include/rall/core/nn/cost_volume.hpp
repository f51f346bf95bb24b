#pragma once
// The difference tensor of RaLL's cost volume: for every candidate offset d on a grid,
// D[b, m] = E_r[b] - warp_m(E_l[b]), where warp_m(E_l) is the map embedding as it would look
// cropped at the candidate pose x̄ ⊞ d (paper Eq. 1) instead of at x̄.
//
// Embeddings are (N, 1, H, W) float32 (float64 also works) in the crop convention of
// map_crop.hpp: pixel (r, c) is the body point forward = (H/2 - (r + 0.5)) * res,
// left = (W/2 - (c + 0.5)) * res. Output pixel p of candidate d = (dx, dy, dθ) samples E_l at
// the x̄-frame point q = R(dθ) * (b(p) + (dx, dy)), i.e. at continuous pixel coordinates
// col_f = W/2 - q_left / res, row_f = H/2 - q_fwd / res (pixel centres at +0.5):
//   kNearest:  the pixel containing the point (what grid_sample "nearest" does up to ties);
//   kBilinear: interpolation between pixel centres (grid_sample "bilinear");
// both with align_corners = false and zeros outside the image.
//
// Two implementations with the same results (up to float rounding):
//   difference_reference: affine_grid + grid_sample + subtraction, as the official code does;
//   difference_fast: one fused, multithreaded pass with its own autograd backward.
#include <torch/torch.h>

#include <array>
#include <vector>

#include "rall/core/map_crop.hpp"

namespace rall::core::nn {

// Candidate offsets, one list per axis; candidate m = (i * ny + j) * ntheta + k is
// (dx_m[i], dy_m[j], dtheta_rad[k]) (x slowest, θ fastest).
struct OffsetGrid {
  std::vector<double> dx_m, dy_m, dtheta_rad;

  int64_t size() const {
    return static_cast<int64_t>(dx_m.size() * dy_m.size() * dtheta_rad.size());
  }
};

// `steps` evenly spaced values from -range to +range inclusive on every axis; steps == 1
// gives {0}. Throws std::invalid_argument for steps < 1 or a negative / non-finite range.
OffsetGrid make_offset_grid(double range_m, double range_rad, int steps);

// Candidate m's warp as the 2x3 matrix affine_grid takes (normalised coordinates,
// align_corners = false), row-major: {t00, t01, t02, t10, t11, t12}.
std::array<double, 6> candidate_theta(const OffsetGrid& grid, int64_t m, int64_t height,
                                      int64_t width, double res_m);

// Both return D as an (N, grid.size(), H, W) tensor of the inputs' dtype; gradients flow to
// both embeddings. They throw std::invalid_argument on inputs that are not 4-D (N, 1, H, W),
// differ in shape or dtype, are neither float32 nor float64, or live off the CPU (fast path),
// on an empty grid or a non-positive / non-finite res_m.
torch::Tensor difference_reference(const torch::Tensor& scan_feat, const torch::Tensor& map_feat,
                                   const OffsetGrid& grid, double res_m, Sampling sampling);
torch::Tensor difference_fast(const torch::Tensor& scan_feat, const torch::Tensor& map_feat,
                              const OffsetGrid& grid, double res_m, Sampling sampling);
torch::Tensor difference(const torch::Tensor& scan_feat, const torch::Tensor& map_feat,
                         const OffsetGrid& grid, double res_m, Sampling sampling, bool fast = true);

namespace detail {
// The shared argument checks; `who` prefixes the error messages.
void check_difference_inputs(const char* who, const torch::Tensor& scan_feat,
                             const torch::Tensor& map_feat, const OffsetGrid& grid, double res_m);
}  // namespace detail

}  // namespace rall::core::nn
