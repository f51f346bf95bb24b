// The paper's tables over `rall track` runs: odometric drift, relative error, timing, efficiency.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include "rall/tools/paper_tables.hpp"
#include "rall/tools/tracking_table.hpp"

namespace rall::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double number_or_nan(const json& v) {
  return v.is_number() ? v.get<double>() : std::nan("");
}

std::string radar_source_of(const std::vector<const TrackRun*>& runs) {
  std::set<std::string> sources;
  for (const TrackRun* r : runs) sources.insert(r->report.value("radar_source", "unknown"));
  return combined_radar_source(sources);
}

std::vector<std::string> present_columns(const std::vector<const TrackRun*>& runs) {
  std::vector<std::string> out;
  for (const std::string& c : tracking_columns())
    for (const TrackRun* r : runs)
      if (r->column == c) {
        out.push_back(c);
        break;
      }
  return out;
}

std::vector<const TrackRun*> select(const std::vector<TrackRun>& runs,
                                    bool (*keep)(const std::string& sequence)) {
  std::vector<const TrackRun*> out;
  for (const TrackRun& r : runs)
    if (keep(r.report.value("sequence", ""))) out.push_back(&r);
  return out;
}

bool is_robotcar(const std::string& sequence) {
  return sequence.rfind("oxford", 0) == 0;
}

// Segment-weighted KITTI drift over runs: {"trans_pct", "rot_deg_per_m", "segments"}.
json pooled_kitti(const std::vector<const TrackRun*>& runs, const char* length) {
  double trans = 0, rot = 0, segments = 0;
  for (const TrackRun* r : runs) {
    const json& k = json_lookup(r->report, {"kitti"});
    const json& at = length == nullptr ? k : json_lookup(k, {"per_length", length});
    const json& n = json_lookup(at, {"segments"});
    if (!n.is_number() || n.get<double>() <= 0) continue;
    trans += n.get<double>() * number_or_nan(json_lookup(at, {"trans_pct"}));
    rot += n.get<double>() * (length == nullptr
                                  ? number_or_nan(json_lookup(at, {"rot_deg_per_m"}))
                                  : number_or_nan(json_lookup(at, {"rot_deg_per_100m"})) / 100.0);
    segments += n.get<double>();
  }
  if (segments <= 0) return nullptr;
  return {{"trans_pct", trans / segments},
          {"rot_deg_per_m", rot / segments},
          {"segments", static_cast<int>(segments)}};
}

// Two cells: translation % and rotation deg/m of a pooled drift, dashes when absent.
void push_drift_cells(std::vector<std::string>& row, const json& k) {
  row.push_back(k.is_object() ? fixed_text(k.at("trans_pct").get<double>(), 4) : "–");
  row.push_back(k.is_object() ? fixed_text(k.at("rot_deg_per_m").get<double>(), 4) : "–");
}

// The paper's name of our column in its drift and relative-error tables.
std::string paper_method_of(const std::string& column) {
  return column == kRallL3Column ? "RaLL" : column;
}

}  // namespace

std::vector<std::string> columns_in_order(const json& by_column) {
  std::vector<std::string> out;
  for (const std::string& c : tracking_columns())
    if (by_column.contains(c)) out.push_back(c);
  for (const auto& [key, value] : by_column.items())
    if (std::find(out.begin(), out.end(), key) == out.end()) out.push_back(key);
  return out;
}

std::vector<TrackRun> read_track_runs(const fs::path& track_dir) {
  std::vector<TrackRun> runs;
  if (!fs::is_directory(track_dir)) return runs;
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(track_dir))
    if (entry.is_directory() && fs::exists(entry.path() / "report.json"))
      folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  for (const fs::path& folder : folders) {
    std::ifstream in(folder / "report.json");
    json report = json::parse(in, nullptr, false);
    if (report.is_discarded() || !report.contains("method")) {
      std::cerr << "skipped " << folder.string() << ": report.json is not a track report\n";
      continue;
    }
    const json& m = report["method"];
    const json& training = m.value("training", json());
    const auto column = tracking_column(
        m.value("filter", ""), m.value("measurement", ""),
        training.is_string() ? std::optional<std::string>(training.get<std::string>())
                             : std::nullopt);
    if (!column) continue;
    runs.push_back({folder.filename().string(), *column, std::move(report)});
  }
  return runs;
}

