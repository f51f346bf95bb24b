#pragma once
// The robustness side of `rall track`'s outputs: odometry.csv (per frame: the odometry's status,
// features, inliers, near-return fraction, whether the scan was informative, the prediction's
// process noise, the measurement's σ and the particles' ESS) and report.json's blocks on them
// (odometry status counts and process noise, recoveries with their errors and false trips,
// faults, NEES on tracked frames, fractions of frames within 1, 2 and 4 m).
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "rall/core/tracking/scan_fault.hpp"
#include "rall/core/tracking/track_record.hpp"

namespace rall::tools {

// A recovery declared while the error was below this was not needed: a false trip.
constexpr double kFalseTripBoundM = 2.0;
// NEES is judged on frames tracked within this of GT (beyond, the filter is lost, not
// over-confident).
constexpr double kTrackedBoundM = 4.0;

void write_odometry_csv(const std::filesystem::path& path, const core::TrackRecord& record,
                        int first);
// {"status_counts", "rejected_steps", "process_sigma": {mean_x_m, ..., max_theta_deg}}
nlohmann::json odometry_summary(const core::TrackRecord& record);
// {"enabled", "frames", "events": [...], "count", "false_trips", "false_trip_bound_m"}
nlohmann::json recovery_summary(const core::TrackRecord& record, int first, bool enabled);
nlohmann::json faults_summary(const std::vector<core::ScanFault>& faults);
// {"mean_tracked", "tracked_frames", "tracked_bound_m"}
nlohmann::json nees_tracked(const core::TrackRecord& record);
// {"fraction_within_1m", "fraction_within_2m", "fraction_within_4m"}
nlohmann::json fractions_within(const std::vector<double>& trans_errors_m);

}  // namespace rall::tools
