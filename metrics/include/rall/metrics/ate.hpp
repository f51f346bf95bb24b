#pragma once
// Absolute trajectory error over the common prefix of GT and estimate.
// Translation: Euclidean distance of positions after alignment. Rotation: the geodesic angle of
// R_gt^T R_est (for planar poses, the wrapped heading difference).
#include <cstddef>
#include <vector>

#include "rall/metrics/alignment.hpp"

namespace rall::metrics {

struct AteResult {
  Alignment align = Alignment::kNone;
  std::size_t frames = 0;
  double trans_rmse_m = 0, trans_median_m = 0, trans_mean_m = 0, trans_max_m = 0;
  double rot_rmse_deg = 0, rot_median_deg = 0, rot_mean_deg = 0;
};

struct AteErrors {
  std::vector<double> trans_m;
  std::vector<double> rot_deg;
};

AteErrors ate_errors(const Trajectory& gt, const Trajectory& est, Alignment align);
AteResult summarize_ate(const AteErrors& errors, Alignment align);
AteResult compute_ate(const Trajectory& gt, const Trajectory& est, Alignment align);

}  // namespace rall::metrics
