#pragma once
// Relative pose error between frames i and i + delta, like evo's `rpe` (translation part and
// angle, delta in frames, no alignment needed): E_i = inv(G_i^-1 G_j) (E_i^-1 E_j).
#include <cstddef>

#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

struct RpeResult {
  std::size_t pairs = 0;
  double trans_mean_m = 0, trans_std_m = 0, trans_rmse_m = 0;
  double rot_mean_deg = 0, rot_std_deg = 0, rot_rmse_deg = 0;
};

RpeResult compute_rpe(const Trajectory& gt, const Trajectory& est, std::size_t delta_frames = 1);

}  // namespace rall::metrics
