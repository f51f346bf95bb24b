#pragma once
// `rall evaluate --plot DIR`: the pictures of one evaluation, each with the CSV of its numbers.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "rall/metrics/alignment.hpp"
#include "rall/metrics/trajectory.hpp"

namespace rall::tools {

// DIR/trajectory_error.{png,csv}: the estimate (after the ATE alignment) coloured by its
// translation error, over the map when `map_json` is given, else on a blank canvas;
// DIR/error_vs_distance.{png,csv}; DIR/kitti_drift.{png,csv}: drift per segment length from
// the report's kitti block. Returns the files written.
std::vector<std::filesystem::path> write_evaluation_plots(
    const std::filesystem::path& dir, const metrics::Trajectory& gt, const metrics::Trajectory& est,
    metrics::Alignment align, const nlohmann::json& report, const std::string& map_json);

}  // namespace rall::tools
