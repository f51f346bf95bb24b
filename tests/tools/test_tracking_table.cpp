#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "rall/base/input_error.hpp"
#include "rall/tools/tracking_table.hpp"

using namespace rall::tools;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct RunSpec {
  std::string folder;
  std::string sequence;
  std::string filter;
  std::string measurement;
  json training;
  double trans_rmse_m;
  std::string radar_source = "simulated";
  std::string label = "";  // empty: the column's own label
};

// A report.json as `rall track` writes it; the other errors follow from trans_rmse_m.
json make_report(const RunSpec& spec) {
  const double t = spec.trans_rmse_m;
  const auto training =
      spec.training.is_null() ? std::nullopt : std::optional(spec.training.get<std::string>());
  const std::string label =
      !spec.label.empty()
          ? spec.label
          : tracking_column(spec.filter, spec.measurement, training).value_or("no column");
  json report = {{"sequence", spec.sequence},
                 {"radar_source", spec.radar_source},
                 {"method",
                  {{"filter", spec.filter},
                   {"measurement", spec.measurement},
                   {"training", spec.training},
                   {"label", label}}},
                 {"frames", 1000},
                 {"length_m", 5123.4},
                 {"frame_range", {0, 1000}},
                 {"diverged", false},
                 {"ate",
                  {{"align", "none"},
                   {"frames", 1000},
                   {"trans_rmse_m", t},
                   {"trans_median_m", 0.8 * t},
                   {"trans_mean_m", 0.9 * t},
                   {"trans_max_m", 3.0 * t},
                   {"rot_rmse_deg", 0.1 * t},
                   {"rot_median_deg", 0.06 * t},
                   {"rot_mean_deg", 0.07 * t}}},
                 {"kitti", json::object()},
                 {"timing_ms_per_frame",
                  {{"odometry", 3.0},
                   {"inputs", 2.0},
                   {"measurement", 400.0},
                   {"filter", 1.0},
                   {"total", 406.0}}},
                 {"provenance", {{"commit", "abc"}, {"radar_source", spec.radar_source}}}};
  if (spec.filter != "ro") report["method"]["threads"] = 1;  // RO: a report from before threads
  if (spec.filter == "kf") report["nees"] = {{"frames", 1000}, {"mean", 3.1}, {"median", 2.5}};
  if (spec.filter == "ro")
    report["timing_ms_per_frame"] = {
        {"odometry", 4.0}, {"measurement", 0.0}, {"filter", 0.0}, {"total", 4.0}};
  return report;
}

