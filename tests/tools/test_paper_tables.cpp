// The paper tables of `rall reproduce tables`: pooling rules on small made-up reports, and the
// merge never failing on missing runs.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "rall/base/atomic_write.hpp"
#include "rall/tools/paper_tables.hpp"
#include "rall/tools/pooled_tracking.hpp"
#include "rall/tools/reproduce_tables.hpp"

namespace rall::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rall_paper_tables_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

json track_report(const std::string& sequence, const std::string& filter,
                  const std::string& measurement, const json& training) {
  return {{"sequence", sequence},
          {"radar_source", "simulated"},
          {"frames", 3},
          {"method",
           {{"filter", filter},
            {"measurement", measurement},
            {"training", training},
            {"threads", 1},
            {"precision", "bf16"}}},
          {"ate",
           {{"trans_rmse_m", 1.0},
            {"rot_rmse_deg", 1.0},
            {"trans_median_m", 1.0},
            {"rot_median_deg", 1.0},
            {"align", "none"}}},
          {"diverged", false},
          {"frame_range", {0, 3}},
          {"length_m", 3.0},
          {"timing_ms_per_frame",
           {{"odometry", 2.0}, {"measurement", 10.0}, {"filter", 1.0}, {"total", 20.0}}},
          {"provenance", {{"machine", {{"cpu", "Test CPU"}, {"logical_cores", 2}}}}}};
}

void write_run(const fs::path& track_dir, const std::string& name, const json& report,
               const std::vector<double>& trans, const std::vector<double>& rot) {
  base::write_text_atomically(track_dir / name / "report.json", report.dump());
  std::string csv = "frame,distance_m,trans_error_m,rot_error_deg,gt_x_m,gt_y_m,gt_theta_rad\n";
  for (std::size_t i = 0; i < trans.size(); ++i)
    csv += std::to_string(i) + "," + std::to_string(i * 1.5) + "," + std::to_string(trans[i]) +
           "," + std::to_string(rot[i]) + ",0,0,0\n";
  base::write_text_atomically(track_dir / name / "errors.csv", csv);
}

TEST(PaperTables, PooledRowsUseEveryFrameOfTheGroup) {
  const fs::path track = fresh_dir("pooled") / "track";
  write_run(track, "oxford-sim-02-ro", track_report("oxford-sim-02", "ro", "none", nullptr),
            {1, 2, 3}, {0.5, 0.5, 0.5});
  write_run(track, "oxford-sim-03-ro", track_report("oxford-sim-03", "ro", "none", nullptr), {4, 5},
            {1, 1});
  write_run(track, "dcc-sim-02-ro", track_report("dcc-sim-02", "ro", "none", nullptr), {10}, {2});
  const json pooled = pooled_tracking_rows(read_track_runs(track), track);
  const json& robotcar = pooled["RobotCar-all"]["Our RO"];
  EXPECT_NEAR(robotcar["trans_rmse_m"].get<double>(), std::sqrt((1 + 4 + 9 + 16 + 25) / 5.0), 1e-9);
  EXPECT_DOUBLE_EQ(robotcar["trans_median_m"].get<double>(), 3.0);
  EXPECT_EQ(robotcar["frames"], 5);
  EXPECT_EQ(pooled["MulRan-all"]["Our RO"]["frames"], 1);
  EXPECT_EQ(pooled["All"]["Our RO"]["frames"], 6);
  EXPECT_DOUBLE_EQ(pooled["All"]["Our RO"]["trans_median_m"].get<double>(), 3.5);  // even count
}

TEST(PaperTables, MalformedErrorsCsvNamesFileAndLine) {
  const fs::path dir = fresh_dir("malformed");
  base::write_text_atomically(dir / "errors.csv", "frame,distance_m,trans,rot\n0,0,1,1\n1,x,2,2\n");
  try {
    read_errors_csv(dir / "errors.csv");
    FAIL() << "expected an input error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("errors.csv:3"), std::string::npos) << e.what();
  }
}

