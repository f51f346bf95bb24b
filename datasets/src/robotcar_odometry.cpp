#include "rall/datasets/robotcar_odometry.hpp"

#include <charconv>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "rall/base/input_error.hpp"
#include "rall/datasets/sweep_instant.hpp"

namespace rall::datasets {
namespace {

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string field = line.substr(start, comma == std::string::npos ? comma : comma - start);
    const std::size_t first = field.find_first_not_of(" \t");
    const std::size_t last = field.find_last_not_of(" \t");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last + 1 - first));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

template <typename T>
bool parse_number(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end && !text.empty();
}

struct Columns {
  std::size_t source, destination, x, y, yaw, count;
};

Columns find_columns(const std::filesystem::path& csv, const std::vector<std::string>& header) {
  const auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    return header.size();
  };
  const char* names[] = {"source_radar_timestamp", "destination_radar_timestamp", "x", "y", "yaw"};
  std::size_t found[5];
  std::string missing;
  for (int k = 0; k < 5; ++k) {
    found[k] = index_of(names[k]);
    if (found[k] == header.size()) missing += std::string(missing.empty() ? "" : ", ") + names[k];
  }
  if (!missing.empty()) {
    base::throw_input_error(csv.string(), 1,
                            "missing column(s) " + missing +
                                " (expected a header naming source_radar_timestamp, "
                                "destination_radar_timestamp, x, y and yaw)");
  }
  return {found[0], found[1], found[2], found[3], found[4], header.size()};
}

}  // namespace

std::vector<RobotCarOdometryRow> read_robotcar_radar_odometry(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) base::throw_input_error(csv.string(), 0, "cannot open (expected radar_odometry.csv)");
  std::string line;
  if (!std::getline(in, line)) {
    base::throw_input_error(csv.string(), 0, "empty file (expected a header line)");
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const Columns col = find_columns(csv, split_fields(line));

  std::vector<RobotCarOdometryRow> rows;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::vector<std::string> fields = split_fields(line);
    if (fields.size() != col.count) {
      base::throw_input_error(csv.string(), number,
                              "expected " + std::to_string(col.count) +
                                  " comma-separated fields as in the header, got " +
                                  std::to_string(fields.size()));
    }
    RobotCarOdometryRow row;
    if (!parse_number(fields[col.source], row.source_us) ||
        !parse_number(fields[col.destination], row.destination_us)) {
      base::throw_input_error(csv.string(), number, "radar timestamps must be integers");
    }
    if (!parse_number(fields[col.x], row.x) || !parse_number(fields[col.y], row.y) ||
        !parse_number(fields[col.yaw], row.yaw)) {
      base::throw_input_error(csv.string(), number, "x, y and yaw must be numbers");
    }
    rows.push_back(row);
  }
  return rows;
}

core::Pose2 robotcar_to_project_frame(const RobotCarOdometryRow& row) {
  return {row.x, -row.y, core::wrap_angle(-row.yaw)};
}

RobotCarTrajectory integrate_robotcar_odometry(const std::vector<RobotCarOdometryRow>& rows,
                                               const std::vector<int64_t>& scan_stamps_us,
                                               const core::Pose2& start) {
  for (std::size_t i = 1; i < scan_stamps_us.size(); ++i) {
    if (scan_stamps_us[i] <= scan_stamps_us[i - 1]) {
      throw std::invalid_argument("integrate_robotcar_odometry: scan stamps must increase (" +
                                  std::to_string(scan_stamps_us[i]) + " follows " +
                                  std::to_string(scan_stamps_us[i - 1]) + ")");
    }
  }
  std::map<std::pair<int64_t, int64_t>, const RobotCarOdometryRow*> by_pair;
  for (const RobotCarOdometryRow& row : rows) {
    by_pair.emplace(std::make_pair(row.destination_us, row.source_us), &row);
  }

  RobotCarTrajectory out;
  if (scan_stamps_us.empty()) return out;
  out.stamps_us.push_back(scan_stamps_us.front());
  out.poses.push_back(start);
  for (std::size_t i = 1; i < scan_stamps_us.size(); ++i) {
    const auto it = by_pair.find({scan_stamps_us[i - 1], scan_stamps_us[i]});
    if (it == by_pair.end()) break;
    out.poses.push_back(core::compose(out.poses.back(), robotcar_to_project_frame(*it->second)));
    out.stamps_us.push_back(scan_stamps_us[i]);
    ++out.joined;
  }
  return out;
}

metrics::Trajectory to_metrics_trajectory(const RobotCarTrajectory& trajectory) {
  metrics::Trajectory out;
  for (std::size_t i = 0; i < trajectory.poses.size(); ++i) {
    const core::Pose2& p = trajectory.poses[i];
    out.poses.push_back(metrics::pose_from_xytheta(p.x, p.y, p.theta));
    const int64_t mid_ns =
        to_mid_sweep_ns(trajectory.stamps_us[i] * 1000, SweepStamp::kFirstAzimuth);
    out.stamps_s.push_back(static_cast<double>(mid_ns) * 1e-9);
  }
  return out;
}

}  // namespace rall::datasets
