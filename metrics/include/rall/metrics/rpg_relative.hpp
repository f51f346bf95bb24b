#pragma once
// Relative error by distance travelled, as rpg_trajectory_evaluation computes it by default:
//  - sub-trajectory lengths: 10, 20, 30, 40 and 50 % of the GT path length, truncated to two
//    decimals (unless lengths are given);
//  - for every start index the end is the index whose GT distance is closest to start + L,
//    accepted only within 0.2 L (the first such index on ties);
//  - the tool's default alignment is sim3 over all frames; only its scale enters the relative
//    errors, multiplying the estimate's relative translation;
//  - error = R_c2 * (inv(G_1^-1 G_2) * (E_1^-1 E_2 scaled)) * R_c2^T with R_c2 the estimate's
//    orientation at the end; translation error in % of L, yaw error = |yaw| in degrees.
// One quirk is kept for fidelity: the tool pairs the k-th accepted end with start index k, so a
// start without an end shifts the pairing of the starts after it.
#include <cstddef>
#include <vector>

#include "rall/metrics/alignment.hpp"

namespace rall::metrics {

struct RpgOptions {
  Alignment align = Alignment::kSim3;  // the tool's default when no eval_cfg.yaml is given
  std::vector<double> lengths_m;       // empty: the tool's percentages of the path length
  std::vector<double> percentages = {0.1, 0.2, 0.3, 0.4, 0.5};
};

struct RpgLengthStats {
  double length_m = 0;
  std::size_t segments = 0;
  double trans_pct_mean = 0, trans_pct_median = 0;
  double yaw_deg_mean = 0, yaw_deg_median = 0;
  double trans_m_mean = 0;
};

struct RpgResult {
  Alignment align = Alignment::kSim3;
  double scale = 1.0;
  double path_length_m = 0;
  std::vector<double> lengths_m;
  // Overall figures pool every segment of every length.
  double trans_pct_mean = 0, trans_pct_median = 0;
  double yaw_deg_mean = 0, yaw_deg_median = 0;
  std::vector<RpgLengthStats> per_length;
};

std::vector<double> rpg_default_lengths(double path_length_m,
                                        const std::vector<double>& percentages);

RpgResult compute_rpg_relative(const Trajectory& gt, const Trajectory& est,
                               const RpgOptions& options = {});

}  // namespace rall::metrics
