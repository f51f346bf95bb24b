#pragma once
// Relative pose error between poses i and j, like evo's `rpe` (translation part and angle, no
// alignment needed): E = inv(G_i^-1 G_j) (E_i^-1 E_j). The pairs follow evo's rules on the GT:
//   frames, consecutive:  i = 0, d, 2d, ... and j = i + d              (evo --delta_unit f)
//   frames, all pairs:    every i, j = i + d                           (--all_pairs)
//   metres, consecutive:  the poses where the GT path since the last one reaches d (--delta_unit m)
//   metres, all pairs:    every i, j the pose whose path from i is nearest d, within tol
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "rall/base/named_choices.hpp"
#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

enum class RpeUnit { kFrames, kMetres };

struct RpeOptions {
  double delta = 1.0;  // frames or metres
  RpeUnit unit = RpeUnit::kFrames;
  bool all_pairs = false;
  double rel_delta_tol = 0.1;  // metres, all pairs: |path - delta| <= rel_delta_tol * delta
};

struct RpeResult {
  RpeOptions options;
  std::size_t pairs = 0;
  double trans_mean_m = 0, trans_std_m = 0, trans_rmse_m = 0;
  double rot_mean_deg = 0, rot_std_deg = 0, rot_rmse_deg = 0;
};

const base::NamedChoices<RpeUnit>& rpe_units();  // frames | m
// frames (or evo's f) | m; throws std::invalid_argument.
RpeUnit parse_rpe_unit(const std::string& name);
std::string rpe_unit_name(RpeUnit unit);

// The (i, j) index pairs over the first n poses of `gt`.
std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const Trajectory& gt, std::size_t n,
                                                           const RpeOptions& options);

RpeResult compute_rpe(const Trajectory& gt, const Trajectory& est, const RpeOptions& options = {});

}  // namespace rall::metrics
