// The fused difference tensor: warp and subtract in one pass, with its own backward.
//
// Every candidate's warp is an affine map of pixel indices (PixelWarp), so along an output
// row the sample point moves by a constant step. Per row we solve for the span of columns
// whose sample lies inside E_l; outside it the warp is 0 and D is E_r, inside it the loop
// has no branches (the clamps only guard against the span's rounding).
//
// Grids whose translations are whole pixels (the release's: 2 m steps at 0.25 m/px) take a
// shortcut. By Eq. 1 the candidate (t, dθ) samples at R(dθ) (b(p) + t), and b(p) + t is the
// body point of the output pixel p shifted by t, so warp_(t,dθ)(r, c) = warp_(0,dθ)(r - t_x,
// c - t_y) in pixels. Each dθ is then warped once onto a canvas with a margin of the largest
// shift, and every D row is E_r minus a contiguous canvas row: nθ gathers of (H + 2 m)² pixels
// instead of n of H², and a D pass the compiler vectorises as a plain subtraction.
#include <ATen/Parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "cost_volume_rows.hpp"
#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {
namespace {

// ------------------------------------------------------------------------------ the plan

// What both passes need to know about one call. With whole-pixel translations (`shared`),
// candidate m = (i, j, k) reads canvas k at row offset margin_r - row_shift[i] and column
// offset margin_c - col_shift[j]; otherwise it has its own warp.
struct Plan {
  int64_t batch = 0, n = 0, ny = 0, nt = 0;
  int height = 0, width = 0;
  bool nearest = true;
  bool shared = false;
  std::vector<PixelWarp> warps;  // per candidate, or per dθ on the canvas when shared
  std::vector<int> row_shift, col_shift;
  int margin_r = 0, margin_c = 0, canvas_h = 0, canvas_w = 0;

