#include "rall/tools/tracking_table.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "rall/metrics/input_error.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

const char* const kOurRo = "Our RO";
const char* const kMadKf = "MAD-KF";
const char* const kMcl = "MCL(F_L1+L2)";
const char* const kRall = "RaLL(F_L1+L2)";
const char* const kRallL3 = "RaLL(F_L1+L2,L3)";

const std::vector<std::string> kDatasetPrefixes = {"oxford", "dcc", "kaist", "riverside"};
const std::vector<std::string> kDatasetNames = {"Oxford", "DCC", "KAIST", "Riverside"};

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (const std::string& part : parts) out += (out.empty() ? "" : separator) + part;
  return out;
}

// Index of the sequence's dataset in the paper's order; unknown datasets sort last.
std::size_t dataset_rank(const std::string& sequence) {
  const std::string prefix = lowercase(sequence.substr(0, sequence.find('-')));
  const auto it = std::find(kDatasetPrefixes.begin(), kDatasetPrefixes.end(), prefix);
  return static_cast<std::size_t>(it - kDatasetPrefixes.begin());
}

}  // namespace

const std::vector<std::string>& tracking_columns() {
  static const std::vector<std::string> columns = {kOurRo, kMadKf, kMcl, kRall, kRallL3};
  return columns;
}

std::optional<std::string> tracking_column(const std::string& filter,
                                           const std::string& measurement,
                                           const std::optional<std::string>& training) {
  if (filter == "ro") return kOurRo;  // odometry alone: no measurement to tell apart
  if (filter == "kf" && measurement == "mad") return kMadKf;
  if (measurement != "net") return std::nullopt;
  if (filter == "mcl" && (!training || *training == "l12")) return kMcl;
  if (filter == "kf" && training == "l12") return kRall;
  if (filter == "kf" && training == "l12_l3") return kRallL3;
  return std::nullopt;
}

std::optional<std::string> paper_sequence_name(const std::string& sequence) {
  const std::size_t dash = sequence.find('-');
  if (dash == std::string::npos) return std::nullopt;
  std::string number = sequence.substr(dash + 1);
  if (number.rfind("sim-", 0) == 0) number = number.substr(4);
  if (number.size() != 2 || !std::isdigit(static_cast<unsigned char>(number[0])) ||
      !std::isdigit(static_cast<unsigned char>(number[1]))) {
    return std::nullopt;
  }
  const std::size_t rank = dataset_rank(sequence);
  if (rank >= kDatasetNames.size()) return std::nullopt;
  return kDatasetNames[rank] + "-" + number;
}

namespace {

// A parsed report.json with typed access by dotted key ("ate.trans_rmse_m"); every failure
// names the file and the key.
class Report {
 public:
  explicit Report(const fs::path& path) : file_(path.string()), root_(parse(path)) {}

  const std::string& file() const { return file_; }

  const json* find(const std::string& key) const {
    const json* node = &root_;
    std::istringstream parts(key);
    for (std::string part; std::getline(parts, part, '.');) {
      if (!node->is_object() || !node->contains(part)) return nullptr;
      node = &(*node)[part];
    }
    return node;
  }

  double number(const std::string& key) const {
    return require(key, "a number", [](const json& j) { return j.is_number(); }).get<double>();
  }
  // A number, or null: how nlohmann-json writes a NaN (a filter that blew up).
  json number_or_nan(const std::string& key) const {
    return require(key, "a number or null",
                   [](const json& j) { return j.is_number() || j.is_null(); });
  }
  std::string text(const std::string& key) const {
    return require(key, "a string", [](const json& j) { return j.is_string(); }).get<std::string>();
  }
  bool boolean(const std::string& key) const {
    return require(key, "true or false", [](const json& j) { return j.is_boolean(); }).get<bool>();
  }
  std::uint64_t count(const std::string& key) const {
    return require(key, "a non-negative integer",
                   [](const json& j) { return j.is_number_unsigned(); })
        .get<std::uint64_t>();
  }
  const json& object(const std::string& key) const {
    return require(key, "an object", [](const json& j) { return j.is_object(); });
  }
  const json& frame_range(const std::string& key) const {
    return require(key, "[first, end] as two non-negative integers", [](const json& j) {
      return j.is_array() && j.size() == 2 && j[0].is_number_unsigned() &&
             j[1].is_number_unsigned();
    });
  }

