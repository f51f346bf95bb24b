// gather_patches_s8: the int8 patch layer's input, candidate-major fp32 D to candidate-minor s8
// patches. Per row of D and block of 16 candidates: each candidate's row is quantised as a
// vector into a 16-row s8 tile (one streaming read per candidate row), then the tile is
// transposed 16 x 16 bytes at a time with SSE2 unpacks and each pixel's 16 candidates stored
// together. A value-at-a-time loop (the fp32 and bf16 gathers') spends ~10 ms a frame here.
#include <ATen/Parallel.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "rall/core/nn/onednn_int8_patch.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace rall::core::nn {

namespace {

constexpr int64_t kBlock = 16;  // candidates per tile, and pixels per transpose

// round(v * inverse) to nearest even (as cvtps does) clamped to [-127, 127], branch-free.
inline int8_t quantise(float v, float inverse) {
  const float q = std::min(std::max(v * inverse, -127.0f), 127.0f);
  constexpr float kMagic = 12582912.0f;  // 1.5 * 2^23: adding it rounds to an integer
  return static_cast<int8_t>(static_cast<int>((q + kMagic) - kMagic));
}

#if defined(__SSE2__)
// 16 floats -> 16 s8, round to nearest even (cvtps), clamped to [-127, 127].
inline __m128i quantise16(const float* v, __m128 inverse) {
  const __m128i lo_limit = _mm_set1_epi16(-127), hi_limit = _mm_set1_epi16(127);
  const auto half = [&](const float* u) {
    const __m128i a = _mm_cvtps_epi32(_mm_mul_ps(_mm_loadu_ps(u), inverse));
    const __m128i b = _mm_cvtps_epi32(_mm_mul_ps(_mm_loadu_ps(u + 4), inverse));
    return _mm_min_epi16(_mm_max_epi16(_mm_packs_epi32(a, b), lo_limit), hi_limit);
  };
  return _mm_packs_epi16(half(v), half(v + 8));
}

// Rows r[0..15] of 16 bytes -> r[kColumnAt[j]] holds byte j of every input row (four rounds of
// unpacks leave the columns in bit-reversed order).
constexpr int kColumnAt[16] = {0, 8, 4, 12, 2, 10, 6, 14, 1, 9, 5, 13, 3, 11, 7, 15};
inline void transpose16x16(__m128i r[16]) {
  __m128i t[16];
  for (int i = 0; i < 8; ++i) {
    t[2 * i] = _mm_unpacklo_epi8(r[2 * i], r[2 * i + 1]);
    t[2 * i + 1] = _mm_unpackhi_epi8(r[2 * i], r[2 * i + 1]);
  }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) {
      r[4 * i + j] = _mm_unpacklo_epi16(t[4 * i + j], t[4 * i + j + 2]);
      r[4 * i + j + 2] = _mm_unpackhi_epi16(t[4 * i + j], t[4 * i + j + 2]);
    }
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j) {
      t[8 * i + j] = _mm_unpacklo_epi32(r[8 * i + j], r[8 * i + j + 4]);
      t[8 * i + j + 4] = _mm_unpackhi_epi32(r[8 * i + j], r[8 * i + j + 4]);
    }
  for (int j = 0; j < 8; ++j) {
    r[j] = _mm_unpacklo_epi64(t[j], t[j + 8]);
    r[j + 8] = _mm_unpackhi_epi64(t[j], t[j + 8]);
  }
}
#endif

// Where the pieces of one (N, n, H, W) -> (N k^2, n, H/k, W/k) channels-last gather go.
struct Layout {
  int64_t n, h, w, k, ph, pw, plane;
  // The s8 offset of candidate 0 of pixel (b, y, x) in the patches tensor.
  int64_t pixel(int64_t b, int64_t y, int64_t x) const {
    const int64_t i = y / ph, r = y % ph, j = x / pw, c = x % pw;
    return (((b * k + i) * k + j) * ph * pw + r * pw + c) * n;
  }
};