TEST(PaperTables, DriftPoolsRobotCarSegmentsWeightedByCount) {
  std::vector<TrackRun> runs;
  auto with_kitti = [](json r, double trans, double rot_per_m, int segments) {
    r["kitti"] = {{"trans_pct", trans},
                  {"rot_deg_per_m", rot_per_m},
                  {"segments", segments},
                  {"per_length",
                   {{"100",
                     {{"trans_pct", 2 * trans},
                      {"rot_deg_per_100m", 100 * rot_per_m},
                      {"segments", segments}}}}}};
    return r;
  };
  runs.push_back({"a", "Our RO",
                  with_kitti(track_report("oxford-sim-02", "ro", "none", nullptr), 1.0, 0.01, 10)});
  runs.push_back({"b", "Our RO",
                  with_kitti(track_report("oxford-sim-03", "ro", "none", nullptr), 4.0, 0.04, 30)});
  runs.push_back({"c", "Our RO",
                  with_kitti(track_report("dcc-sim-02", "ro", "none", nullptr), 100.0, 1.0, 50)});
  const PaperTable t = drift_table(runs, json());
  const json& pooled = t.data["pooled"]["Our RO"];
  EXPECT_NEAR(pooled["kitti_100_800m"]["trans_pct"].get<double>(), (10 * 1.0 + 30 * 4.0) / 40,
              1e-12);
  EXPECT_NEAR(pooled["kitti_100_800m"]["rot_deg_per_m"].get<double>(), (0.1 + 1.2) / 40, 1e-12);
  EXPECT_NEAR(pooled["kitti_100m"]["trans_pct"].get<double>(), 2 * 3.25, 1e-12);
  EXPECT_EQ(pooled["runs"], 2);        // dcc-sim-02 is not RobotCar
  EXPECT_FALSE(t.doc.banner.empty());  // simulated radar
}

TEST(PaperTables, LargeOffsetsPoolChunksBySamples) {
  auto chunk = [](const std::string& sequence, int samples, double x) {
    return json{{"sequence", sequence},
                {"measurement", "net"},
                {"radar_source", "simulated"},
                {"offset_error",
                 {{"samples", samples},
                  {"x_mean_abs_m", x},
                  {"y_mean_abs_m", 2 * x},
                  {"theta_mean_abs_deg", 3 * x}}}};
  };
  const PaperTable t =
      large_offsets_table({chunk("oxford-sim-02", 10, 1.0), chunk("oxford-sim-02", 30, 2.0),
                           chunk("kaist-sim-02", 5, 7.0)},
                          {}, json());
  const json& robotcar = t.data["pooled"]["RobotCar"]["net"];
  EXPECT_EQ(robotcar["samples"], 40);
  EXPECT_NEAR(robotcar["x_mean_abs_m"].get<double>(), (10 + 60) / 40.0, 1e-12);
  EXPECT_NEAR(robotcar["theta_mean_abs_deg"].get<double>(), 3 * 70 / 40.0, 1e-12);
  EXPECT_EQ(t.data["pooled"]["MulRan"]["net"]["samples"], 5);
}

TEST(PaperTables, MergeListsMissingRunsAndNeverFailsOnThem) {
  const fs::path runs = fresh_dir("merge");
  const json plan = {{"profile", "smoke"},
                     {"odometry", "icp"},
                     {"stages", 2},
                     {"jobs",
                      {{{"id", "track-oxford-sim-02-ro"},
                        {"kind", "track"},
                        {"stage", 1},
                        {"args", {"track", "--out", "track/oxford-sim-02-ro"}},
                        {"report", "track/oxford-sim-02-ro/report.json"},
                        {"command", "x"},
                        {"meta", {{"method", "Our RO"}, {"model", ""}}}},
                       {{"id", "track-dcc-sim-02-ro"},
                        {"kind", "track"},
                        {"stage", 1},
                        {"args", {"track", "--out", "track/dcc-sim-02-ro"}},
                        {"report", "track/dcc-sim-02-ro/report.json"},
                        {"command", "y"},
                        {"meta", {{"method", "Our RO"}, {"model", ""}}}}}}};
  base::write_text_atomically(runs / "plan.json", plan.dump());
  json report = track_report("oxford-sim-02", "ro", "none", nullptr);
  report["provenance"]["command"] = "/bin/rall track --out track/oxford-sim-02-ro";
  report["provenance"]["inputs"] = json::object();
  write_run(runs / "track", "oxford-sim-02-ro", report, {1, 2, 3}, {1, 1, 1});
  const ReproduceTablesSummary s = reproduce_tables(
      runs, runs / "tables", fs::path(RALL_SOURCE_DIR) / "results/paper_values.json", false);
  EXPECT_EQ(s.planned, 2);
  EXPECT_EQ(s.finished, 1);
  ASSERT_EQ(s.missing.size(), 1u);
  EXPECT_EQ(s.missing[0], "track-dcc-sim-02-ro: no report");
  EXPECT_TRUE(fs::exists(runs / "tables" / "global_trajectory.tex"));
  std::ifstream in(runs / "tables" / "missing_runs.json");
  EXPECT_EQ(json::parse(in)["missing"][0]["id"], "track-dcc-sim-02-ro");
}

}  // namespace
}  // namespace rall::tools
