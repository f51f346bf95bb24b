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

#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {
namespace {

// Output pixel (r, c) samples E_l at continuous pixel coordinates (centres at +0.5)
//   col_f = col0 + c * col_dc + r * col_dr,  row_f = row0 + c * row_dc + r * row_dr.
// With u = c + 0.5 - W/2, v = r + 0.5 - H/2 and t = (dx, dy) / res, the derivation in
// cost_volume_grid.cpp gives in pixels
//   col_f = W/2 + cos u + sin v - sin t_x - cos t_y,
//   row_f = H/2 - sin u + cos v - cos t_x + sin t_y.
struct PixelWarp {
  double col0, col_dc, col_dr, row0, row_dc, row_dr;
};

PixelWarp pixel_warp(double tx, double ty, double dtheta, int height, int width) {
  // Exact 0 and 1 for dθ == 0 select the axis-aligned row kernels.
  const double s = dtheta == 0.0 ? 0.0 : std::sin(dtheta);
  const double c = dtheta == 0.0 ? 1.0 : std::cos(dtheta);
  const double hw = 0.5 * width, hh = 0.5 * height;
  return {hw + c * (0.5 - hw) + s * (0.5 - hh) - s * tx - c * ty, c,  s,
          hh - s * (0.5 - hw) + c * (0.5 - hh) - c * tx + s * ty, -s, c};
}

// The same warp seen from a canvas whose pixel (rr, cc) is output pixel (rr - mr, cc - mc).
PixelWarp with_margin(PixelWarp w, int mr, int mc) {
  w.col0 -= mr * w.col_dr + mc * w.col_dc;
  w.row0 -= mr * w.row_dr + mc * w.row_dc;
  return w;
}

bool axis_aligned(const PixelWarp& w) {
  return w.col_dr == 0.0 && w.row_dc == 0.0;
}

// E_l as the kernels read it. Bilinear reads a copy with a zero border of one pixel (pitch
// width + 2), so that any sample in (-1, W) x (-1, H) reads four cells without bounds checks
// and the border supplies the zero padding.
template <typename T>
struct Source {
  const T* data;
  int height, width;
};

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

// One output row's sample points x(c) = x0 + c dx, y(c) = y0 + c dy in the loops' arithmetic
// (T), and the columns [first, last) where they lie in [lo, hi_x) x [lo, hi_y).
template <typename T>
struct RowSpan {
  T x0, dx, y0, dy;
  int first, last;
};

template <typename T>
RowSpan<T> row_span(const PixelWarp& w, int r, int out_width, double lo, double hi_x, double hi_y,
                    double shift) {
  const double x0 = w.col0 + r * w.col_dr - shift, y0 = w.row0 + r * w.row_dr - shift;
  RowSpan<T> s{};
  s.x0 = static_cast<T>(x0);
  s.dx = static_cast<T>(w.col_dc);
  s.y0 = static_cast<T>(y0);
  s.dy = static_cast<T>(w.row_dc);
  const auto [fx, lx] = solve_span(x0, w.col_dc, lo, hi_x, out_width);
  const auto [fy, ly] = solve_span(y0, w.row_dc, lo, hi_y, out_width);
  s.first = std::max(fx, fy);
  s.last = std::max(s.first, std::min(lx, ly));
  const auto inside = [&](int c) {
    const T x = s.x0 + static_cast<T>(c) * s.dx, y = s.y0 + static_cast<T>(c) * s.dy;
    return x >= lo && x < hi_x && y >= lo && y < hi_y;
  };
  while (s.first < s.last && !inside(s.first)) ++s.first;
  while (s.last > s.first && !inside(s.last - 1)) --s.last;
  if (s.first < s.last) {
    while (s.first > 0 && inside(s.first - 1)) --s.first;
    while (s.last < out_width && inside(s.last)) ++s.last;
  }
  return s;
}

// The loops over a row's inside span write the warp into out[first, last). For float they are
// compiled twice and picked at load time (GCC function multiversioning): once for AVX2, where
// the file's -mtune-ctrl=use_gather lets the vectoriser use gathers (generic tuning never
// does), and once for the baseline.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define RALL_GATHER_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define RALL_GATHER_CLONES
#endif
#define RALL_ALWAYS_INLINE inline __attribute__((always_inline))

// Nearest: the pixel containing the sample point, floor(col_f), floor(row_f).
template <typename T>
RALL_ALWAYS_INLINE void nearest_span_body(const T* __restrict src, int height, int width,
                                          T* __restrict out, RowSpan<T> s) {
  const int wmax = width - 1, hmax = height - 1;
  for (int c = s.first; c < s.last; ++c) {
    const T x = s.x0 + static_cast<T>(c) * s.dx, y = s.y0 + static_cast<T>(c) * s.dy;
    const int ix = std::min(std::max(static_cast<int>(x), 0), wmax);  // x >= 0: trunc = floor
    const int iy = std::min(std::max(static_cast<int>(y), 0), hmax);
    out[c] = src[iy * width + ix];
  }
}

// Bilinear sample coordinates are col_f - 0.5 (centres at integers). Clamping to [-1, W]
// keeps the four taps inside the padded image and the weights in [0, 1]; a clamped sample
// lands on the zero border with weight 1.
template <typename T>
struct BilinearTap {
  int offset;  // of the top-left tap in the padded image
  T wx, wy;
};

template <typename T>
RALL_ALWAYS_INLINE BilinearTap<T> bilinear_tap(T x, T y, int height, int width) {
  x = std::min(std::max(x, T(-1)), static_cast<T>(width));
  y = std::min(std::max(y, T(-1)), static_cast<T>(height));
  const int x0 = std::min(static_cast<int>(x + 1) - 1, width - 1);  // x + 1 >= 0: floor
  const int y0 = std::min(static_cast<int>(y + 1) - 1, height - 1);
  return {(y0 + 1) * (width + 2) + x0 + 1, x - x0, y - y0};
}

template <typename T>
RALL_ALWAYS_INLINE void bilinear_span_body(const T* __restrict padded, int height, int width,
                                           T* __restrict out, RowSpan<T> s) {
  const int pitch = width + 2;
  for (int c = s.first; c < s.last; ++c) {
    const auto t = bilinear_tap(s.x0 + static_cast<T>(c) * s.dx, s.y0 + static_cast<T>(c) * s.dy,
                                height, width);
    const int o = t.offset;  // indexed (not pointer) loads, which the vectoriser can gather
    const T top = padded[o] + t.wx * (padded[o + 1] - padded[o]);
    const T bottom = padded[o + pitch] + t.wx * (padded[o + pitch + 1] - padded[o + pitch]);
    out[c] = top + t.wy * (bottom - top);
  }
}

template <typename T>
void nearest_span(const T* src, int height, int width, T* out, RowSpan<T> s) {
  nearest_span_body(src, height, width, out, s);
}
RALL_GATHER_CLONES void nearest_span(const float* src, int height, int width, float* out,
                                     RowSpan<float> s) {
  nearest_span_body(src, height, width, out, s);
}
template <typename T>
void bilinear_span(const T* padded, int height, int width, T* out, RowSpan<T> s) {
  bilinear_span_body(padded, height, width, out, s);
}
RALL_GATHER_CLONES void bilinear_span(const float* padded, int height, int width, float* out,
                                      RowSpan<float> s) {
  bilinear_span_body(padded, height, width, out, s);
}

// Completes a row whose span [first, last) holds the warp: out = er - warp (kSubtract) or
// out = warp, with the warp 0 outside the span.
template <bool kSubtract, typename T>
void finish_row(const T* er, T* out, int first, int last, int out_width) {
  if constexpr (kSubtract) {
    std::copy(er, er + first, out);
    for (int c = first; c < last; ++c) out[c] = er[c] - out[c];
    std::copy(er + last, er + out_width, out + last);
  } else {
    std::fill(out, out + first, T(0));
    std::fill(out + last, out + out_width, T(0));
  }
}

template <bool kSubtract, typename T>
void nearest_row(const PixelWarp& w, int r, const Source<T>& src, const T* er, T* out,
                 int out_width) {
  const int height = src.height, width = src.width;
  if (axis_aligned(w)) {  // one source row, columns shifted by a whole pixel
    const double y = w.row0 + r * w.row_dr;
    const int shift = static_cast<int>(std::floor(w.col0));
    int first = std::clamp(-shift, 0, out_width);
    const int last = std::clamp(width - shift, first, out_width);
    if (!(y >= 0.0 && y < height)) first = last;
    if (first < last) {
      std::copy_n(src.data + static_cast<int64_t>(y) * width + first + shift, last - first,
                  out + first);
    }
    finish_row<kSubtract>(er, out, first, last, out_width);
    return;
  }
  const auto s = row_span<T>(w, r, out_width, 0.0, width, height, 0.0);
  nearest_span(src.data, height, width, out, s);
  finish_row<kSubtract>(er, out, s.first, s.last, out_width);
}

template <bool kSubtract, typename T>
void bilinear_row(const PixelWarp& w, int r, const Source<T>& src, const T* er, T* out,
                  int out_width) {
  const auto s = row_span<T>(w, r, out_width, -1.0, src.width, src.height, 0.5);
  bilinear_span(src.data, src.height, src.width, out, s);
  finish_row<kSubtract>(er, out, s.first, s.last, out_width);
}

template <bool kSubtract, typename T>
void warp_row(bool nearest, const PixelWarp& w, int r, const Source<T>& src, const T* er, T* out,
              int out_width) {
  if (nearest) {
    nearest_row<kSubtract>(w, r, src, er, out, out_width);
  } else {
    bilinear_row<kSubtract>(w, r, src, er, out, out_width);
  }
}

// Backward of one output row: acc (E_l's shape for nearest, the padded one for bilinear)
// += the upstream gradient g scattered through the same samples. The caller negates.
template <typename T>
void scatter_row(bool nearest, const PixelWarp& w, int r, int height, int width, const T* g, T* acc,
                 int out_width) {
  if (nearest && axis_aligned(w)) {  // exactly the forward's source pixels
    const double y = w.row0 + r * w.row_dr;
    const int shift = static_cast<int>(std::floor(w.col0));
    const int first = std::clamp(-shift, 0, out_width);
    const int last = std::clamp(width - shift, first, out_width);
    if (!(y >= 0.0 && y < height)) return;
    T* row = acc + static_cast<int64_t>(y) * width;
    for (int c = first; c < last; ++c) row[c + shift] += g[c];
    return;
  }
  if (nearest) {
    const auto s = row_span<T>(w, r, out_width, 0.0, width, height, 0.0);
    const int wmax = width - 1, hmax = height - 1;
    for (int c = s.first; c < s.last; ++c) {
      const T x = s.x0 + static_cast<T>(c) * s.dx, y = s.y0 + static_cast<T>(c) * s.dy;
      const int ix = std::min(std::max(static_cast<int>(x), 0), wmax);
      const int iy = std::min(std::max(static_cast<int>(y), 0), hmax);
      acc[iy * width + ix] += g[c];
    }
    return;
  }
  const int pitch = width + 2;
  const auto s = row_span<T>(w, r, out_width, -1.0, width, height, 0.5);
  for (int c = s.first; c < s.last; ++c) {
    const auto t = bilinear_tap(s.x0 + static_cast<T>(c) * s.dx, s.y0 + static_cast<T>(c) * s.dy,
                                height, width);
    T* p = acc + t.offset;
    const T gb = g[c] * t.wy, gt = g[c] - gb;
    p[0] += gt - gt * t.wx;
    p[1] += gt * t.wx;
    p[pitch] += gb - gb * t.wx;
    p[pitch + 1] += gb * t.wx;
  }
}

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
