#include "rall/datasets/scan_filter.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace rall::datasets {

core::PolarScan apply_scan_filter(const core::PolarScan& scan, const core::ScanFilterConfig& filter,
                                  double sample_spacing_m) {
  if (filter.kind == core::ScanFilter::kNone) return scan;
  core::PolarScan out = scan;
  // A new buffer: assigning zeros() to the shared copy would write into the caller's scan.
  out.intensities = cv::Mat(scan.intensities.size(), CV_8UC1, cv::Scalar(0));
  // Bin j's centre is (j + 0.5) * res: the first bin beyond min_range_m.
  const int first_bin =
      std::max(0, static_cast<int>(std::ceil(filter.min_range_m / scan.range_res_m - 0.5 - 1e-9)));
  const int half = static_cast<int>(std::floor(0.5 * sample_spacing_m / scan.range_res_m));
  const int last = scan.intensities.cols - 1;
  std::vector<int> candidates;
  for (int a = 0; a < scan.intensities.rows; ++a) {
    const uint8_t* in = scan.intensities.ptr<uint8_t>(a);
    uint8_t* kept = out.intensities.ptr<uint8_t>(a);
    candidates.clear();
    for (int j = first_bin; j < scan.intensities.cols; ++j)
      if (in[j] >= filter.min_intensity) candidates.push_back(j);
    const std::size_t k = std::min<std::size_t>(filter.k, candidates.size());
    std::partial_sort(candidates.begin(), candidates.begin() + k, candidates.end(),
                      [in](int l, int r) { return in[l] > in[r] || (in[l] == in[r] && l < r); });
    for (std::size_t i = 0; i < k; ++i) {
      const int j = candidates[i];
      for (int w = std::max(0, j - half); w <= std::min(last, j + half); ++w)
        kept[w] = std::max(kept[w], in[j]);
    }
  }
  return out;
}

}  // namespace rall::datasets