  // One of `allowed`; null too when `nullable`.
  std::optional<std::string> choice(const std::string& key, const std::vector<std::string>& allowed,
                                    bool nullable = false) const {
    const std::string expected = "one of " + join(allowed, ", ") + (nullable ? " or null" : "");
    const json& j =
        require(key, expected, [](const json& v) { return v.is_string() || v.is_null(); });
    if (j.is_null() && nullable) return std::nullopt;
    if (j.is_null() ||
        std::find(allowed.begin(), allowed.end(), j.get<std::string>()) == allowed.end()) {
      fail(key, "is " + j.dump() + " (expected " + expected + ")");
    }
    return j.get<std::string>();
  }

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    metrics::throw_input_error(file_, 0, "key '" + key + "' " + what);
  }

 private:
  using Check = bool (*)(const json&);

  const json& require(const std::string& key, const std::string& expected, Check ok) const {
    const json* j = find(key);
    if (j == nullptr) fail(key, "is missing (expected " + expected + ")");
    if (!ok(*j)) fail(key, "is " + j->dump() + " (expected " + expected + ")");
    return *j;
  }

  static json parse(const fs::path& path) {
    std::ifstream in(path);
    if (!in) metrics::throw_input_error(path.string(), 0, "cannot be read");
    try {
      json root = json::parse(in);
      if (!root.is_object()) metrics::throw_input_error(path.string(), 0, "not a JSON object");
      return root;
    } catch (const json::parse_error& e) {
      metrics::throw_input_error(path.string(), 0, std::string("not valid JSON: ") + e.what());
    }
  }

  std::string file_;
  json root_;
};

// The run's column; nullopt (with a warning) for a method the table has no column for.
std::optional<std::string> column_of(const Report& report) {
  const std::string filter = *report.choice("method.filter", {"kf", "mcl", "ro"});
  const std::string measurement = *report.choice("method.measurement", {"net", "mad", "none"});
  const auto training = report.choice("method.training", {"l12", "l12_l3"}, true);
  const auto column = tracking_column(filter, measurement, training);
  const std::string method = "filter " + filter + ", measurement " + measurement + ", training " +
                             training.value_or("null");
  if (!column && filter == "kf" && measurement == "net") {
    report.fail("method.training",
                "is null (" + method + "): cannot tell RaLL(F_L1+L2) from RaLL(F_L1+L2,L3)");
  }
  if (!column) {
    std::cerr << "rall table tracking: skipping " << report.file() << ": the table has no column "
              << "for " << method << "\n";
    return std::nullopt;
  }
  const json* label = report.find("method.label");
  if (label != nullptr && label->is_string() && label->get<std::string>() != *column) {
    std::cerr << "rall table tracking: " << report.file() << ": label " << label->dump()
              << " but the method is " << *column << "; using " << *column << "\n";
  }
  return column;
}

json nees_mean(const Report& report) {
  const json* nees = report.find("nees");
  if (nees == nullptr || nees->is_null()) return nullptr;
  return report.number_or_nan("nees.mean");
}

json timing(const Report& report) {
  for (const char* module : {"odometry", "measurement", "filter", "total"}) {
    report.number(std::string("timing_ms_per_frame.") + module);
  }
  if (report.find("timing_ms_per_frame.inputs") != nullptr) {
    report.number("timing_ms_per_frame.inputs");
  }
  return report.object("timing_ms_per_frame");
}

struct Run {
  std::string sequence;
  std::string column;
  std::string radar_source;
  json cell;
};

// The run in a folder; nullopt when the table has no column for its method.
std::optional<Run> read_run(const fs::path& folder) {
  const Report report(folder / "report.json");
  Run run;
  run.sequence = report.text("sequence");
  run.radar_source = *report.choice("radar_source", {"simulated", "real"});
  const auto column = column_of(report);
  if (!column) return std::nullopt;
  run.column = *column;
  json& cell = run.cell;
  for (const char* key : {"trans_rmse_m", "trans_median_m", "rot_rmse_deg", "rot_median_deg"}) {
    cell[key] = report.number_or_nan(std::string("ate.") + key);
  }
  cell["ate_align"] = report.text("ate.align");
  cell["nees_mean"] = nees_mean(report);
  cell["diverged"] = report.boolean("diverged");
  cell["frames"] = report.count("frames");
  cell["frame_range"] = report.frame_range("frame_range");
  cell["length_m"] = report.number("length_m");
  cell["timing_ms_per_frame"] = timing(report);
  const json* threads = report.find("method.threads");
  cell["threads"] = threads != nullptr && threads->is_number_integer() ? *threads : json(nullptr);
  cell["radar_source"] = run.radar_source;
  cell["run"] = folder.filename().string();
  return run;
}