  int64_t plane() const { return int64_t{height} * width; }
  int64_t canvas_plane() const { return int64_t{canvas_h} * canvas_w; }
  int64_t source_plane() const { return nearest ? plane() : int64_t{height + 2} * (width + 2); }
};

// Whole pixels, to well below anything float sampling resolves.
bool whole_pixels(const std::vector<double>& metres, double res, std::vector<int>* out) {
  for (double m : metres) {
    const double px = m / res, rounded = std::nearbyint(px);
    if (std::abs(px - rounded) > 1e-9 * std::max(1.0, std::abs(px)) ||
        std::abs(rounded) > 1 << 20) {
      return false;
    }
    out->push_back(static_cast<int>(rounded));
  }
  return true;
}

Plan make_plan(const OffsetGrid& grid, int64_t batch, int height, int width, double res,
               bool nearest) {
  Plan p;
  p.batch = batch;
  p.n = grid.size();
  p.ny = static_cast<int64_t>(grid.dy_m.size());
  p.nt = static_cast<int64_t>(grid.dtheta_rad.size());
  p.height = height;
  p.width = width;
  p.nearest = nearest;
  if (whole_pixels(grid.dx_m, res, &p.row_shift) && whole_pixels(grid.dy_m, res, &p.col_shift)) {
    const auto max_abs = [](const std::vector<int>& v) {
      int m = 0;
      for (int x : v) m = std::max(m, std::abs(x));
      return m;
    };
    p.margin_r = max_abs(p.row_shift);
    p.margin_c = max_abs(p.col_shift);
    p.canvas_h = height + 2 * p.margin_r;
    p.canvas_w = width + 2 * p.margin_c;
    // Worth it when the canvases hold clearly fewer samples than the candidates would.
    p.shared = p.n > p.nt && 2 * p.nt * p.canvas_plane() < p.n * p.plane();
  }
  if (p.shared) {
    for (double dt : grid.dtheta_rad) {
      p.warps.push_back(
          with_margin(pixel_warp(0.0, 0.0, dt, height, width), p.margin_r, p.margin_c));
    }
  } else {
    const int64_t ny = p.ny, nt = p.nt;
    for (int64_t m = 0; m < p.n; ++m) {
      p.warps.push_back(pixel_warp(grid.dx_m[m / (ny * nt)] / res, grid.dy_m[(m / nt) % ny] / res,
                                   grid.dtheta_rad[m % nt], height, width));
    }
  }
  return p;
}

// ------------------------------------------------------------------------------ forward

// About this many output pixels per parallel task keeps at::parallel_for's overhead small.
constexpr int64_t kPixelsPerTask = 1 << 14;

int64_t row_grain(int width) {
  return std::max<int64_t>(1, kPixelsPerTask / width);
}

template <typename T>
void forward_direct(const Plan& p, const T* er, const T* el, T* out) {
  at::parallel_for(0, p.batch * p.n * p.height, row_grain(p.width), [&](int64_t lo, int64_t hi) {
    for (int64_t item = lo; item < hi; ++item) {
      const int r = static_cast<int>(item % p.height);
      const int64_t m = (item / p.height) % p.n, b = item / (p.height * p.n);
      const Source<T> src{el + b * p.source_plane(), p.height, p.width};
      warp_row<true>(p.nearest, p.warps[m], r, src, er + b * p.plane() + int64_t{r} * p.width,
                     out + item * p.width, p.width);
    }
  });
}

template <typename T>
void forward_shared(const Plan& p, const T* er, const T* el, T* canvas, T* out) {
  at::parallel_for(
      0, p.batch * p.nt * p.canvas_h, row_grain(p.canvas_w), [&](int64_t lo, int64_t hi) {
        for (int64_t item = lo; item < hi; ++item) {
          const int rr = static_cast<int>(item % p.canvas_h);
          const int64_t k = (item / p.canvas_h) % p.nt, b = item / (p.canvas_h * p.nt);
          const Source<T> src{el + b * p.source_plane(), p.height, p.width};
          warp_row<false>(p.nearest, p.warps[k], rr, src, static_cast<const T*>(nullptr),
                          canvas + item * p.canvas_w, p.canvas_w);
        }
      });
  at::parallel_for(0, p.batch * p.n * p.height, row_grain(p.width), [&](int64_t lo, int64_t hi) {
    for (int64_t item = lo; item < hi; ++item) {
      const int r = static_cast<int>(item % p.height);
      const int64_t m = (item / p.height) % p.n, b = item / (p.height * p.n);
      const int64_t i = m / (p.ny * p.nt), j = (m / p.nt) % p.ny, k = m % p.nt;
      const T* src = canvas + (b * p.nt + k) * p.canvas_plane() +
                     int64_t{r + p.margin_r - p.row_shift[i]} * p.canvas_w + p.margin_c -
                     p.col_shift[j];
      const T* e = er + b * p.plane() + int64_t{r} * p.width;
      T* o = out + item * p.width;
      for (int c = 0; c < p.width; ++c) o[c] = e[c] - src[c];
    }
  });
}

// ----------------------------------------------------------------------------- backward

// Scatter-adds go to per-task buffers that are summed in a fixed order afterwards, so the
// gradient does not depend on the thread count or on scheduling.
constexpr int64_t kGradChunks = 8;

template <typename T>
void backward_direct(const Plan& p, const T* grad, T* acc) {
  const int64_t chunks = std::min(p.n, kGradChunks);
  at::parallel_for(0, p.batch * chunks, 1, [&](int64_t lo, int64_t hi) {
    for (int64_t item = lo; item < hi; ++item) {
      const int64_t b = item / chunks, k = item % chunks;
      T* a = acc + item * p.source_plane();
      for (int64_t m = p.n * k / chunks; m < p.n * (k + 1) / chunks; ++m) {
        for (int r = 0; r < p.height; ++r) {
          const T* g = grad + ((b * p.n + m) * p.height + r) * p.width;
          scatter_row(p.nearest, p.warps[m], r, p.height, p.width, g, a, p.width);
        }
      }
    }
  });
}

// The forward's shortcut in reverse: sum the shifted upstream gradients of all translations
// of one dθ onto its canvas (each canvas row by one task, in candidate order), then scatter
// each canvas through its warp into its own buffer.
template <typename T>
void backward_shared(const Plan& p, const T* grad, T* canvas, T* acc) {
  const int64_t nxy = p.n / p.nt;
  at::parallel_for(
      0, p.batch * p.nt * p.canvas_h, row_grain(p.canvas_w), [&](int64_t lo, int64_t hi) {
        for (int64_t item = lo; item < hi; ++item) {
          const int rr = static_cast<int>(item % p.canvas_h);
          const int64_t k = (item / p.canvas_h) % p.nt, b = item / (p.canvas_h * p.nt);
          T* row = canvas + item * p.canvas_w;
          std::fill(row, row + p.canvas_w, T(0));
          for (int64_t ij = 0; ij < nxy; ++ij) {
            const int64_t i = ij / p.ny, j = ij % p.ny;
            const int r = rr - p.margin_r + p.row_shift[i];  // the output row read from rr
            if (r < 0 || r >= p.height) continue;
            const T* g = grad + ((b * p.n + ij * p.nt + k) * p.height + r) * p.width;
            T* dst = row + p.margin_c - p.col_shift[j];
            for (int c = 0; c < p.width; ++c) dst[c] += g[c];
          }
        }
      });
  at::parallel_for(0, p.batch * p.nt, 1, [&](int64_t lo, int64_t hi) {
    for (int64_t item = lo; item < hi; ++item) {
      const int64_t k = item % p.nt;
      for (int rr = 0; rr < p.canvas_h; ++rr) {
        scatter_row(p.nearest, p.warps[k], rr, p.height, p.width,
                    canvas + (item * p.canvas_h + rr) * p.canvas_w, acc + item * p.source_plane(),
                    p.canvas_w);
      }
    }
  });
}

// ----------------------------------------------------------------------------- autograd

Plan plan_from(torch::autograd::AutogradContext* ctx, const torch::Tensor& like) {
  const OffsetGrid grid{ctx->saved_data["dx"].toDoubleVector(),
                        ctx->saved_data["dy"].toDoubleVector(),
                        ctx->saved_data["dt"].toDoubleVector()};
  return make_plan(grid, like.size(0), static_cast<int>(like.size(2)),
                   static_cast<int>(like.size(3)), ctx->saved_data["res"].toDouble(),
                   ctx->saved_data["nearest"].toBool());
}

class DifferenceFunction : public torch::autograd::Function<DifferenceFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& scan,
                               const torch::Tensor& map, const OffsetGrid& grid, double res,
                               bool nearest) {
    ctx->saved_data["dx"] = grid.dx_m;
    ctx->saved_data["dy"] = grid.dy_m;
    ctx->saved_data["dt"] = grid.dtheta_rad;
    ctx->saved_data["res"] = res;
    ctx->saved_data["nearest"] = nearest;
    const Plan p = plan_from(ctx, map);
    const torch::Tensor er = scan.contiguous();
    const torch::Tensor el = nearest ? map.contiguous() : torch::constant_pad_nd(map, {1, 1, 1, 1});
    torch::Tensor out = torch::empty({p.batch, p.n, p.height, p.width}, map.options());
    torch::Tensor canvas;
    if (p.shared) canvas = torch::empty({p.batch, p.nt, p.canvas_h, p.canvas_w}, map.options());
    AT_DISPATCH_FLOATING_TYPES(map.scalar_type(), "difference_fast", [&] {
      if (p.shared) {
        forward_shared(p, er.data_ptr<scalar_t>(), el.data_ptr<scalar_t>(),
                       canvas.data_ptr<scalar_t>(), out.data_ptr<scalar_t>());
      } else {
        forward_direct(p, er.data_ptr<scalar_t>(), el.data_ptr<scalar_t>(),
                       out.data_ptr<scalar_t>());
      }
    });
    return out;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::Tensor grad = grads[0].contiguous();
    const Plan p = plan_from(ctx, grad);
    const torch::Tensor grad_scan = grad.sum(1, /*keepdim=*/true);

    const int64_t chunks = p.shared ? p.nt : std::min(p.n, kGradChunks);
    const int pad = p.nearest ? 0 : 1;
    torch::Tensor acc =
        torch::zeros({p.batch, chunks, p.height + 2 * pad, p.width + 2 * pad}, grad.options());
    torch::Tensor canvas;
    if (p.shared) canvas = torch::empty({p.batch, p.nt, p.canvas_h, p.canvas_w}, grad.options());
    AT_DISPATCH_FLOATING_TYPES(grad.scalar_type(), "difference_fast_backward", [&] {
      if (p.shared) {
        backward_shared(p, grad.data_ptr<scalar_t>(), canvas.data_ptr<scalar_t>(),
                        acc.data_ptr<scalar_t>());
      } else {
        backward_direct(p, grad.data_ptr<scalar_t>(), acc.data_ptr<scalar_t>());
      }
    });
    torch::Tensor grad_map = -acc.sum(1, /*keepdim=*/true);
    if (pad) grad_map = grad_map.narrow(2, 1, p.height).narrow(3, 1, p.width).contiguous();
    return {grad_scan, grad_map, torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor difference_fast(const torch::Tensor& scan_feat, const torch::Tensor& map_feat,
                              const OffsetGrid& grid, double res_m, Sampling sampling) {
  detail::check_difference_inputs("difference_fast", scan_feat, map_feat, grid, res_m);
  if (!scan_feat.device().is_cpu() || !map_feat.device().is_cpu()) {
    throw std::invalid_argument("difference_fast: scan_feat and map_feat must be CPU tensors");
  }
  // The row kernels index the (padded) embedding with int.
  if ((map_feat.size(2) + 2) * (map_feat.size(3) + 2) > std::numeric_limits<int>::max()) {
    throw std::invalid_argument("difference_fast: map_feat's H x W is too large");
  }
  return DifferenceFunction::apply(scan_feat, map_feat, grid, res_m,
                                   sampling == Sampling::kNearest);
}

}  // namespace rall::core::nn
