// The fused difference tensor: warp and subtract in one pass, with its own backward.
//
// Every candidate's warp is an affine map of pixel indices (see pixel_warps), so along an
// output row the sample point moves by a constant step. Per row we solve for the span of
// columns whose sample lies inside E_l; outside it D is E_r itself, inside it the loop has no
// branches (the clamps only guard against the span's rounding) and GCC vectorises it.
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {
namespace {

// Candidate m samples E_l for output pixel (r, c) at continuous pixel coordinates
//   col_f = col0 + c * col_dc + r * col_dr,  row_f = row0 + c * row_dc + r * row_dr
// (pixel centres at +0.5). With u = c + 0.5 - W/2, v = r + 0.5 - H/2, t = (dx, dy) / res,
// the derivation in cost_volume_grid.cpp gives, in pixels,
//   col_f = W/2 + cos u + sin v - sin t_x - cos t_y,
//   row_f = H/2 - sin u + cos v - cos t_x + sin t_y.
enum Warp { kCol0, kColDc, kColDr, kRow0, kRowDc, kRowDr, kWarpSize };

torch::Tensor pixel_warps(const OffsetGrid& grid, int64_t height, int64_t width, double res) {
  const int64_t n = grid.size();
  const int64_t ny = static_cast<int64_t>(grid.dy_m.size());
  const int64_t nt = static_cast<int64_t>(grid.dtheta_rad.size());
  torch::Tensor warps = torch::empty({n, kWarpSize}, torch::kFloat64);
  double* w = warps.data_ptr<double>();
  const double hw = 0.5 * width, hh = 0.5 * height;
  for (int64_t m = 0; m < n; ++m, w += kWarpSize) {
    const double tx = grid.dx_m[m / (ny * nt)] / res, ty = grid.dy_m[(m / nt) % ny] / res;
    const double dt = grid.dtheta_rad[m % nt];
    // Exact zero for dθ == 0, which selects the axis-aligned kernels.
    const double s = dt == 0.0 ? 0.0 : std::sin(dt), c = dt == 0.0 ? 1.0 : std::cos(dt);
    w[kCol0] = hw + c * (0.5 - hw) + s * (0.5 - hh) - s * tx - c * ty;
    w[kColDc] = c;
    w[kColDr] = s;
    w[kRow0] = hh - s * (0.5 - hw) + c * (0.5 - hh) - c * tx + s * ty;
    w[kRowDc] = -s;
    w[kRowDr] = c;
  }
  return warps;
}

// Integer c in [0, n) with lo <= x0 + c * d < hi, solved in double; callers refine the ends.
std::pair<int, int> solve_span(double x0, double d, double lo, double hi, int n) {
  if (d == 0.0) return (x0 >= lo && x0 < hi) ? std::pair{0, n} : std::pair{0, 0};
  const double a = (lo - x0) / d, b = (hi - x0) / d;
  double first = d > 0.0 ? std::ceil(a) : std::floor(b) + 1.0;
  double last = d > 0.0 ? std::ceil(b) : std::floor(a) + 1.0;
  first = std::clamp(first, 0.0, static_cast<double>(n));
  last = std::clamp(last, first, static_cast<double>(n));
  return {static_cast<int>(first), static_cast<int>(last)};
}

// One output row's sample points x(c) = x0 + c * dx, y(c) = y0 + c * dy, in the arithmetic
// (scalar_t) the loops use, and the column span where they are inside [lo, hi_x) x [lo, hi_y).
template <typename scalar_t>
struct RowSpan {
  scalar_t x0, dx, y0, dy;
  int first, last;
};

template <typename scalar_t>
RowSpan<scalar_t> row_span(const double* w, int r, int width, double lo, double hi_x,
                           double hi_y, double shift) {
  const double x0 = w[kCol0] + r * w[kColDr] - shift, y0 = w[kRow0] + r * w[kRowDr] - shift;
  RowSpan<scalar_t> s{static_cast<scalar_t>(x0), static_cast<scalar_t>(w[kColDc]),
                      static_cast<scalar_t>(y0), static_cast<scalar_t>(w[kRowDc]), 0, 0};
  const auto [fx, lx] = solve_span(x0, w[kColDc], lo, hi_x, width);
  const auto [fy, ly] = solve_span(y0, w[kRowDc], lo, hi_y, width);
  s.first = std::max(fx, fy);
  s.last = std::max(s.first, std::min(lx, ly));
  const auto inside = [&](int c) {
    const scalar_t x = s.x0 + static_cast<scalar_t>(c) * s.dx;
    const scalar_t y = s.y0 + static_cast<scalar_t>(c) * s.dy;
    return x >= lo && x < hi_x && y >= lo && y < hi_y;
  };
  while (s.first < s.last && !inside(s.first)) ++s.first;
  while (s.last > s.first && !inside(s.last - 1)) --s.last;
  if (s.first < s.last) {
    while (s.first > 0 && inside(s.first - 1)) --s.first;
    while (s.last < width && inside(s.last)) ++s.last;
  }
  return s;
}

template <typename scalar_t>
void copy_outside(const scalar_t* er, scalar_t* out, int first, int last, int width) {
  std::copy(er, er + first, out);
  std::copy(er + last, er + width, out + last);
}

// Nearest: the pixel containing the sample point, floor(col_f), floor(row_f).
template <typename scalar_t>
void nearest_row(const double* w, int r, int height, int width, const scalar_t* er,
                 const scalar_t* el, scalar_t* out) {
  if (w[kColDr] == 0.0) {  // dθ == 0: one source row, columns shifted by a whole pixel
    const double y = w[kRow0] + r * w[kRowDr];
    const int shift = static_cast<int>(std::floor(w[kCol0]));
    const int first = std::clamp(-shift, 0, width), last = std::clamp(width - shift, first, width);
    if (!(y >= 0.0 && y < height) || first == last) {
      std::copy(er, er + width, out);
      return;
    }
    const scalar_t* src = el + static_cast<int64_t>(y) * width;
    for (int c = first; c < last; ++c) out[c] = er[c] - src[c + shift];
    copy_outside(er, out, first, last, width);
    return;
  }
  const auto s = row_span<scalar_t>(w, r, width, 0.0, width, height, 0.0);
  const int wmax = width - 1, hmax = height - 1;
  for (int c = s.first; c < s.last; ++c) {
    const scalar_t x = s.x0 + static_cast<scalar_t>(c) * s.dx;
    const scalar_t y = s.y0 + static_cast<scalar_t>(c) * s.dy;
    const int ix = std::min(std::max(static_cast<int>(x), 0), wmax);  // x >= 0: trunc == floor
    const int iy = std::min(std::max(static_cast<int>(y), 0), hmax);
    out[c] = er[c] - el[iy * width + ix];
  }
  copy_outside(er, out, s.first, s.last, width);
}

// Bilinear reads a copy of E_l with a zero border of one pixel (pitch width + 2), so every
// sample inside (-1, W) x (-1, H) reads four cells without bounds checks and the border
// supplies the zero padding. Sample coordinates here are col_f - 0.5 (centres at integers).
template <typename scalar_t>
struct BilinearTap {
  int offset;  // of the top-left cell in the padded image
  scalar_t wx, wy;
};

template <typename scalar_t>
inline BilinearTap<scalar_t> bilinear_tap(scalar_t x, scalar_t y, int width, int height) {
  x = std::min(std::max(x, scalar_t(-1)), static_cast<scalar_t>(width));
  y = std::min(std::max(y, scalar_t(-1)), static_cast<scalar_t>(height));
  const int x0 = std::min(static_cast<int>(x + 1) - 1, width - 1);  // x + 1 >= 0: floor
  const int y0 = std::min(static_cast<int>(y + 1) - 1, height - 1);
  return {(y0 + 1) * (width + 2) + x0 + 1, x - x0, y - y0};
}

template <typename scalar_t>
void bilinear_row(const double* w, int r, int height, int width, const scalar_t* er,
                  const scalar_t* padded, scalar_t* out) {
  const auto s = row_span<scalar_t>(w, r, width, -1.0, width, height, 0.5);
  const int pitch = width + 2;
  for (int c = s.first; c < s.last; ++c) {
    const auto t = bilinear_tap(s.x0 + static_cast<scalar_t>(c) * s.dx,
                                s.y0 + static_cast<scalar_t>(c) * s.dy, width, height);
    const scalar_t* p = padded + t.offset;
    const scalar_t top = p[0] + t.wx * (p[1] - p[0]);
    const scalar_t bottom = p[pitch] + t.wx * (p[pitch + 1] - p[pitch]);
    out[c] = er[c] - (top + t.wy * (bottom - top));
  }
  copy_outside(er, out, s.first, s.last, width);
}

// Backward rows: scatter-add of the upstream gradient g through the same samples into acc
// (E_l's shape for nearest, the padded shape for bilinear). Sign is applied by the caller.
template <typename scalar_t>
void nearest_row_backward(const double* w, int r, int height, int width, const scalar_t* g,
                          scalar_t* acc) {
  const auto s = row_span<scalar_t>(w, r, width, 0.0, width, height, 0.0);
  const int wmax = width - 1, hmax = height - 1;
  for (int c = s.first; c < s.last; ++c) {
    const scalar_t x = s.x0 + static_cast<scalar_t>(c) * s.dx;
    const scalar_t y = s.y0 + static_cast<scalar_t>(c) * s.dy;
    const int ix = std::min(std::max(static_cast<int>(x), 0), wmax);
    const int iy = std::min(std::max(static_cast<int>(y), 0), hmax);
    acc[iy * width + ix] += g[c];
  }
}

template <typename scalar_t>
void bilinear_row_backward(const double* w, int r, int height, int width, const scalar_t* g,
                           scalar_t* acc) {
  const auto s = row_span<scalar_t>(w, r, width, -1.0, width, height, 0.5);
  const int pitch = width + 2;
  for (int c = s.first; c < s.last; ++c) {
    const auto t = bilinear_tap(s.x0 + static_cast<scalar_t>(c) * s.dx,
                                s.y0 + static_cast<scalar_t>(c) * s.dy, width, height);
    scalar_t* p = acc + t.offset;
    const scalar_t gb = g[c] * t.wy, gt = g[c] - gb;
    p[0] += gt - gt * t.wx;
    p[1] += gt * t.wx;
    p[pitch] += gb - gb * t.wx;
    p[pitch + 1] += gb * t.wx;
  }
}

struct Shape {
  int64_t batch, n;
  int height, width;
};

// About this many output pixels per parallel task keeps at::parallel_for's overhead small.
constexpr int64_t kPixelsPerTask = 1 << 15;

template <typename scalar_t>
void forward_kernel(const Shape& sh, const double* warps, bool nearest, const scalar_t* er,
                    const scalar_t* el, scalar_t* out) {
  const int64_t rows = sh.batch * sh.n * sh.height, plane = int64_t{sh.height} * sh.width;
  const int64_t el_plane = nearest ? plane : int64_t{sh.height + 2} * (sh.width + 2);
  const int64_t grain = std::max<int64_t>(1, kPixelsPerTask / sh.width);
  at::parallel_for(0, rows, grain, [&](int64_t begin, int64_t end) {
    for (int64_t item = begin; item < end; ++item) {
      const int r = static_cast<int>(item % sh.height);
      const int64_t m = (item / sh.height) % sh.n, b = item / (sh.height * sh.n);
      const double* w = warps + m * kWarpSize;
      const scalar_t* er_row = er + b * plane + int64_t{r} * sh.width;
      scalar_t* out_row = out + item * sh.width;
      if (nearest) {
        nearest_row(w, r, sh.height, sh.width, er_row, el + b * el_plane, out_row);
      } else {
        bilinear_row(w, r, sh.height, sh.width, er_row, el + b * el_plane, out_row);
      }
    }
  });
}

// Candidates of one sample are split into this many fixed chunks, each scattering into its
// own buffer; the buffers are then summed in order. The result therefore does not depend on
// the thread count or scheduling.
constexpr int64_t kGradChunks = 8;

template <typename scalar_t>
void backward_kernel(const Shape& sh, const double* warps, bool nearest, const scalar_t* grad,
                     scalar_t* acc) {
  const int64_t chunks = std::min(sh.n, kGradChunks), plane = int64_t{sh.height} * sh.width;
  const int64_t acc_plane = nearest ? plane : int64_t{sh.height + 2} * (sh.width + 2);
  at::parallel_for(0, sh.batch * chunks, 1, [&](int64_t begin, int64_t end) {
    for (int64_t item = begin; item < end; ++item) {
      const int64_t b = item / chunks, k = item % chunks;
      scalar_t* a = acc + item * acc_plane;
      for (int64_t m = sh.n * k / chunks; m < sh.n * (k + 1) / chunks; ++m) {
        const scalar_t* g = grad + (b * sh.n + m) * plane;
        for (int r = 0; r < sh.height; ++r) {
          const double* w = warps + m * kWarpSize;
          if (nearest) {
            nearest_row_backward(w, r, sh.height, sh.width, g + int64_t{r} * sh.width, a);
          } else {
            bilinear_row_backward(w, r, sh.height, sh.width, g + int64_t{r} * sh.width, a);
          }
        }
      }
    }
  });
}

Shape shape_of(const torch::Tensor& feat, int64_t n) {
  return {feat.size(0), n, static_cast<int>(feat.size(2)), static_cast<int>(feat.size(3))};
}

class DifferenceFunction : public torch::autograd::Function<DifferenceFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& scan,
                               const torch::Tensor& map, const torch::Tensor& warps,
                               bool nearest) {
    ctx->save_for_backward({warps});
    ctx->saved_data["nearest"] = nearest;
    const Shape sh = shape_of(map, warps.size(0));
    const torch::Tensor er = scan.contiguous();
    // Bilinear reads E_l through a zero border (see bilinear_tap).
    const torch::Tensor el = nearest ? map.contiguous() : torch::constant_pad_nd(map, {1, 1, 1, 1});
    torch::Tensor out = torch::empty({sh.batch, sh.n, sh.height, sh.width}, map.options());
    AT_DISPATCH_FLOATING_TYPES(map.scalar_type(), "difference_fast", [&] {
      forward_kernel(sh, warps.data_ptr<double>(), nearest, er.data_ptr<scalar_t>(),
                     el.data_ptr<scalar_t>(), out.data_ptr<scalar_t>());
    });
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::Tensor warps = ctx->get_saved_variables()[0];
    const bool nearest = ctx->saved_data["nearest"].toBool();
    const torch::Tensor grad = grads[0].contiguous();
    const Shape sh{grad.size(0), grad.size(1), static_cast<int>(grad.size(2)),
                   static_cast<int>(grad.size(3))};
    const torch::Tensor grad_scan = grad.sum(1, /*keepdim=*/true);

    const int64_t chunks = std::min(sh.n, kGradChunks), pad = nearest ? 0 : 1;
    torch::Tensor acc = torch::zeros(
        {sh.batch, chunks, sh.height + 2 * pad, sh.width + 2 * pad}, grad.options());
    AT_DISPATCH_FLOATING_TYPES(grad.scalar_type(), "difference_fast_backward", [&] {
      backward_kernel(sh, warps.data_ptr<double>(), nearest, grad.data_ptr<scalar_t>(),
                      acc.data_ptr<scalar_t>());
    });
    torch::Tensor grad_map = -acc.sum(1, /*keepdim=*/true);
    if (pad) grad_map = grad_map.narrow(2, 1, sh.height).narrow(3, 1, sh.width).contiguous();
    return {grad_scan, grad_map, torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor difference_fast(const torch::Tensor& scan_feat, const torch::Tensor& map_feat,
                              const OffsetGrid& grid, double res_m, Sampling sampling) {
  detail::check_difference_inputs("difference_fast", scan_feat, map_feat, grid, res_m);
  if (!scan_feat.device().is_cpu() || !map_feat.device().is_cpu()) {
    throw std::invalid_argument("difference_fast: scan_feat and map_feat must be CPU tensors");
  }
  const int64_t height = map_feat.size(2), width = map_feat.size(3);
  // The row kernels index the (padded) image with int.
  if ((height + 2) * (width + 2) > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("difference_fast: H x W too large for (N, 1, H, W)");
  }
  return DifferenceFunction::apply(scan_feat, map_feat, pixel_warps(grid, height, width, res_m),
                                   sampling == Sampling::kNearest);
}

}  // namespace rall::core::nn
