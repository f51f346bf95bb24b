// The candidate grid, its warps in normalised coordinates, the input checks and the dispatch.
#include <cmath>
#include <stdexcept>
#include <string>

#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {
namespace {

std::string shape_of(const torch::Tensor& t) {
  std::string s = "(";
  for (int64_t d = 0; d < t.dim(); ++d) s += (d ? ", " : "") + std::to_string(t.size(d));
  return s + ")";
}

void check_embedding(const char* who, const char* name, const torch::Tensor& t) {
  const std::string prefix = std::string(who) + ": " + name;
  if (!t.defined()) throw std::invalid_argument(prefix + " is undefined");
  if (t.dim() != 4 || t.size(1) != 1) {
    throw std::invalid_argument(prefix + " must have shape (N, 1, H, W), got " + shape_of(t));
  }
  if (t.size(0) < 1 || t.size(2) < 1 || t.size(3) < 1) {
    throw std::invalid_argument(prefix + " must be non-empty (N, 1, H, W), got " + shape_of(t));
  }
  if (t.scalar_type() != torch::kFloat32 && t.scalar_type() != torch::kFloat64) {
    throw std::invalid_argument(prefix + " must be float32 or float64, got dtype " +
                                std::string(c10::toString(t.scalar_type())));
  }
}

}  // namespace

OffsetGrid make_offset_grid(double range_m, double range_rad, int steps) {
  if (steps < 1) {
    throw std::invalid_argument("make_offset_grid: steps must be >= 1, got " +
                                std::to_string(steps));
  }
  if (!std::isfinite(range_m) || !std::isfinite(range_rad) || range_m < 0.0 || range_rad < 0.0) {
    throw std::invalid_argument("make_offset_grid: ranges must be finite and >= 0");
  }
  const auto axis = [steps](double range) {
    std::vector<double> v(static_cast<size_t>(steps), 0.0);
    if (steps == 1) return v;
    for (int i = 0; i < steps; ++i) v[i] = -range + 2.0 * range * i / (steps - 1);
    v[steps - 1] = range;               // exact end points
    if (steps % 2) v[steps / 2] = 0.0;  // and an exact zero candidate
    return v;
  };
  return OffsetGrid{axis(range_m), axis(range_m), axis(range_rad)};
}

// Derivation. Output pixel (r, c) has normalised coordinates (align_corners = false)
//   x_o = (2c + 1) / W - 1,  y_o = (2r + 1) / H - 1,
// so its body point is b = (f, l) = (-h * y_o, -a * x_o) with h = H res / 2, a = W res / 2.
// The candidate pose seen from x̄ is x̄⁻¹ ⊕ (x̄ ⊞ d) = (R(dθ) (dx, dy), dθ), so b in the
// candidate frame is q = R(dθ) (b + (dx, dy)) in x̄'s frame:
//   q_f = cos(dθ) (f + dx) - sin(dθ) (l + dy),  q_l = sin(dθ) (f + dx) + cos(dθ) (l + dy).
// E_l's pixel coordinates of q are col_f = W/2 - q_l / res, row_f = H/2 - q_f / res, i.e.
// normalised x_n = -q_l / a, y_n = -q_f / h. Substituting:
//   x_n =  cos(dθ) x_o + sin(dθ) (H/W) y_o - (sin(dθ) dx + cos(dθ) dy) / a
//   y_n = -sin(dθ) (W/H) x_o + cos(dθ) y_o - (cos(dθ) dx - sin(dθ) dy) / h
// (The official code's matrix has the same linear part for square images but the untransformed
// translation (-dy / a, -dx / h), i.e. it warps by x̄ ⊕ d rather than Eq. 1's x̄ ⊞ d.)
std::array<double, 6> candidate_theta(const OffsetGrid& grid, int64_t m, int64_t height,
                                      int64_t width, double res_m) {
  const int64_t ny = static_cast<int64_t>(grid.dy_m.size());
  const int64_t nt = static_cast<int64_t>(grid.dtheta_rad.size());
  const double dx = grid.dx_m[m / (ny * nt)];
  const double dy = grid.dy_m[(m / nt) % ny];
  const double dt = grid.dtheta_rad[m % nt];
  const double c = std::cos(dt), s = std::sin(dt);
  const double h = 0.5 * height * res_m, a = 0.5 * width * res_m;
  const double hw = static_cast<double>(height) / width;
  return {c, s * hw, -(s * dx + c * dy) / a, -s / hw, c, -(c * dx - s * dy) / h};
}

namespace detail {

void check_difference_inputs(const char* who, const torch::Tensor& scan_feat,
                             const torch::Tensor& map_feat, const OffsetGrid& grid, double res_m) {
  check_embedding(who, "scan_feat", scan_feat);
  check_embedding(who, "map_feat", map_feat);
  if (scan_feat.sizes() != map_feat.sizes()) {
    throw std::invalid_argument(std::string(who) + ": map_feat must have scan_feat's shape " +
                                shape_of(scan_feat) + ", got " + shape_of(map_feat));
  }
  if (scan_feat.scalar_type() != map_feat.scalar_type()) {
    throw std::invalid_argument(std::string(who) + ": scan_feat and map_feat dtypes differ");
  }
  if (grid.size() == 0) throw std::invalid_argument(std::string(who) + ": the grid is empty");
  if (!std::isfinite(res_m) || res_m <= 0.0) {
    throw std::invalid_argument(std::string(who) + ": res_m must be finite and > 0, got " +
                                std::to_string(res_m));
  }
}

}  // namespace detail

torch::Tensor difference(const torch::Tensor& scan_feat, const torch::Tensor& map_feat,
                         const OffsetGrid& grid, double res_m, Sampling sampling, bool fast) {
  return fast ? difference_fast(scan_feat, map_feat, grid, res_m, sampling)
              : difference_reference(scan_feat, map_feat, grid, res_m, sampling);
}

}  // namespace rall::core::nn