json read_json(const fs::path& path) {
  std::ifstream in(path);
  return json::parse(in);
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The line of `markdown` that starts with `start`, after the first occurrence of `after`.
std::string line_starting(const std::string& markdown, const std::string& start,
                          const std::string& after = "") {
  const std::size_t from = markdown.find(after);
  const std::size_t at = markdown.find("\n" + start, from == std::string::npos ? 0 : from);
  if (at == std::string::npos) return "";
  return markdown.substr(at + 1, markdown.find('\n', at + 1) - at - 1);
}

class TrackingTable : public ::testing::Test {
 protected:
  void SetUp() override {
    runs_ = fs::path(::testing::TempDir()) /
            ("tracking_table_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(runs_);
    fs::create_directories(runs_ / "notes");  // no report.json: skipped
    for (const RunSpec& spec : fixture()) write(spec);
  }
  void TearDown() override { fs::remove_all(runs_); }

  static std::vector<RunSpec> fixture() {
    return {{"a_ro_oxford", "oxford-sim-02", "ro", "none", nullptr, 250.0},
            {"b_mcl_oxford", "oxford-sim-02", "mcl", "net", "l12", 3.0},
            {"c_rall_oxford", "oxford-sim-02", "kf", "net", "l12", 1.5},
            // A wrong label: the method decides the column.
            {"d_rall3_oxford", "oxford-sim-02", "kf", "net", "l12_l3", 1.0, "simulated",
             "RaLL(F_L1+L2)"},
            {"e_ro_dcc", "dcc-sim-02", "ro", "none", nullptr, 100.0},
            {"f_rall_dcc", "dcc-sim-02", "kf", "net", "l12", 120.0},
            {"g_mad_dcc", "dcc-sim-02", "kf", "mad", nullptr, 5.0}};
  }

  void write(const RunSpec& spec) { write(spec.folder, make_report(spec)); }
  void write(const std::string& folder, const json& report) {
    fs::create_directories(runs_ / folder);
    std::ofstream(runs_ / folder / "report.json") << report.dump(2);
  }

  static json paper_values() {
    return read_json(fs::path(RALL_SOURCE_DIR) / "results" / "paper_values.json");
  }

  // The message of the InputError that building the table throws, or "" when none.
  std::string build_error() const {
    try {
      build_tracking_table(runs_);
    } catch (const rall::base::InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path runs_;
};

}  // namespace

TEST(TrackingTableNames, SimulatedAndRealSequencesMapToThePapers) {
  EXPECT_EQ(paper_sequence_name("oxford-sim-02"), "Oxford-02");
  EXPECT_EQ(paper_sequence_name("dcc-sim-02"), "DCC-02");
  EXPECT_EQ(paper_sequence_name("kaist-sim-02"), "KAIST-02");
  EXPECT_EQ(paper_sequence_name("riverside-sim-01"), "Riverside-01");
  EXPECT_EQ(paper_sequence_name("kaist-03"), "KAIST-03");
  EXPECT_EQ(paper_sequence_name("Oxford-02"), "Oxford-02");
  EXPECT_EQ(paper_sequence_name("demo"), std::nullopt);
  EXPECT_EQ(paper_sequence_name("mulran-sim-01"), std::nullopt);
  EXPECT_EQ(paper_sequence_name("oxford-sim-2"), std::nullopt);
  EXPECT_EQ(paper_sequence_name("oxford-sim-002"), std::nullopt);
  EXPECT_EQ(paper_sequence_name("oxford-sim-0a"), std::nullopt);
}

TEST(TrackingTableNames, ColumnsComeFromTheMethodNotTheLabel) {
  EXPECT_EQ(tracking_column("ro", "none", std::nullopt), "Our RO");
  EXPECT_EQ(tracking_column("kf", "mad", std::nullopt), "MAD-KF");
  EXPECT_EQ(tracking_column("mcl", "net", std::string("l12")), "MCL(F_L1+L2)");
  EXPECT_EQ(tracking_column("mcl", "net", std::nullopt), "MCL(F_L1+L2)");
  EXPECT_EQ(tracking_column("kf", "net", std::string("l12")), "RaLL(F_L1+L2)");
  EXPECT_EQ(tracking_column("kf", "net", std::string("l12_l3")), "RaLL(F_L1+L2,L3)");
  EXPECT_EQ(tracking_column("kf", "net", std::nullopt), std::nullopt);
  EXPECT_EQ(tracking_column("mcl", "net", std::string("l12_l3")), std::nullopt);
  EXPECT_EQ(tracking_column("ro", "net", std::nullopt), "Our RO");
  EXPECT_EQ(tracking_column("kf", "none", std::nullopt), std::nullopt);
}

TEST_F(TrackingTable, ValuesLandInTheirCellsInColumnOrder) {
  const json table = build_tracking_table(runs_);
  EXPECT_EQ(table["columns"],
            json({"Our RO", "MAD-KF", "MCL(F_L1+L2)", "RaLL(F_L1+L2)", "RaLL(F_L1+L2,L3)"}));
  EXPECT_EQ(table["row_order"], json({"oxford-sim-02", "dcc-sim-02"}));
  EXPECT_EQ(table["radar_source"], "simulated");
  ASSERT_EQ(table["inputs"].size(), 7u);
  EXPECT_EQ(table["inputs"][0]["path"], (runs_ / "a_ro_oxford" / "report.json").string());
  EXPECT_EQ(table["inputs"][0]["sha256"].get<std::string>().size(), 64u);

  const json& rall = table["rows"]["oxford-sim-02"]["RaLL(F_L1+L2)"];
  EXPECT_DOUBLE_EQ(rall["trans_rmse_m"], 1.5);
  EXPECT_DOUBLE_EQ(rall["trans_median_m"], 1.2);
  EXPECT_DOUBLE_EQ(rall["rot_rmse_deg"], 0.15);
  EXPECT_DOUBLE_EQ(rall["nees_mean"], 3.1);
  EXPECT_EQ(rall["run"], "c_rall_oxford");
  EXPECT_EQ(rall["frames"], 1000);
  EXPECT_EQ(rall["frame_range"], json({0, 1000}));
  EXPECT_DOUBLE_EQ(rall["timing_ms_per_frame"]["total"], 406.0);
  EXPECT_TRUE(table["rows"]["oxford-sim-02"]["Our RO"]["nees_mean"].is_null());
  EXPECT_EQ(table["rows"]["dcc-sim-02"]["MAD-KF"]["run"], "g_mad_dcc");
  EXPECT_EQ(table["rows"]["oxford-sim-02"]["RaLL(F_L1+L2,L3)"]["run"], "d_rall3_oxford");
  EXPECT_FALSE(table["rows"]["dcc-sim-02"].contains("MCL(F_L1+L2)"));
}

TEST_F(TrackingTable, MarkdownHasTheNoteThePaperBesideAndTheOrdering) {
  const std::string md = render_tracking_markdown(build_tracking_table(runs_), paper_values());
  const std::size_t note = md.find("simulated radar over the release's real maps");
  ASSERT_NE(note, std::string::npos);
  EXPECT_LT(note, md.find("## "));
  EXPECT_NE(md.find("not the paper's data"), std::string::npos);

  // RaLL(F_L1+L2) then the paper's Oxford-02 value for it (1.42 m / 1.53 °).
  const std::string rmse = line_starting(md, "| oxford-sim-02 |", "## RMSE");
  EXPECT_NE(rmse.find("| Oxford-02 |"), std::string::npos) << rmse;
  EXPECT_NE(rmse.find("| 1.50 / 0.15 | 1.42 / 1.53 |"), std::string::npos) << rmse;
  const std::string median = line_starting(md, "| oxford-sim-02 |", "## Median");
  EXPECT_NE(median.find("| 1.20 / 0.09 | 1.07 / 0.46 |"), std::string::npos) << median;

  EXPECT_NE(md.find("- oxford-sim-02: holds"), std::string::npos) << md;
  EXPECT_NE(md.find("- dcc-sim-02: does not hold: RaLL(F_L1+L2) 120.00 ≥ Our RO 100.00"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Paper: RaLL (Nvidia Titan X GPU) | – | – | – | 92.78 | – | 28.90 | 122.19 | "
                    "243.87 | 4.11 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| Our RO | 2 | 2000 | ? | 4.00 | – | 0.00 | 0.00 | 4.00 | 250.00 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| RaLL(F_L1+L2) | 2 | 2000 | 1 | 3.00 | 2.00 | 400.00 | 1.00 | 406.00 |"),
            std::string::npos)
      << md;
}

TEST_F(TrackingTable, OrderingThatBreaksInTheMiddleDoesNotHold) {
  write({"b_mcl_oxford", "oxford-sim-02", "mcl", "net", "l12", 1.2});  // below RaLL's 1.5
  const std::string md = render_tracking_markdown(build_tracking_table(runs_), nullptr);
  EXPECT_NE(md.find("- oxford-sim-02: does not hold: RaLL(F_L1+L2) 1.50 > MCL(F_L1+L2) 1.20"),
            std::string::npos)
      << md;
  EXPECT_EQ(md.find("| Paper |"), std::string::npos);  // no paper values, no paper columns

  write({"c_rall_oxford", "oxford-sim-02", "kf", "net", "l12", 1.2004});  // 1.20 at 2 decimals
  const std::string close = render_tracking_markdown(build_tracking_table(runs_), nullptr);
  EXPECT_NE(close.find("RaLL(F_L1+L2) 1.2004 > MCL(F_L1+L2) 1.2000"), std::string::npos) << close;
}

TEST_F(TrackingTable, RealRadarHasNoSimulatedNoteAndMixedSaysWhich) {
  fs::remove_all(runs_);
  write({"ro", "oxford-02", "ro", "none", nullptr, 250.0, "real"});
  const json real = build_tracking_table(runs_);
  EXPECT_EQ(real["radar_source"], "real");
  EXPECT_EQ(render_tracking_markdown(real, nullptr).find("simulated"), std::string::npos);

  write({"rall", "oxford-sim-02", "kf", "net", "l12", 1.5});
  const json mixed = build_tracking_table(runs_);
  EXPECT_EQ(mixed["radar_source"], "mixed");
  const std::string md = render_tracking_markdown(mixed, nullptr);
  EXPECT_NE(md.find("Partly simulated radar"), std::string::npos) << md;
  EXPECT_NE(md.find("oxford-sim-02 / RaLL(F_L1+L2) (rall)"), std::string::npos) << md;
}

TEST_F(TrackingTable, TwoRunsInOneCellAreAnErrorNamingBoth) {
  write({"h_rall_again", "oxford-sim-02", "kf", "net", "l12", 1.4});
  const std::string error = build_error();
  EXPECT_NE(error.find((runs_ / "c_rall_oxford").string()), std::string::npos) << error;
  EXPECT_NE(error.find((runs_ / "h_rall_again").string()), std::string::npos) << error;
  EXPECT_NE(error.find("oxford-sim-02 / RaLL(F_L1+L2)"), std::string::npos) << error;
}

TEST_F(TrackingTable, AMissingKeyIsAnErrorNamingTheFileAndTheKey) {
  json report = make_report({"c_rall_oxford", "oxford-sim-02", "kf", "net", "l12", 1.5});
  report["ate"].erase("trans_rmse_m");
  write("c_rall_oxford", report);
  const std::string error = build_error();
  EXPECT_NE(error.find((runs_ / "c_rall_oxford" / "report.json").string()), std::string::npos)
      << error;
  EXPECT_NE(error.find("'ate.trans_rmse_m' is missing"), std::string::npos) << error;
}

TEST_F(TrackingTable, AWrongTypeOrUnknownMethodIsAnError) {
  json report = make_report({"c_rall_oxford", "oxford-sim-02", "kf", "net", "l12", 1.5});
  report["frames"] = "1000";
  write("c_rall_oxford", report);
  EXPECT_NE(build_error().find("'frames' is \"1000\" (expected a non-negative integer)"),
            std::string::npos);

  report["frames"] = 1000;
  report["method"]["training"] = nullptr;  // a net in a KF without saying how it was trained
  write("c_rall_oxford", report);
  EXPECT_NE(build_error().find("'method.training' is null"), std::string::npos);

  report["method"]["filter"] = "ekf";
  write("c_rall_oxford", report);
  EXPECT_NE(build_error().find("'method.filter' is \"ekf\" (expected one of kf, mcl, ro)"),
            std::string::npos);
}

TEST_F(TrackingTable, RunWritesTheTableWithProvenanceAndTheMarkdown) {
  const fs::path out = runs_.string() + "_out";
  const fs::path paper = fs::path(RALL_SOURCE_DIR) / "results" / "paper_values.json";
  ASSERT_EQ(run_table_tracking(runs_, out, paper), 0);
  const json table = read_json(out / "tracking_table.json");
  EXPECT_EQ(table["provenance"]["radar_source"], "simulated");
  EXPECT_EQ(table["provenance"]["inputs"].size(), 8u);  // seven reports and the paper values
  EXPECT_EQ(read_text(out / "tracking_table.md"),
            render_tracking_markdown(table, read_json(paper)));
  fs::remove_all(out);
}

TEST_F(TrackingTable, RunWritesTheBooktabsTable) {
  const fs::path out = runs_.string() + "_out";
  const fs::path paper = fs::path(RALL_SOURCE_DIR) / "results" / "paper_values.json";
  ASSERT_EQ(run_table_tracking(runs_, out, paper), 0);
  const json table = read_json(out / "tracking_table.json");
  const std::string tex = read_text(out / "tracking_table.tex");
  EXPECT_EQ(tex, render_booktabs(tracking_table_document(table, read_json(paper))));
  EXPECT_NE(tex.find("\\caption{RMSE (m / \\textdegree{})}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\label{tab:tracking-timing}"), std::string::npos) << tex;
  EXPECT_NE(tex.find("RaLL(F\\_L1+L2) & 2 & 2000 & 1 &"), std::string::npos) << tex;
  // The paper's timing row under a rule of its own.
  EXPECT_NE(tex.find("\\midrule\nPaper: RaLL (Nvidia Titan X GPU) &"), std::string::npos) << tex;
  EXPECT_NE(tex.find("\\par\\footnotesize \\textbf{Simulated radar.}"), std::string::npos);
  fs::remove_all(out);
}

TEST_F(TrackingTable, AMethodWithoutAColumnIsSkipped) {
  write({"i_mad_mcl", "oxford-sim-02", "mcl", "mad", nullptr, 9.0});
  const json table = build_tracking_table(runs_);
  EXPECT_EQ(table["inputs"].size(), 7u);
  EXPECT_EQ(table["rows"]["oxford-sim-02"]["MCL(F_L1+L2)"]["run"], "b_mcl_oxford");
}

TEST_F(TrackingTable, ANanErrorIsShownAndBreaksTheOrdering) {
  json report = make_report({"c_rall_oxford", "oxford-sim-02", "kf", "net", "l12", 1.5});
  report["ate"]["trans_rmse_m"] = nullptr;  // how nlohmann-json writes a NaN
  write("c_rall_oxford", report);
  const json table = build_tracking_table(runs_);
  EXPECT_TRUE(table["rows"]["oxford-sim-02"]["RaLL(F_L1+L2)"]["trans_rmse_m"].is_null());
  const std::string md = render_tracking_markdown(table, nullptr);
  EXPECT_NE(line_starting(md, "| oxford-sim-02 |", "## RMSE").find("| NaN / 0.15 |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("- oxford-sim-02: does not hold: RaLL(F_L1+L2,L3) 1.00 vs RaLL(F_L1+L2) NaN; "
                    "RaLL(F_L1+L2) NaN vs MCL(F_L1+L2) 3.00"),
            std::string::npos)
      << md;
}
