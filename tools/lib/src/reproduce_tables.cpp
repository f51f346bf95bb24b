// `rall reproduce tables`: the plan's finished runs merged into every table, plots and the list
// of what is still missing.
#include "rall/tools/reproduce_tables.hpp"

#include <map>
#include <set>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/tools/box_plot.hpp"
#include "rall/tools/json_file.hpp"
#include "rall/tools/line_plot.hpp"
#include "rall/tools/paper_tables.hpp"
#include "rall/tools/pooled_tracking.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/reproduce_plan.hpp"
#include "rall/tools/tracking_table.hpp"

namespace rall::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A box plot when some group has a value (a smoke run's 50 frames have no 100 m segment).
void plot_if_any(const fs::path& png, const std::vector<BoxGroup>& groups,
                 const BoxPlotOptions& options, const fs::path& out,
                 ReproduceTablesSummary& summary) {
  bool any = false;
  for (const BoxGroup& g : groups) any = any || !g.values.empty();
  if (!any) return;
  plot_boxes(png, groups, options);
  summary.tables.push_back(png.lexically_relative(out).string());
}

struct JobStatus {
  json job;  // from plan.json
  bool finished = false;
  std::string why;
};

std::vector<JobStatus> job_statuses(const fs::path& runs, const json& plan) {
  std::vector<JobStatus> out;
  for (const json& j : plan.at("jobs")) {
    PlannedJob job;
    job.id = j.at("id").get<std::string>();
    job.args = j.at("args").get<std::vector<std::string>>();
    job.report = j.at("report").get<std::string>();
    JobStatus s{j, false, ""};
    s.finished = job_is_finished(job, runs, &s.why, InputCheck::kWherePresent);
    out.push_back(std::move(s));
  }
  return out;
}

// The reports of the finished jobs of a kind, and with table: only those made for that table
// (their meta.table).
std::vector<fs::path> report_paths(const std::vector<JobStatus>& jobs, const fs::path& runs,
                                   const std::string& kind, const std::string& table = "") {
  std::vector<fs::path> out;
  for (const JobStatus& s : jobs)
    if (s.finished && s.job.at("kind") == kind &&
        (table.empty() || s.job["meta"].value("table", "") == table))
      out.push_back(runs / s.job.at("report").get<std::string>());
  return out;
}

// Box plot groups in the table's column order.
std::vector<BoxGroup> groups_in_column_order(std::map<std::string, std::vector<double>> values) {
  std::vector<BoxGroup> groups;
  for (const std::string& c : tracking_columns())
    if (values.count(c)) groups.push_back({c, std::move(values[c])});
  return groups;
}

void write_table(const fs::path& out, PaperTable t, const std::vector<fs::path>& inputs,
                 ReproduceTablesSummary& summary) {
  t.data["provenance"] = make_provenance(inputs, t.data.value("radar_source", "none"));
  write_table_files(out, t.stem, t.data, t.doc);
  summary.tables.push_back(t.stem + ".{json,md,tex}");
}

// The model files the plan's track jobs pin, by column (as `rall table real` names them).
std::vector<std::pair<std::string, std::string>> column_models(const json& plan) {
  std::vector<std::pair<std::string, std::string>> out;
  std::set<std::string> seen;
  for (const json& j : plan.at("jobs")) {
    if (j.at("kind") != "track") continue;
    const std::string column = j["meta"].value("method", "");
    if (column == kOurRoColumn || !seen.insert(column).second) continue;
    const std::string model = j["meta"].value("model", "");
    out.emplace_back(column, model.empty() ? "" : "models/" + model + "/model.safetensors");
  }
  return out;
}

// plots/sequences/<sequence>.png: every method's translation error along the distance
// travelled, from the runs' errors.csv.
void plot_errors_along(const fs::path& runs, const fs::path& out, const json& table,
                       ReproduceTablesSummary& summary) {
  static const int colours[][3] = {
      {40, 40, 40}, {0, 140, 255}, {200, 80, 0}, {0, 170, 0}, {220, 0, 160}};
  for (const auto& [sequence, row] : table.at("rows").items()) {
    std::vector<LineSeries> series;
    for (std::size_t c = 0; c < tracking_columns().size(); ++c) {
      const std::string& column = tracking_columns()[c];
      if (!row.contains(column)) continue;
      const fs::path csv = runs / "track" / row[column].value("run", "") / "errors.csv";
      if (!fs::exists(csv)) continue;
      const FrameErrors e = read_errors_csv(csv);
      LineSeries s{column, e.distance_m, e.trans_m, {}};
      std::copy(std::begin(colours[c]), std::end(colours[c]), s.bgr);
      series.push_back(std::move(s));
    }
    if (series.empty()) continue;
    const fs::path png = out / "plots" / "sequences" / (sequence + ".png");
    plot_lines(png, series,
               {sequence + ": translation error along the distance travelled (" +
                    row.begin()->value("radar_source", std::string("?")) + " radar)",
                "distance travelled [m]", "translation error [m]", true, 1000, 450});
    summary.tables.push_back(png.lexically_relative(out).string());
  }
}

void write_global(const fs::path& runs, const fs::path& out, const json& plan,
                  const std::vector<JobStatus>& jobs, const std::vector<TrackRun>& track_runs,
                  const json& paper, ReproduceTablesSummary& summary, bool plots) {
  const auto track_reports = report_paths(jobs, runs, "track");
  if (track_reports.empty()) return;
  json table = build_tracking_table(runs / "track");
  table["pooled_rows"] = pooled_tracking_rows(track_runs, runs / "track");
  table["odometry"] = plan.value("odometry", "icp");
  TableDocument doc = tracking_table_document(table, paper);
  doc.title = "Global trajectories: radar localization on lidar maps";
  doc.sections.insert(doc.sections.begin() + std::min<std::size_t>(2, doc.sections.size()),
                      pooled_rows_section(table["pooled_rows"], paper));
  doc.intro.push_back("The filter is driven by " +
                      std::string(table["odometry"] == "icp" ? "our ICP radar odometry (`icp`)"
                                                             : "the release's odometry (`file`)") +
                      ", as every run's report records (`method.odometry`).");
  std::vector<fs::path> inputs = track_reports;
  for (const fs::path& r : report_paths(jobs, runs, "real", kRealBesideTracking)) {
    doc.sections.push_back(real_radar_beside_section(read_json_file(r), column_models(plan)));
    table["real_radar_beside"] = r.lexically_relative(runs).string();
    inputs.push_back(r);
  }
  write_table(out, {"global_trajectory", table, doc}, inputs, summary);
  if (!plots) return;
  plot_errors_along(runs, out, table, summary);
  std::map<std::string, std::vector<double>> by_column;
  for (const auto& [sequence, row] : table.at("rows").items())
    for (const auto& [column, cell] : row.items())
      if (cell.value("trans_rmse_m", json()).is_number())
        by_column[column].push_back(cell["trans_rmse_m"].get<double>());
  plot_if_any(out / "plots" / "global_trajectory_rmse.png", groups_in_column_order(by_column),
              {"ATE RMSE per sequence and method (" + table.value("radar_source", "") + " radar)",
               "translation RMSE [m]", true},
              out, summary);
}

void write_tracking_tables(const fs::path& runs, const fs::path& out,
                           const std::vector<JobStatus>& jobs,
                           const std::vector<TrackRun>& track_runs, const json& paper,
                           ReproduceTablesSummary& summary, bool plots) {
  const auto inputs = report_paths(jobs, runs, "track");
  if (inputs.empty()) return;
  PaperTable drift = drift_table(track_runs, paper);
  if (plots && !drift.data["per_sequence"].empty()) {
    std::map<std::string, std::vector<double>> values;
    for (const auto& [sequence, row] : drift.data["per_sequence"].items())
      for (const auto& [column, cell] : row.items())
        if (cell["kitti_100_800m"].is_object())
          values[column].push_back(cell["kitti_100_800m"]["trans_pct"].get<double>());
    plot_if_any(out / "plots" / "odometric_drift.png", groups_in_column_order(values),
                {"KITTI drift (100-800 m) per RobotCar sequence", "translation drift [%]", true},
                out, summary);
  }
  write_table(out, std::move(drift), inputs, summary);
  write_table(out, relative_error_table(track_runs, paper), inputs, summary);
  write_table(out, timing_table(track_runs, paper), inputs, summary);
  write_table(out, efficiency_table(track_runs, paper), inputs, summary);
}

void write_offsets(const fs::path& runs, const fs::path& out, const std::vector<JobStatus>& jobs,
                   const json& paper, ReproduceTablesSummary& summary, bool plots) {
  const auto paths = report_paths(jobs, runs, "search");
  if (paths.empty()) return;
  std::vector<json> reports, real;
  for (const fs::path& p : paths) reports.push_back(read_json_file(p));
  std::vector<fs::path> inputs = paths;
  for (const fs::path& p : report_paths(jobs, runs, "real", kRealBesideOffsets)) {
    real.push_back(read_json_file(p));
    inputs.push_back(p);
  }
  write_table(out, large_offsets_table(reports, real, paper), inputs, summary);
  if (!plots) return;
  std::map<std::string, std::vector<double>> errors;  // "<group> <measurement> <axis>"
  for (const json& r : reports) {
    const std::string prefix =
        (r.value("sequence", "").rfind("oxford", 0) == 0 ? "RobotCar " : "MulRan ") +
        r.value("measurement", std::string("?"));
    for (const json& s : r.value("samples", json::array()))
      for (int axis = 0; axis < 2; ++axis)
        errors[prefix + (axis == 0 ? " x" : " y")].push_back(std::abs(
            s["found_offset"][axis].get<double>() - s["truth_offset"][axis].get<double>()));
  }
  std::vector<BoxGroup> groups;
  for (auto& [label, values] : errors) groups.push_back({label, values});
  plot_if_any(out / "plots" / "large_offsets.png", groups,
              {"Large offsets (+-18 m): absolute error per sample", "abs. error [m]", true}, out,
              summary);
}

void write_ablation(const fs::path& runs, const fs::path& out, const std::vector<JobStatus>& jobs,
                    const json& paper, ReproduceTablesSummary& summary) {
  json real = nullptr;
  std::vector<fs::path> inputs = report_paths(jobs, runs, "real", kArchitectureAblation);
  if (!inputs.empty()) real = read_json_file(inputs.back());
  // A variant's training is its own run after those it starts from (D: C's l12, then l3).
  std::map<std::string, const JobStatus*> by_id;
  for (const JobStatus& s : jobs) by_id[s.job.at("id").get<std::string>()] = &s;
  std::vector<json> variants;
  for (const JobStatus& s : jobs) {
    if (s.job.at("kind") != "train" || !s.job["meta"].contains("F_m")) continue;
    json v = s.job["meta"];
    v["weights"] =
        fs::path(s.job.at("report").get<std::string>()).parent_path() / "model.safetensors";
    v["train_reports"] = json::array();
    std::vector<const JobStatus*> chain = {&s};
    for (const auto& d : s.job.at("depends_on"))
      if (by_id.count(d) && by_id[d]->job["meta"].contains("F_m"))
        chain.insert(chain.begin(), by_id[d]);
    if (s.finished)
      for (const JobStatus* t : chain) {
        if (!t->finished) continue;
        const fs::path report = runs / t->job.at("report").get<std::string>();
        v["train_reports"].push_back(read_json_file(report));
        inputs.push_back(report);
      }
    variants.push_back(v);
  }
  if (!variants.empty() && !inputs.empty())
    write_table(out, architecture_ablation_table(variants, real, paper), inputs, summary);

  const std::vector<fs::path> grid_inputs =
      report_paths(jobs, runs, "real", kConfigurationAblation);
  std::vector<json> grid_reports;
  for (const fs::path& p : grid_inputs) grid_reports.push_back(read_json_file(p));
  if (!grid_reports.empty())
    write_table(out, configuration_ablation_table(grid_reports, paper), grid_inputs, summary);
}

}  // namespace