std::vector<fs::path> run_folders(const fs::path& runs_dir) {
  if (!fs::is_directory(runs_dir)) {
    metrics::throw_input_error(runs_dir.string(), 0, "not a folder of runs");
  }
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(runs_dir)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  std::sort(folders.begin(), folders.end());
  return folders;
}

// The table as runs are added to it.
class TableBuilder {
 public:
  void add(const fs::path& folder, Run run) {
    const auto [owner, inserted] = owners_.emplace(std::pair(run.sequence, run.column), folder);
    if (!inserted) {
      throw metrics::InputError(owner->second.string() + " and " + folder.string() + " are both " +
                                run.sequence + " / " + run.column +
                                "; keep one of them in the runs folder");
    }
    const fs::path report = folder / "report.json";
    inputs_.push_back({{"path", report.string()}, {"sha256", sha256_file(report)}});
    rows_[run.sequence][run.column] = std::move(run.cell);
    columns_.insert(run.column);
    sources_.insert(run.radar_source);
  }

  bool empty() const { return owners_.empty(); }

  json finish() const {
    json table;
    table["rows"] = rows_;
    table["row_order"] = row_order();
    table["columns"] = json::array();
    for (const std::string& column : tracking_columns()) {
      if (columns_.count(column) != 0) table["columns"].push_back(column);
    }
    table["radar_source"] = sources_.size() == 1 ? *sources_.begin() : "mixed";
    table["inputs"] = inputs_;
    return table;
  }

 private:
  json row_order() const {
    std::vector<std::string> names;
    for (const auto& item : rows_.items()) names.push_back(item.key());
    std::stable_sort(names.begin(), names.end(), [](const std::string& a, const std::string& b) {
      return dataset_rank(a) < dataset_rank(b);
    });
    return names;
  }

  std::map<std::pair<std::string, std::string>, fs::path> owners_;
  json rows_ = json::object();
  json inputs_ = json::array();
  std::set<std::string> columns_;
  std::set<std::string> sources_;
};

}  // namespace

json build_tracking_table(const fs::path& runs_dir) {
  TableBuilder builder;
  for (const fs::path& folder : run_folders(runs_dir)) {
    if (!fs::exists(folder / "report.json")) {
      std::cerr << "rall table tracking: skipping " << folder.string() << ": no report.json\n";
      continue;
    }
    if (auto run = read_run(folder)) builder.add(folder, std::move(*run));
  }
  if (builder.empty()) {
    metrics::throw_input_error(runs_dir.string(), 0,
                               "no run folder in it holds a report.json of a method the table has");
  }
  return builder.finish();
}

