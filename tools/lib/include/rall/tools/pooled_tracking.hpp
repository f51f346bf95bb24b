#pragma once
// The global table's pooled rows (RobotCar-all, MulRan-all, All): ATE RMSE and median over the
// frames of every sequence of a group, from each run's per-frame errors (errors.csv).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "rall/tools/paper_tables.hpp"
#include "rall/tools/table_document.hpp"

namespace rall::tools {

// A run's errors.csv (frame, distance_m, trans_error_m, rot_error_deg, gt pose ...), per frame.
struct FrameErrors {
  std::vector<double> distance_m, trans_m, rot_deg;
};
// Throws base::InputError naming the file and line of a malformed row.
FrameErrors read_errors_csv(const std::filesystem::path& path);

// {group: {column: {"trans_rmse_m", "rot_rmse_deg", "trans_median_m", "rot_median_deg",
// "frames", "sequences": [...]}}} over the runs (read_track_runs of track_dir) whose folder has
// an errors.csv; groups without runs are absent. Throws base::InputError naming a malformed
// errors.csv and its line.
nlohmann::json pooled_tracking_rows(const std::vector<TrackRun>& runs,
                                    const std::filesystem::path& track_dir);

// The pooled rows beside the paper's (global_trajectory.rows["RobotCar-all"] ...).
TableSection pooled_rows_section(const nlohmann::json& pooled, const nlohmann::json& paper_values);

}  // namespace rall::tools
