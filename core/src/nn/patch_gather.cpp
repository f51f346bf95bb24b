// gather_patches: a tiled transpose from candidate-major D to candidate-minor patches.
#include <ATen/Parallel.h>
#include <c10/util/BFloat16.h>

#include <algorithm>
#include <string>
#include <stdexcept>
#include <vector>

#include "rall/core/nn/patch_net.hpp"

namespace rall::core::nn {

namespace {

// Rows [row_begin, row_end) of all samples (row = b * h + y). The candidate planes are a power
// of two apart, so the same column of every plane falls in one L1 set: reading all n planes
// per column tile thrashes it (4 ns a value). Candidates go in blocks of kPlanes instead, each
// block's row read whole.
template <typename Out, typename Convert>
void gather_rows(const float* d, Out* out, int64_t n, int64_t h, int64_t w, int64_t k,
                 int64_t row_begin, int64_t row_end, Convert convert) {
  const int64_t ph = h / k, pw = w / k, plane = h * w;
  constexpr int64_t kPlanes = 8;
  std::vector<int64_t> column_offset(static_cast<std::size_t>(w));  // of x within a patch row
  for (int64_t x = 0; x < w; ++x) column_offset[x] = ((x / pw) * ph * pw + x % pw) * n;
  for (int64_t row = row_begin; row < row_end; ++row) {
    const int64_t b = row / h, y = row % h, i = y / ph, r = y % ph;
    const float* src = d + b * n * plane + y * w;
    Out* dst = out + (((b * k + i) * k) * ph * pw + r * pw) * n;
    for (int64_t m0 = 0; m0 < n; m0 += kPlanes) {
      const int64_t m1 = std::min(n, m0 + kPlanes);
      for (int64_t x = 0; x < w; ++x) {
        Out* to = dst + column_offset[x];
        for (int64_t m = m0; m < m1; ++m) to[m] = convert(src[m * plane + x]);
      }
    }
  }
}

void check_gather_input(const char* who, const torch::Tensor& difference, int64_t k) {
  if (difference.dim() != 4 || difference.scalar_type() != torch::kFloat32 ||
      !difference.is_contiguous() || k < 1 || difference.size(2) % k || difference.size(3) % k)
    throw std::invalid_argument(std::string(who) +
                                ": need a contiguous fp32 (N, n, H, W) tensor "
                                "with H and W divisible by " +
                                std::to_string(k) + ", got " + std::string(c10::str(difference.sizes())));
}

// The patches tensor of `dtype`, each value convert(v), rows cut in parallel.
template <typename Out, typename Convert>
torch::Tensor gather_as(const torch::Tensor& difference, int64_t k, torch::Dtype dtype,
                        Convert convert) {
  const int64_t batch = difference.size(0), n = difference.size(1), h = difference.size(2),
                w = difference.size(3);
  torch::Tensor out =
      torch::empty({batch * k * k, n, h / k, w / k}, difference.options().dtype(dtype),
                   torch::MemoryFormat::ChannelsLast);
  const float* d = difference.data_ptr<float>();
  Out* o = static_cast<Out*>(out.data_ptr());
  at::parallel_for(0, batch * h, 8, [&](int64_t begin, int64_t end) {
    gather_rows(d, o, n, h, w, k, begin, end, convert);
  });
  return out;
}

}  // namespace

torch::Tensor gather_patches(const torch::Tensor& difference, int64_t k, torch::Dtype dtype) {
  check_gather_input("gather_patches", difference, k);
  if (dtype == torch::kBFloat16)
    return gather_as<c10::BFloat16>(difference, k, dtype,
                                    [](float v) { return static_cast<c10::BFloat16>(v); });
  if (dtype == torch::kFloat32)
    return gather_as<float>(difference, k, dtype, [](float v) { return v; });
  throw std::invalid_argument("gather_patches: output dtype must be fp32 or bf16");
}

}  // namespace rall::core::nn