namespace {

std::string fixed(double v, int decimals = 2) {
  if (std::isnan(v)) return "NaN";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string number_text(const json& v, const char* null_text) {
  if (v.is_number()) return fixed(v.get<double>());
  return v.is_null() ? null_text : "–";
}

// "trans / rot" from two keys of `j`, a dash when `j` is not an object; a null is a NaN in our
// reports and a dash in the paper's.
std::string pair_text(const json& j, const char* trans_key, const char* rot_key,
                      const char* null_text) {
  if (!j.is_object()) return "–";
  return number_text(j.value(trans_key, json()), null_text) + " / " +
         number_text(j.value(rot_key, json()), null_text);
}

// paper_values[keys...], or null where a key is missing or a level is not an object.
const json& lookup(const json& j, std::initializer_list<std::string> keys) {
  static const json null;
  const json* node = &j;
  for (const std::string& key : keys) {
    if (!node->is_object() || !node->contains(key)) return null;
    node = &(*node)[key];
  }
  return *node;
}

bool paper_has_method(const json& paper_values, const std::string& column) {
  const json& methods = lookup(paper_values, {"global_trajectory", "methods"});
  return methods.is_array() && std::find(methods.begin(), methods.end(), column) != methods.end();
}

// The paper's row for the real sequence a run's sequence stands for, or null.
json paper_row(const json& paper_values, const std::string& sequence) {
  const auto name = paper_sequence_name(sequence);
  return name ? lookup(paper_values, {"global_trajectory", "rows", *name}) : json();
}

// Runs whose radar is simulated, as "sequence / column (folder)".
std::vector<std::string> simulated_runs(const json& table) {
  std::vector<std::string> runs;
  for (const auto& sequence : table.at("row_order")) {
    for (const auto& item : table.at("rows").at(sequence.get<std::string>()).items()) {
      if (item.value().value("radar_source", "") == "simulated") {
        runs.push_back(sequence.get<std::string>() + " / " + item.key() + " (" +
                       item.value().value("run", "") + ")");
      }
    }
  }
  return runs;
}

void write_simulated_note(std::ostream& md, const json& table) {
  const std::string source = table.value("radar_source", "");
  const char* scale_only =
      " They are not the paper's data: the paper's columns are its real-radar results, shown "
      "for scale only.\n\n";
  if (source == "simulated") {
    md << "> **Simulated radar.** These results are on simulated radar over the release's real "
          "maps and trajectories."
       << scale_only;
  } else if (source == "mixed") {
    md << "> **Partly simulated radar.** These runs are on simulated radar over the release's "
          "real maps and trajectories: "
       << join(simulated_runs(table), ", ") << "." << scale_only;
  }
}

std::vector<std::string> distinct_alignments(const json& table) {
  std::set<std::string> aligns;
  for (const auto& row : table.at("rows")) {
    for (const auto& cell : row) aligns.insert(cell.value("ate_align", "?"));
  }
  return {aligns.begin(), aligns.end()};
}

void write_intro(std::ostream& md, const json& table) {
  const std::vector<std::string> aligns = distinct_alignments(table);
  const bool papers_alignment = aligns == std::vector<std::string>{"none"};
  md << "Generated by `rall table tracking` from " << table.at("inputs").size()
     << " runs; do not edit by hand. Each cell is the absolute trajectory error, translation (m) "
        "/ rotation (°), ATE alignment: "
     << join(aligns, ", ")
     << (papers_alignment ? " (the paper's convention)" : " (the paper's is none: not comparable)")
     << ". \"Paper\": the paper's value for the corresponding real "
        "sequence. MAD-KF is our non-learned baseline (the KF on a cost volume of mean "
        "absolute differences between the raw scan and map) and is not in the paper. † marks a run "
        "that diverged.\n\n";
}

void write_ate_header(std::ostream& md, const std::vector<std::string>& columns,
                      const json& paper_values) {
  md << "| Sequence | Paper's sequence |";
  std::string rule = "|---|---|";
  for (const std::string& column : columns) {
    md << " " << column << " |";
    rule += "---:|";
    if (paper_has_method(paper_values, column)) {
      md << " Paper |";
      rule += "---:|";
    }
  }
  md << "\n" << rule << "\n";
}

void write_ate_row(std::ostream& md, const std::string& sequence, const json& row,
                   const std::vector<std::string>& columns, const json& paper_values,
                   const char* trans_key, const char* rot_key) {
  const json paper = paper_row(paper_values, sequence);
  md << "| " << sequence << " | " << (paper.is_null() ? "–" : *paper_sequence_name(sequence));
  for (const std::string& column : columns) {
    const json cell = row.value(column, json());
    md << " | " << pair_text(cell, trans_key, rot_key, "NaN")
       << (cell.is_object() && cell.value("diverged", false) ? " †" : "");
    if (paper_has_method(paper_values, column)) {
      const json paper_cell = paper.is_object() ? paper.value(column, json()) : json();
      md << " | " << pair_text(paper_cell, trans_key, rot_key, "–");
    }
  }
  md << " |\n";
}

void write_ate_table(std::ostream& md, const json& table, const json& paper_values,
                     const std::string& title, const char* trans_key, const char* rot_key) {
  const auto columns = table.at("columns").get<std::vector<std::string>>();
  md << "## " << title << " (m / °)\n\n";
  write_ate_header(md, columns, paper_values);
  for (const auto& sequence : table.at("row_order")) {
    write_ate_row(md, sequence, table.at("rows").at(sequence.get<std::string>()), columns,
                  paper_values, trans_key, rot_key);
  }
  md << "\n";
}

bool is_kf_column(const std::string& column) {
  return column == kMadKf || column == kRall || column == kRallL3;
}

void write_nees_table(std::ostream& md, const json& table) {
  std::vector<std::string> kf_columns;
  for (const auto& column : table.at("columns").get<std::vector<std::string>>()) {
    if (is_kf_column(column)) kf_columns.push_back(column);
  }
  if (kf_columns.empty()) return;
  md << "## NEES of the KF variants (mean; 3 for a consistent filter over x, y, θ)\n\n"
     << "| Sequence | " << join(kf_columns, " | ") << " |\n|---|";
  for (std::size_t i = 0; i < kf_columns.size(); ++i) md << "---:|";
  md << "\n";
  for (const auto& sequence : table.at("row_order")) {
    const json& row = table.at("rows").at(sequence.get<std::string>());
    md << "| " << sequence.get<std::string>();
    for (const std::string& column : kf_columns) {
      const json mean = row.contains(column) ? row[column].value("nees_mean", json()) : json();
      md << " | " << (mean.is_number() ? fixed(mean.get<double>()) : "–");
    }
    md << " |\n";
  }
  md << "\n";
}

// Whether RaLL(F_L1+L2,L3) <= RaLL(F_L1+L2) <= MCL(F_L1+L2) < Our RO holds by translation RMSE
// over the columns the row has; a skipped column keeps the strictness of the links it spans,
// which only the last (to Our RO) has.
std::string ordering_verdict(const json& row) {
  std::vector<std::pair<std::string, double>> chain;
  for (const char* column : {kRallL3, kRall, kMcl, kOurRo}) {
    if (!row.contains(column)) continue;
    const json& rmse = row[column].at("trans_rmse_m");
    chain.emplace_back(
        column, rmse.is_number() ? rmse.get<double>() : std::numeric_limits<double>::quiet_NaN());
  }
  if (chain.size() < 2) return "cannot be checked (fewer than two of its columns)";
  std::string values = chain[0].first + " " + fixed(chain[0].second);
  std::vector<std::string> broken;
  for (std::size_t i = 1; i < chain.size(); ++i) {
    const auto& [lower, a] = chain[i - 1];
    const auto& [upper, b] = chain[i];
    const bool strict = upper == kOurRo;
    values += (strict ? " < " : " ≤ ") + upper + " " + fixed(b);
    if (strict ? !(a < b) : !(a <= b)) {
      const char* op = std::isnan(a) || std::isnan(b) ? " vs " : strict ? " ≥ " : " > ";
      // Enough decimals to show the difference (0.329 > 0.328, not 0.33 > 0.33).
      int decimals = 2;
      while (decimals < 6 && fixed(a, decimals) == fixed(b, decimals)) ++decimals;
      broken.push_back(lower + " " + fixed(a, decimals) + op + upper + " " + fixed(b, decimals));
    }
  }
  return broken.empty() ? "holds (" + values + ")" : "does not hold: " + join(broken, "; ");
}

void write_ordering(std::ostream& md, const json& table) {
  md << "## The paper's ordering\n\nRaLL(F_L1+L2,L3) ≤ RaLL(F_L1+L2) ≤ MCL(F_L1+L2) < Our RO "
        "by translation RMSE, over the columns present:\n\n";
  for (const auto& sequence : table.at("row_order")) {
    md << "- " << sequence.get<std::string>() << ": "
       << ordering_verdict(table.at("rows").at(sequence.get<std::string>())) << "\n";
  }
  md << "\n";
}

// "inputs" (scan to cartesian, map crop) is optional: not every report times it apart.
const std::vector<std::string> kModules = {"odometry", "inputs", "measurement", "filter", "total"};

// "| runs | frames | threads | odometry | inputs | measurement | filter | total | Hz" of one
// column: frame-weighted means over the runs that time each module; the runs' thread counts
// ("?" for a report that predates them).
std::string timing_cells(const json& table, const std::string& column) {
  std::size_t runs = 0;
  double frames = 0.0;
  std::set<std::string> threads;
  std::vector<double> sums(kModules.size(), 0.0), weights(kModules.size(), 0.0);
  for (const auto& row : table.at("rows")) {
    if (!row.contains(column)) continue;
    const json& cell = row[column];
    const double weight = cell.at("frames").get<double>();
    const json& timing = cell.at("timing_ms_per_frame");
    for (std::size_t m = 0; m < kModules.size(); ++m) {
      if (!timing.contains(kModules[m])) continue;
      sums[m] += weight * timing[kModules[m]].get<double>();
      weights[m] += weight;
    }
    frames += weight;
    ++runs;
    const json& t = cell.value("threads", json(nullptr));
    threads.insert(t.is_number_integer() ? std::to_string(t.get<int>()) : "?");
  }
  std::string thread_text;
  for (const std::string& t : threads) thread_text += (thread_text.empty() ? "" : ", ") + t;
  std::string out = " | " + std::to_string(runs) + " | " + fixed(frames, 0) + " | " +
                    (thread_text.empty() ? "–" : thread_text);
  for (std::size_t m = 0; m < kModules.size(); ++m) {
    out += " | " + (weights[m] > 0.0 ? fixed(sums[m] / weights[m]) : std::string("–"));
  }
  const double total = weights.back() > 0.0 ? sums.back() / weights.back() : 0.0;
  return out + " | " + (total > 0.0 ? fixed(1000.0 / total) : "–");
}

std::string paper_timing_row(const json& paper_values) {
  const json& timing = lookup(paper_values, {"timing"});
  if (!timing.is_object()) return "";
  const json& modules = lookup(timing, {"modules"});
  std::string out = "| Paper: RaLL (" + timing.value("device", std::string("?")) + ") | – | – | –";
  // "": the paper does not time the inputs apart.
  for (const char* key : {"our_ro_ms", "", "measurement_model_ms", "kf_ms", "total_ms"}) {
    out += " | " + number_text(lookup(modules, {key}), "–");
  }
  const json& hz = lookup(timing, {"freq_hz"});
  const json& total = lookup(modules, {"total_ms"});
  if (hz.is_number()) return out + " | " + fixed(hz.get<double>()) + " |\n";
  if (total.is_number() && total.get<double>() > 0.0) {
    return out + " | " + fixed(1000.0 / total.get<double>()) + " |\n";
  }
  return out + " | – |\n";
}

void write_timing(std::ostream& md, const json& table, const json& paper_values) {
  md << "## Timing (ms per frame)\n\n"
     << "| Method | Runs | Frames | Threads | Odometry | Inputs | Measurement | Filter | Total | "
        "Hz |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& column : table.at("columns").get<std::vector<std::string>>()) {
    md << "| " << column << timing_cells(table, column) << " |\n";
  }
  md << paper_timing_row(paper_values)
     << "\nOurs: frame-weighted means over each column's runs, as the runs recorded them "
        "(inputs: the scan to cartesian and the map crop, where timed apart); Hz = 1000 / "
        "total. The paper's modules are its RO, measurement model and KF, averaged over "
        "Oxford-02 on its GPU.\n";
}

}  // namespace

