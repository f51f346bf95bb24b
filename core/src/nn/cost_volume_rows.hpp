#pragma once
// The fused difference tensor's row kernels (cost_volume_fast.cpp's only include of this file):
// the affine pixel warp of one candidate, the span of an output row whose samples lie inside
// E_l, and the forward warp and backward scatter of one row. Private to that translation unit,
// whose compile options (OpenMP, gather tuning) these loops are written for.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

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

}  // namespace
}  // namespace rall::core::nn
