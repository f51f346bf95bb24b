#pragma once
// The paper's tables beyond the global trajectories, each built from run reports (never typed)
// beside the paper's values from paper_values.json: odometric drift, relative error by
// distance, timing, efficiency, large offsets and the architecture ablation. Each builder
// returns the data (JSON, units in the keys) and its document (Markdown and booktabs).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rall/tools/table_document.hpp"

namespace rall::tools {

struct PaperTable {
  std::string stem;  // file name without extension, e.g. "odometric_drift"
  nlohmann::json data;
  TableDocument doc;
};

// "x / y / θ" of the mean absolute errors in a `rall table real` statistics object
// (mean_abs_x_m, mean_abs_y_m, mean_abs_theta_deg); "–" when it is not an object.
std::string mean_abs_xyt_text(const nlohmann::json& stats);

// The keys of an object keyed by tracking column, in the table's column order (tracking_columns),
// then any others (JSON objects keep their keys sorted).
std::vector<std::string> columns_in_order(const nlohmann::json& by_column);

// One finished `rall track` run: its folder name, the table column its method maps to
// (tracking_column) and its report.
struct TrackRun {
  std::string run;
  std::string column;
  nlohmann::json report;
};

// Every subfolder of track_dir with a report.json whose method has a column; others skipped.
std::vector<TrackRun> read_track_runs(const std::filesystem::path& track_dir);

// KITTI drift of the localized tracks on RobotCar sequences, pooled over segments: over
// 100-800 m (the paper's text) and over 100 m only (its caption), beside the paper's rows.
PaperTable drift_table(const std::vector<TrackRun>& runs, const nlohmann::json& paper_values);

// RPG relative error (rpg_trajectory_evaluation's default distances, recorded) on DCC-02 and
// Riverside-02, beside PhaRaO and the paper's RaLL.
PaperTable relative_error_table(const std::vector<TrackRun>& runs,
                                const nlohmann::json& paper_values);

// Milliseconds per frame per module and method (frame-weighted), threads, precision and the
// machines the runs recorded, beside the paper's GPU timing.
PaperTable timing_table(const std::vector<TrackRun>& runs, const nlohmann::json& paper_values);

// The literature's rates beside ours, measured.
PaperTable efficiency_table(const std::vector<TrackRun>& runs, const nlohmann::json& paper_values);

// `rall search` reports pooled per dataset group (RobotCar: oxford-*, MulRan: the others) and
// measurement, beside RSL-Net, PASED and the paper's RaLL; real_reports: `rall table real`
// reports whose rows give the same model's real-radar error (may be empty).
PaperTable large_offsets_table(const std::vector<nlohmann::json>& search_reports,
                               const std::vector<nlohmann::json>& real_reports,
                               const nlohmann::json& paper_values);

// Variants A-D: each {"variant", "F_m", "F_p", "DKF", "weights" (as the real table names
// them), "train_reports": [...]} and one `rall table real` report over their weights.
PaperTable architecture_ablation_table(const std::vector<nlohmann::json>& variants,
                                       const nlohmann::json& real_report,
                                       const nlohmann::json& paper_values);

// The configuration ablation: one `rall table real` report per grid (a model trained for it),
// real and simulated error per grid beside MAD at the same grid; the paper's values exist only
// as a figure, which the table says.
PaperTable configuration_ablation_table(const std::vector<nlohmann::json>& grid_reports,
                                        const nlohmann::json& paper_values);

// The real-radar measurement figures (RobotCar sample, MulRan frame; real and simulated at the
// same poses) of the models behind the tracking columns: a section for the global table.
// column_weights: column -> weights path as the real report names it.
TableSection real_radar_beside_section(
    const nlohmann::json& real_report,
    const std::vector<std::pair<std::string, std::string>>& column_weights);

}  // namespace rall::tools