ReproduceTablesSummary reproduce_tables(const fs::path& runs, const fs::path& out,
                                        const fs::path& paper_values, bool plots) {
  const json plan = read_json_file(runs / "plan.json", "plan");
  if (!plan.contains("jobs"))
    base::throw_input_error((runs / "plan.json").string(), 0, "not a plan (no \"jobs\")");
  const json paper =
      paper_values.empty() ? json(nullptr) : read_json_file(paper_values, "paper values");
  const std::vector<JobStatus> jobs = job_statuses(runs, plan);
  ReproduceTablesSummary summary;
  json missing = json::array();
  for (const JobStatus& s : jobs) {
    ++summary.planned;
    if (s.finished) {
      ++summary.finished;
      continue;
    }
    summary.missing.push_back(s.job.at("id").get<std::string>() + ": " + s.why);
    missing.push_back({{"id", s.job.at("id")}, {"why", s.why}, {"command", s.job.at("command")}});
  }
  fs::create_directories(out);
  const std::vector<TrackRun> track_runs = read_track_runs(runs / "track");
  write_global(runs, out, plan, jobs, track_runs, paper, summary, plots);
  write_tracking_tables(runs, out, jobs, track_runs, paper, summary, plots);
  write_offsets(runs, out, jobs, paper, summary, plots);
  write_ablation(runs, out, jobs, paper, summary);
  base::write_text_atomically(out / "missing_runs.json",
                              json{{"profile", plan.value("profile", "")},
                                   {"planned", summary.planned},
                                   {"finished", summary.finished},
                                   {"missing", missing}}
                                      .dump(2) +
                                  "\n");
  return summary;
}

}  // namespace rall::tools