PaperTable drift_table(const std::vector<TrackRun>& all, const json& paper_values) {
  const auto runs = select(all, is_robotcar);
  PaperTable t{"odometric_drift", json::object(), {}};
  const json& paper = json_lookup(paper_values, {"odometric_drift_100m"});
  json pooled = json::object(), per_sequence = json::object();
  for (const std::string& column : present_columns(runs)) {
    std::vector<const TrackRun*> of_column;
    for (const TrackRun* r : runs)
      if (r->column == column) of_column.push_back(r);
    pooled[column] = {{"kitti_100_800m", pooled_kitti(of_column, nullptr)},
                      {"kitti_100m", pooled_kitti(of_column, "100")},
                      {"runs", of_column.size()}};
    for (const TrackRun* r : of_column)
      per_sequence[r->report.value("sequence", "?")][column] = {
          {"kitti_100_800m", pooled_kitti({r}, nullptr)},
          {"kitti_100m", pooled_kitti({r}, "100")},
          {"run", r->run}};
  }
  t.data = {{"pooled", pooled},
            {"per_sequence", per_sequence},
            {"radar_source", radar_source_of(runs)},
            {"definition",
             "KITTI drift (kitti-odom-eval): translation error in % of the segment length and "
             "rotation error in deg per m over segments starting every 10 frames; pooled over "
             "segments of all RobotCar runs of a method"}};
  TableDocument& d = t.doc = document_with_banner(
      "Odometric drift of the localized tracks (RobotCar)", t.data["radar_source"],
      {"Generated by `rall reproduce tables` from `rall track` reports; do not edit. The "
       "paper's text defines its drift over segments of 100–800 m, its caption says 100 m: "
       "both are given. The paper's rows are its own and the literature's on real radar."});
  TableSection s;
  s.heading = "Drift pooled over the RobotCar sequences";
  s.label = "tab:odometric-drift";
  s.grid.header = {"Method",     "100–800 m: trans. (%)", "rot. (°/m)", "100 m: trans. (%)",
                   "rot. (°/m)", "Paper: trans. (%)",     "rot. (°/m)"};
  if (paper.is_object())
    for (const auto& [name, v] : paper.items()) {
      if (name.front() == '_') continue;
      s.grid.rows.push_back({name + " (paper)", "–", "–", "–", "–",
                             number_text(v.value("drift_trans_pct", json()), "–", 4),
                             number_text(v.value("drift_rot_deg_per_m", json()), "–", 4)});
    }
  s.grid.rule_before_row.push_back(s.grid.rows.size());
  for (const std::string& column : columns_in_order(pooled)) {
    const json& v = pooled[column];
    std::vector<std::string> row = {column};
    push_drift_cells(row, v["kitti_100_800m"]);
    push_drift_cells(row, v["kitti_100m"]);
    const json& p = json_lookup(paper, {paper_method_of(column)});
    row.push_back(number_text(json_lookup(p, {"drift_trans_pct"}), "–", 4));
    row.push_back(number_text(json_lookup(p, {"drift_rot_deg_per_m"}), "–", 4));
    s.grid.rows.push_back(row);
  }
  d.sections.push_back(s);
  TableSection q;
  q.heading = "Per sequence (100–800 m: trans. % / rot. °/m)";
  q.grid.header = {"Sequence"};
  const auto columns = present_columns(runs);
  for (const auto& c : columns) q.grid.header.push_back(c);
  for (const auto& [sequence, row] : per_sequence.items()) {
    std::vector<std::string> cells = {sequence};
    for (const auto& c : columns) {
      const json& k = json_lookup(row, {c.c_str(), "kitti_100_800m"});
      cells.push_back(k.is_object() ? fixed_text(k["trans_pct"].get<double>(), 3) + " / " +
                                          fixed_text(k["rot_deg_per_m"].get<double>(), 4)
                                    : "–");
    }
    q.grid.rows.push_back(cells);
  }
  d.sections.push_back(q);
  return t;
}

