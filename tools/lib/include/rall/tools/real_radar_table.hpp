#pragma once
// `rall table real`'s statistics and its Markdown: offset errors per scan (the network, MAD and
// zero prediction on real scans and on simulated scans at the same poses and offsets) to mean,
// median and a 95 % bootstrap interval over scans, and real_radar.md / .tex from real_radar.json.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rall/tools/table_document.hpp"

namespace rall::tools {

// One measured offset: estimate minus truth, (m, m, deg).
using OffsetErrorXyt = std::array<double, 3>;

// per_scan[s]: the errors of scan s's offsets. Keys: scans, offsets, mean_abs_{x_m,y_m,theta_deg}
// with ci95_* = [lo, hi] (2 000 bootstrap resamples of the scans, or of the offsets when there
// is a single scan: bootstrap_unit says which), median_abs_*, fraction_within_1m_1deg (|error
// translation| <= 1 m and |dtheta| <= 1 deg). Throws std::invalid_argument on no errors.
nlohmann::json offset_error_stats(const std::vector<std::vector<OffsetErrorXyt>>& per_scan,
                                  uint64_t seed);

// real_radar.{md,tex} from real_radar.json: one table per offset-range block and place, with
// how its ground truth was obtained, and the verdict of the RobotCar gate.
TableDocument real_radar_document(const nlohmann::json& report);

// render_markdown(real_radar_document(report)).
std::string real_radar_markdown(const nlohmann::json& report);

}  // namespace rall::tools
