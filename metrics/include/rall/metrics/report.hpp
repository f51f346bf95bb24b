#pragma once
// Every metric as JSON, with units in the key names, and the one evaluation that `rall evaluate`
// and the tables run: ATE, KITTI drift, RPG relative error, RPE and (with covariances) NEES.
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "rall/metrics/ate.hpp"
#include "rall/metrics/kitti_drift.hpp"
#include "rall/metrics/nees.hpp"
#include "rall/metrics/offset_error.hpp"
#include "rall/metrics/rpe.hpp"
#include "rall/metrics/rpg_relative.hpp"

namespace rall::metrics {

nlohmann::json to_json(const AteResult& r);
nlohmann::json to_json(const KittiResult& r);
nlohmann::json to_json(const RpgResult& r);
nlohmann::json to_json(const RpeResult& r);
nlohmann::json to_json(const NeesResult& r);
nlohmann::json to_json(const OffsetErrorResult& r);

struct EvaluationOptions {
  Alignment ate_align = Alignment::kNone;
  std::vector<int> kitti_lengths_m = kitti_default_lengths();
  std::size_t kitti_step_frames = 10;
  RpgOptions rpg;
  RpeOptions rpe;  // evo's defaults: 1 frame, consecutive pairs
};

// Every metric over the common prefix, keeping the per-frame ATE errors and per-segment KITTI
// errors so callers can pool them across sequences without computing them again.
struct TrajectoryEvaluation {
  std::size_t frames = 0;
  double length_m = 0;
  AteErrors ate;
  std::vector<KittiSegmentError> kitti_segments;
  RpgResult rpg;
  RpeResult rpe;
  std::optional<NeesResult> nees;
};

TrajectoryEvaluation evaluate_trajectory_parts(const Trajectory& gt, const Trajectory& est,
                                               const std::optional<std::vector<Cov3>>& covariances,
                                               const EvaluationOptions& options);
nlohmann::json to_json(const TrajectoryEvaluation& evaluation, const EvaluationOptions& options);

// {"frames", "length_m", "ate", "kitti", "rpg", "rpe"[, "nees"]} over the common prefix.
nlohmann::json evaluate_trajectory(const Trajectory& gt, const Trajectory& est,
                                   const std::optional<std::vector<Cov3>>& covariances,
                                   const EvaluationOptions& options);

}  // namespace rall::metrics
