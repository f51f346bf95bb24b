#include "rall/tools/tracking_table.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "rall/base/input_error.hpp"
#include "rall/tools/json_file.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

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
  static const std::vector<std::string> columns = {kOurRoColumn, kMadKfColumn, kMclColumn,
                                                   kRallColumn, kRallL3Column};
  return columns;
}

std::optional<std::string> tracking_column(const std::string& filter,
                                           const std::string& measurement,
                                           const std::optional<std::string>& training) {
  if (filter == "ro") return kOurRoColumn;  // odometry alone: no measurement to tell apart
  if (filter == "kf" && measurement == "mad") return kMadKfColumn;
  if (measurement != "net") return std::nullopt;
  if (filter == "mcl" && (!training || *training == "l12")) return kMclColumn;
  if (filter == "kf" && training == "l12") return kRallColumn;
  if (filter == "kf" && training == "l12_l3") return kRallL3Column;
  return std::nullopt;
}

std::string method_label(const std::string& filter, const std::string& measurement,
                         const std::string& training) {
  const auto known = training.empty() ? std::nullopt : std::optional<std::string>(training);
  if (auto column = tracking_column(filter, measurement, known)) return *column;
  if (measurement == "mad") return "MAD-MCL";
  return filter == "mcl" ? kMclColumn : kRallColumn;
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
    base::throw_input_error(file_, 0, "key '" + key + "' " + what);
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
    if (!in) base::throw_input_error(path.string(), 0, "cannot be read");
    try {
      json root = json::parse(in);
      if (!root.is_object()) base::throw_input_error(path.string(), 0, "not a JSON object");
      return root;
    } catch (const json::parse_error& e) {
      base::throw_input_error(path.string(), 0, std::string("not valid JSON: ") + e.what());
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
    base::throw_input_error(runs_dir.string(), 0, "not a folder of runs");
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
      throw base::InputError(owner->second.string() + " and " + folder.string() + " are both " +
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
    table["radar_source"] = combined_radar_source(sources_);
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
    base::throw_input_error(runs_dir.string(), 0,
                            "no run folder in it holds a report.json of a method the table has");
  }
  return builder.finish();
}

namespace {

json read_paper_values(const fs::path& path) {
  return path.empty() ? json(nullptr) : read_json_file(path, "paper values");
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

  write_table_files(out_dir, "tracking_table", table, tracking_table_document(table, paper));
  std::cout << "rall table tracking: " << table.at("inputs").size() << " runs, "
            << table.at("rows").size() << " sequences -> "
            << (out_dir / "tracking_table.json").string() << ", .md, .tex\n";
  return 0;
}

}  // namespace rall::tools
