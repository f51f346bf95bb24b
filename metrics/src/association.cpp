#include "rall/metrics/association.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rall::metrics {
namespace {

void require_sorted(const std::vector<double>& stamps, const char* which) {
  for (std::size_t i = 1; i < stamps.size(); ++i)
    if (stamps[i] < stamps[i - 1])
      throw std::invalid_argument(std::string(which) + " stamps decrease at pose " +
                                  std::to_string(i) + " (" + std::to_string(stamps[i - 1]) +
                                  " s, then " + std::to_string(stamps[i]) + " s)");
}

// Index of the element of sorted `values` nearest to `x` (the first of equals, as argmin).
std::size_t nearest(const std::vector<double>& values, double x) {
  const auto above = std::lower_bound(values.begin(), values.end(), x);
  if (above == values.begin()) return 0;
  if (above == values.end()) return values.size() - 1;
  const std::size_t j = static_cast<std::size_t>(above - values.begin());
  return x - values[j - 1] <= values[j] - x ? j - 1 : j;
}

}  // namespace

Association associate_by_stamp(const std::vector<double>& gt_stamps_s,
                               const std::vector<double>& est_stamps_s,
                               const AssociationOptions& options) {
  require_sorted(gt_stamps_s, "GT");
  require_sorted(est_stamps_s, "estimate");
  Association a;
  if (gt_stamps_s.empty() || est_stamps_s.empty()) {
    a.gt_unmatched = gt_stamps_s.size();
    a.est_unmatched = est_stamps_s.size();
    return a;
  }
  std::vector<double> est = est_stamps_s;
  for (double& s : est) s += options.offset_s;
  const bool gt_shorter = gt_stamps_s.size() <= est.size();
  const std::vector<double>& shorter = gt_shorter ? gt_stamps_s : est;
  const std::vector<double>& longer = gt_shorter ? est : gt_stamps_s;

  // partner[j]: the shorter-side index that holds longer-side stamp j (closest wins).
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> partner(longer.size(), kNone);
  for (std::size_t i = 0; i < shorter.size(); ++i) {
    const std::size_t j = nearest(longer, shorter[i]);
    const double diff = std::abs(longer[j] - shorter[i]);
    if (diff > options.max_diff_s) continue;
    if (partner[j] == kNone || diff < std::abs(longer[j] - shorter[partner[j]])) partner[j] = i;
  }
  for (std::size_t j = 0; j < longer.size(); ++j) {
    if (partner[j] == kNone) continue;
    const std::size_t i = partner[j];
    a.gt_index.push_back(gt_shorter ? i : j);
    a.est_index.push_back(gt_shorter ? j : i);
    a.max_abs_diff_s = std::max(a.max_abs_diff_s, std::abs(longer[j] - shorter[i]));
  }
  a.gt_unmatched = gt_stamps_s.size() - a.gt_index.size();
  a.est_unmatched = est_stamps_s.size() - a.est_index.size();
  return a;
}

Trajectory select_poses(const Trajectory& trajectory, const std::vector<std::size_t>& indices) {
  Trajectory out;
  for (std::size_t i : indices) {
    out.poses.push_back(trajectory.poses.at(i));
    if (!trajectory.stamps_s.empty()) out.stamps_s.push_back(trajectory.stamps_s.at(i));
  }
  return out;
}

}  // namespace rall::metrics
