#pragma once
// Pairing an estimate with its ground truth by timestamp, as evo's `associate_trajectories`
// does (its --t_max_diff and --t_offset): each stamp of the shorter trajectory takes the nearest
// stamp of the longer one, shifted by the offset, and the pair is kept when the two lie within
// max_diff_s. Pairs are then made one to one: when two stamps chose the same partner, the
// closer keeps it (evo keeps both).
#include <cstddef>
#include <vector>

#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

struct AssociationOptions {
  double max_diff_s = 0.125;  // half a frame period at 4 Hz
  double offset_s = 0.0;      // added to the estimate's stamps before matching
};

struct Association {
  std::vector<std::size_t> gt_index;  // pair k: gt_index[k] with est_index[k], in GT order
  std::vector<std::size_t> est_index;
  std::size_t gt_unmatched = 0;
  std::size_t est_unmatched = 0;
  double max_abs_diff_s = 0.0;  // over the kept pairs, offset applied
};

// Both stamp lists must be non-decreasing (throws std::invalid_argument naming which is not).
Association associate_by_stamp(const std::vector<double>& gt_stamps_s,
                               const std::vector<double>& est_stamps_s,
                               const AssociationOptions& options = {});

// The paired poses (and stamps) of both trajectories, in pair order.
Trajectory select_poses(const Trajectory& trajectory, const std::vector<std::size_t>& indices);

}  // namespace rall::metrics