PaperTable relative_error_table(const std::vector<TrackRun>& runs, const json& paper_values) {
  PaperTable t{"relative_error", json::object(), {}};
  const json& paper = json_lookup(paper_values, {"relative_error_vs_pharao"});
  json rows = json::object();
  std::vector<const TrackRun*> used;
  for (const TrackRun& r : runs) {
    const auto name = paper_sequence_name(r.report.value("sequence", ""));
    if (!name || (*name != "DCC-02" && *name != "Riverside-02")) continue;
    const json& rpg = json_lookup(r.report, {"rpg"});
    rows[r.report.value("sequence", "")][r.column] = {
        {"rel_trans_pct_mean", json_lookup(rpg, {"trans_pct_mean"})},
        {"rel_rot_deg_mean", json_lookup(rpg, {"yaw_deg_mean"})},
        {"distances_m", json_lookup(rpg, {"lengths_m"})},
        {"path_length_m", json_lookup(rpg, {"path_length_m"})},
        {"alignment", json_lookup(rpg, {"align"})},
        {"run", r.run}};
    used.push_back(&r);
  }
  t.data = {{"rows", rows},
            {"radar_source", radar_source_of(used)},
            {"definition",
             "rpg_trajectory_evaluation's relative error: its default distances (10, 20, 30, 40 "
             "and 50 % of the path length), sim(3)-aligned sub-trajectories; translation in % of "
             "the distance, rotation (yaw) in deg, means over every distance's segments"}};
  TableDocument& d = t.doc = document_with_banner(
      "Relative error by distance travelled (MulRan)", t.data["radar_source"],
      {"Generated by `rall reproduce tables` from `rall track` reports. The distances "
       "are rpg_trajectory_evaluation's defaults for each run's own path, so a run over "
       "part of a sequence uses shorter distances than the paper's whole sequences."});
  TableSection s;
  s.heading = "Relative error against PhaRaO";
  s.label = "tab:relative-error";
  s.grid.header = {"Sequence", "Method", "Trans. (%)", "Rot. (°)", "Distances (m)"};
  for (const char* sequence : {"DCC-02", "Riverside-02"}) {
    const json& p = json_lookup(paper, {sequence});
    if (p.is_object())
      for (const auto& [method, v] : p.items())
        s.grid.rows.push_back({sequence, method + " (paper)",
                               number_text(v.value("rel_trans_pct_mean", json())),
                               number_text(v.value("rel_rot_deg_mean", json())), "whole sequence"});
    for (const auto& [seq, cells] : rows.items()) {
      if (paper_sequence_name(seq).value_or("") != sequence) continue;
      for (const std::string& column : tracking_columns()) {
        if (!cells.contains(column)) continue;
        const json& c = cells[column];
        std::string distances;
        if (c["distances_m"].is_array())
          for (const auto& l : c["distances_m"])
            distances += (distances.empty() ? "" : ", ") + fixed_text(l.get<double>(), 0);
        s.grid.rows.push_back({seq, column, number_text(c["rel_trans_pct_mean"]),
                               number_text(c["rel_rot_deg_mean"]), distances});
      }
    }
    if (std::string(sequence) == "DCC-02") s.grid.rule_before_row.push_back(s.grid.rows.size());
  }
  d.sections.push_back(s);
  return t;
}

}  // namespace rall::tools
