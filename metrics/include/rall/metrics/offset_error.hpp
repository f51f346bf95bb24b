#pragma once
// Mean absolute per-axis error of offset estimates (x, y in metres in the robot frame, theta in
// degrees, wrapped), the figure of the paper's ablation and large-offset tables.
#include <cstddef>
#include <vector>

namespace rall::metrics {

struct Offset {
  double x_m, y_m, theta_rad;
};

struct OffsetErrorResult {
  std::size_t samples = 0;
  double x_mean_abs_m = 0, y_mean_abs_m = 0, theta_mean_abs_deg = 0;
};

OffsetErrorResult compute_offset_error(const std::vector<Offset>& estimated,
                                       const std::vector<Offset>& truth);

}  // namespace rall::metrics