// One value at a time: the fallback where rows do not split into 16-pixel runs within a patch.
void gather_row_scalar(const Layout& l, const float* d, int8_t* out, int64_t b, int64_t y,
                       float inverse) {
  const float* row = d + b * l.n * l.plane + y * l.w;
  for (int64_t x = 0; x < l.w; ++x) {
    int8_t* to = out + l.pixel(b, y, x);
    for (int64_t m = 0; m < l.n; ++m) to[m] = quantise(row[m * l.plane + x], inverse);
  }
}

#if defined(__SSE2__)
void gather_row_tiled(const Layout& l, const float* d, int8_t* out, int64_t b, int64_t y,
                      float inverse, std::vector<int8_t>& tile) {
  const float* row = d + b * l.n * l.plane + y * l.w;
  const __m128 inv = _mm_set1_ps(inverse);
  const int64_t stride = l.w + 64;  // rows apart by other than a power of two: no L1 set clash
  tile.assign(static_cast<std::size_t>(kBlock * stride), 0);
  for (int64_t m0 = 0; m0 < l.n; m0 += kBlock) {
    const int64_t count = std::min(kBlock, l.n - m0);
    for (int64_t m = 0; m < count; ++m)
      for (int64_t x = 0; x < l.w; x += kBlock)
        _mm_storeu_si128(reinterpret_cast<__m128i*>(tile.data() + m * stride + x),
                         quantise16(row + (m0 + m) * l.plane + x, inv));
    for (int64_t x0 = 0; x0 < l.w; x0 += kBlock) {
      __m128i r[16];
      for (int64_t m = 0; m < kBlock; ++m)
        r[m] = m < count ? _mm_loadu_si128(
                               reinterpret_cast<const __m128i*>(tile.data() + m * stride + x0))
                         : _mm_setzero_si128();
      transpose16x16(r);
      int8_t* to = out + l.pixel(b, y, x0) + m0;  // the 16 pixels are n apart (one patch row)
      for (int64_t x = 0; x < kBlock; ++x, to += l.n) {
        if (count == kBlock)
          _mm_storeu_si128(reinterpret_cast<__m128i*>(to), r[kColumnAt[x]]);
        else
          std::memcpy(to, &r[kColumnAt[x]], static_cast<std::size_t>(count));
      }
    }
  }
}
#endif

}  // namespace

torch::Tensor gather_patches_s8(const torch::Tensor& difference, int64_t k, float scale) {
  if (difference.dim() != 4 || difference.scalar_type() != torch::kFloat32 ||
      !difference.is_contiguous() || k < 1 || difference.size(2) % k || difference.size(3) % k)
    throw std::invalid_argument(
        "gather_patches_s8: need a contiguous fp32 (N, n, H, W) tensor with H and W divisible "
        "by " +
        std::to_string(k) + ", got " + std::string(c10::str(difference.sizes())));
  if (!(scale > 0))
    throw std::invalid_argument("gather_patches_s8: scale must be > 0, got " +
                                std::to_string(scale));
  const int64_t batch = difference.size(0), h = difference.size(2), w = difference.size(3);
  const Layout l{difference.size(1), h, w, k, h / k, w / k, h * w};
  torch::Tensor out = torch::empty({batch * k * k, l.n, l.ph, l.pw},
                                   difference.options().dtype(torch::kInt8),
                                   torch::MemoryFormat::ChannelsLast);
  const float* d = difference.data_ptr<float>();
  int8_t* o = out.data_ptr<int8_t>();
  const float inverse = 1.0f / scale;
#if defined(__SSE2__)
  const bool tiled = l.pw % kBlock == 0;
#else
  const bool tiled = false;
#endif
  at::parallel_for(0, batch * h, 8, [&](int64_t begin, int64_t end) {
    std::vector<int8_t> tile;
    for (int64_t row = begin; row < end; ++row) {
#if defined(__SSE2__)
      if (tiled) {
        gather_row_tiled(l, d, o, row / h, row % h, inverse, tile);
        continue;
      }
#endif
      gather_row_scalar(l, d, o, row / h, row % h, inverse);
    }
  });
  (void)tiled;
  return out;
}

}  // namespace rall::core::nn