std::string render_tracking_markdown(const json& table, const json& paper_values) {
  std::ostringstream md;
  md << "# Global trajectories: radar localization on lidar maps\n\n";
  write_simulated_note(md, table);
  write_intro(md, table);
  write_ate_table(md, table, paper_values, "RMSE", "trans_rmse_m", "rot_rmse_deg");
  write_ate_table(md, table, paper_values, "Median", "trans_median_m", "rot_median_deg");
  write_nees_table(md, table);
  write_ordering(md, table);
  write_timing(md, table, paper_values);
  return md.str();
}

namespace {

json read_paper_values(const fs::path& path) {
  if (path.empty()) return nullptr;
  std::ifstream in(path);
  if (!in) metrics::throw_input_error(path.string(), 0, "paper values not found or unreadable");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    metrics::throw_input_error(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

int run_table_tracking(const fs::path& runs_dir, const fs::path& out_dir,
                       const fs::path& paper_values_path) {
  json table = build_tracking_table(runs_dir);
  const json paper = read_paper_values(paper_values_path);
  std::vector<fs::path> inputs;
  for (const auto& input : table.at("inputs"))
    inputs.emplace_back(input.at("path").get<std::string>());
  if (!paper.is_null()) inputs.push_back(paper_values_path);
  table["provenance"] = make_provenance(inputs, table.at("radar_source").get<std::string>());

  const std::string markdown = render_tracking_markdown(table, paper);
  metrics::write_text_atomically(out_dir / "tracking_table.json", table.dump(2) + "\n");
  metrics::write_text_atomically(out_dir / "tracking_table.md", markdown);
  std::cout << "rall table tracking: " << table.at("inputs").size() << " runs, "
            << table.at("rows").size() << " sequences -> "
            << (out_dir / "tracking_table.json").string() << ", "
            << (out_dir / "tracking_table.md").string() << "\n";
  return 0;
}

}  // namespace rall::tools
