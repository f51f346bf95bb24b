#include "rall/tools/pooled_tracking.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "rall/base/input_error.hpp"
#include "rall/tools/paper_tables.hpp"
#include "rall/tools/tracking_table.hpp"

namespace rall::tools {

namespace fs = std::filesystem;
using nlohmann::json;

FrameErrors read_errors_csv(const fs::path& path) {
  std::ifstream in(path);
  if (!in) base::throw_input_error(path.string(), 0, "cannot read");
  FrameErrors e;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 || line.empty()) continue;  // header
    std::istringstream fields(line);
    std::string cell;
    std::vector<double> values;
    while (std::getline(fields, cell, ',')) {
      try {
        values.push_back(std::stod(cell));
      } catch (const std::exception&) {
        base::throw_input_error(path.string(), number, "not a number: '" + cell + "'");
      }
    }
    if (values.size() < 4)
      base::throw_input_error(path.string(), number,
                              "expected frame,distance_m,trans_error_m,rot_error_deg,...");
    e.distance_m.push_back(values[1]);
    e.trans_m.push_back(values[2]);
    e.rot_deg.push_back(values[3]);
  }
  return e;
}

namespace {

double rmse(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x * x;
  return v.empty() ? std::nan("") : std::sqrt(s / v.size());
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  if (v.size() % 2 == 1) return v[mid];
  const double upper = v[mid];
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}

const char* const kGroups[] = {"RobotCar-all", "MulRan-all", "All"};

}  // namespace

json pooled_tracking_rows(const std::vector<TrackRun>& runs, const fs::path& track_dir) {
  std::map<std::string, std::map<std::string, FrameErrors>> pooled;
  std::map<std::string, std::map<std::string, std::vector<std::string>>> sequences;
  for (const TrackRun& run : runs) {
    const fs::path csv = track_dir / run.run / "errors.csv";
    if (!fs::exists(csv)) continue;
    const FrameErrors e = read_errors_csv(csv);
    const std::string sequence = run.report.value("sequence", "");
    const std::string group = sequence.rfind("oxford", 0) == 0 ? "RobotCar-all" : "MulRan-all";
    for (const std::string& g : {group, std::string("All")}) {
      FrameErrors& p = pooled[g][run.column];
      p.trans_m.insert(p.trans_m.end(), e.trans_m.begin(), e.trans_m.end());
      p.rot_deg.insert(p.rot_deg.end(), e.rot_deg.begin(), e.rot_deg.end());
      sequences[g][run.column].push_back(sequence);
    }
  }
  json out = json::object();
  for (const auto& [group, columns] : pooled)
    for (const auto& [column, e] : columns)
      out[group][column] = {
          {"trans_rmse_m", rmse(e.trans_m)},     {"rot_rmse_deg", rmse(e.rot_deg)},
          {"trans_median_m", median(e.trans_m)}, {"rot_median_deg", median(e.rot_deg)},
          {"frames", e.trans_m.size()},          {"sequences", sequences[group][column]}};
  return out;
}

TableSection pooled_rows_section(const json& pooled, const json& paper_values) {
  TableSection s;
  s.heading = "Pooled rows: RMSE / median over every frame of a group (m / °)";
  s.paragraphs = {
      "Each cell pools the per-frame errors (errors.csv) of every run of the group; "
      "Sequences counts the runs pooled. \"Paper\": the paper's "
      "RobotCar-all, MulRan-all and All sequence rows."};
  s.label = "tab:global-pooled";
  s.grid.header = {"Group", "Method", "RMSE", "Median", "Sequences", "Paper RMSE", "Paper median"};
  s.grid.align = {ColumnAlign::kLeft,  ColumnAlign::kLeft,  ColumnAlign::kRight,
                  ColumnAlign::kRight, ColumnAlign::kRight, ColumnAlign::kRight,
                  ColumnAlign::kRight};
  for (const char* group : kGroups) {
    if (!pooled.contains(group)) continue;
    if (!s.grid.rows.empty()) s.grid.rule_before_row.push_back(s.grid.rows.size());
    for (const std::string& column : tracking_columns()) {
      if (!pooled[group].contains(column)) continue;
      const json& c = pooled[group][column];
      const json& p = json_lookup(paper_values, {"global_trajectory", "rows", group, column});
      s.grid.rows.push_back({group, column, pair_text(c, "trans_rmse_m", "rot_rmse_deg"),
                             pair_text(c, "trans_median_m", "rot_median_deg"),
                             std::to_string(c["sequences"].size()),
                             pair_text(p, "trans_rmse_m", "rot_rmse_deg"),
                             pair_text(p, "trans_median_m", "rot_median_deg")});
    }
  }
  return s;
}

}  // namespace rall::tools
