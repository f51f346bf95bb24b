#pragma once
// The paper's "Our RO" columns regenerated: the release's dead-reckoning odometry
// (*_odom_pose.txt) evaluated against GT for the 13 test sequences, plus pooled rows.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "rall/metrics/report.hpp"
#include "rall/tools/table_document.hpp"

namespace rall::tools {

struct RoTableOptions {
  std::filesystem::path release_root;  // the release's data folder (rall-official)
  metrics::EvaluationOptions evaluation;
  int threads = 2;
};

// {"rows": {name: {"frames", "gt_frames", "est_frames", "length_m", "ate", "kitti", "rpg",
// "rpe"}}, "pooled": {...}, "inputs": [paths]} ; pooled rows (RobotCar-all, MulRan-all, All) pool
// every frame for ATE and every segment for KITTI.
nlohmann::json build_ro_table(const RoTableOptions& options);

// The table beside the paper's values (paper_values may be null: then no paper values), with
// rows whose ATE differs from the paper by more than `flag_threshold` flagged.
TableDocument ro_table_document(const nlohmann::json& table, const nlohmann::json& paper_values,
                                double flag_threshold = 0.01);

// render_markdown(ro_table_document(table, paper_values, flag_threshold)).
std::string render_ro_markdown(const nlohmann::json& table, const nlohmann::json& paper_values,
                               double flag_threshold = 0.01);

}  // namespace rall::tools
