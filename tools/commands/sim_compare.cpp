#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/png_write.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/sim_vs_real.hpp"

namespace rall::tools {

sim::RadarSimParams load_sim_params(const std::string& path) {
  if (path.empty()) return {};
  std::ifstream in(path);
  if (!in) throw base::InputError(path + ": cannot open the simulator parameters");
  try {
    return sim::sim_params_from_json(nlohmann::json::parse(in));
  } catch (const std::exception& e) {  // a parse error, or a key out of its range or set
    throw base::InputError(path + ": " + e.what());
  }
}

namespace {

std::string verdict_of(const nlohmann::json& c) {
  std::string verdict;
  for (const auto& [key, ok] : c["pass"].items())
    if (key != "all" && !ok.get<bool>()) verdict += (verdict.empty() ? "missed: " : ", ") + key;
  return verdict.empty() ? "all met" : verdict;
}

std::string row(const std::string& what, const std::string& side, const nlohmann::json& c) {
  char buf[320];
  const nlohmann::json& e = c["map_energy_ratio"];
  std::snprintf(buf, sizeof buf, "| %s | %s | %.4f | %.3f | %.3f | %.3f | %s |", what.c_str(),
                side.c_str(), c["histogram_jsd_bits"].get<double>(),
                c["empty_fraction_abs_diff"].get<double>(),
                c["azimuth_autocorr_max_abs_diff"].get<double>(),
                c["range_autocorr_max_abs_diff"].get<double>(),
                e.is_null() ? "–" : std::to_string(e.get<double>()).substr(0, 4).c_str());
  return std::string(buf) + " " + (c.contains("pass") ? verdict_of(c) : "") + " |\n";
}

std::string realism_row(const std::string& what, const std::string& side, const nlohmann::json& c) {
  char buf[320];
  std::snprintf(buf, sizeof buf, "| %s | %s | %.3f | %.3f | %.3f | %.2f | %s |\n", what.c_str(),
                side.c_str(), c["wall_continuity_abs_diff"].get<double>(),
                c["azimuth_hf_power_abs_diff"].get<double>(),
                c["map_zncc_max_abs_diff"].get<double>(), c["near_ring_ratio"].get<double>(),
                verdict_of(c).c_str());
  return buf;
}

std::string realism_values(const std::string& what, const nlohmann::json& s) {
  std::string zncc = "–";
  if (s.contains("map_zncc_by_range")) {
    zncc.clear();
    for (const auto& z : s["map_zncc_by_range"])
      zncc += (zncc.empty() ? "" : " / ") + std::to_string(z.get<double>()).substr(0, 5);
  }
  char buf[320];
  std::snprintf(buf, sizeof buf, "| %s | %.3f | %.3f | %s | %.2f |\n", what.c_str(),
                s["wall_continuity"].get<double>(), s["azimuth_hf_power"].get<double>(),
                zncc.c_str(), s["near_ring_ratio"].get<double>());
  return buf;
}

// The realism statistics (radar_realism_stats.hpp): differences with thresholds, then values.
std::string realism_tables(const nlohmann::json& r) {
  const nlohmann::json& x = r["realism"];
  const nlohmann::json& t = x["thresholds"];
  std::string md =
      "\n## How structure shows (realism statistics)\n\nThresholds fixed from real against "
      "real before any simulator change; reported, not yet part of the exit code (the simulator "
      "has not been changed to meet them: training covers the gaps by randomizing it).\n\n"
      "| data | compared | wall continuity, abs diff | azimuth HF power, abs diff | map ZNCC by "
      "range, max abs diff | near-ring ratio | verdict |\n|---|---|---|---|---|---|---|\n";
  char buf[256];
  std::snprintf(buf, sizeof buf, "| thresholds | | <= %.2f | <= %.2f | <= %.2f | <= %.1f | |\n",
                t["wall_continuity_abs_max"].get<double>(),
                t["azimuth_hf_power_abs_max"].get<double>(), t["map_zncc_abs_max"].get<double>(),
                t["near_ring_ratio_max"].get<double>());
  md += buf;
  for (const auto& [key, label] :
       {std::pair<std::string, std::string>{"mulran", "MulRan"}, {"oxford", "Oxford"}}) {
    md += realism_row(label, "simulated", x[key]["simulated_vs_real"]);
    md += realism_row("", "naive: map as radar", x[key]["naive_vs_real"]);
  }
  md += realism_row("real vs real", "Oxford scans 0-4 vs 5-10",
                    x["real_vs_real"]["oxford_first5_vs_rest"]);
  md += realism_row("real vs real", "Oxford vs MulRan (no map)",
                    x["real_vs_real"]["oxford_vs_mulran"]);
  md +=
      "\n| radar | wall continuity | azimuth HF power | map ZNCC at 2.5-15 / 15-30 / 30-45 / "
      "45-64 m | near-ring ratio |\n|---|---|---|---|---|\n";
  for (const auto& [key, label] :
       {std::pair<std::string, std::string>{"mulran", "MulRan"}, {"oxford", "Oxford"}}) {
    md += realism_values(label + " real", x[key]["real"]);
    md += realism_values(label + " simulated", x[key]["simulated"]);
    md += realism_values(label + " naive", x[key]["naive_map_as_radar"]);
  }
  return md;
}

// The table, generated from the report (never typed by hand).
std::string markdown_table(const nlohmann::json& r) {
  const nlohmann::json& t = r["thresholds"];
  std::string md =
      "# Simulated versus real radar\n\nGenerated by `rall sim compare` from sim_vs_real.json. "
      "Simulated rows are the simulator's output, not the datasets' radar.\n\n"
      "| data | compared | histogram JSD [bits] | empty-bin fraction, abs diff | azimuth "
      "autocorr, max abs diff | range autocorr, max abs diff | map energy ratio | verdict |\n"
      "|---|---|---|---|---|---|---|---|\n";
  char buf[256];
  std::snprintf(
      buf, sizeof buf, "| thresholds | | <= %.3f | <= %.3f | <= %.3f | <= %.3f | <= %.2f | |\n",
      t["histogram_jsd_bits_max"].get<double>(), t["empty_fraction_abs_max"].get<double>(),
      t["azimuth_autocorr_abs_max"].get<double>(), t["range_autocorr_abs_max"].get<double>(),
      t["map_energy_ratio_max"].get<double>());
  md += buf;
  md += row("MulRan, 1 real CIR204-H frame", "simulated", r["mulran"]["simulated_vs_real"]);
  md += row("", "naive: map as radar", r["mulran"]["naive_vs_real"]);
  md += row("Oxford, 11 real CTS350-X scans", "simulated", r["oxford"]["simulated_vs_real"]);
  md += row("", "naive: map as radar", r["oxford"]["naive_vs_real"]);
  md += row("real vs real", "Oxford scans 0-4 vs 5-10", r["real_vs_real"]["oxford_first5_vs_rest"]);
  md += row("real vs real", "Oxford vs MulRan", r["real_vs_real"]["oxford_vs_mulran"]);
  if (r.contains("realism")) md += realism_tables(r);
  return md;
}

}  // namespace

int run_sim_compare(const SimCompareArgs& args) {
  SimVsRealOptions options;
  options.data = args.data;
  options.params = load_sim_params(args.params);
  options.seed = args.seed;
  SimVsRealResult result = compare_sim_with_real(options);
  std::vector<std::filesystem::path> inputs = {
      options.data / "mulran-sample/ray/1564718976161407002.csv",
      options.data / "rall-official/maps/laser_map_dcc.png",
      options.data / "rall-official/maps/oxford_laser_map.png",
      options.data / "robotcar-sample/gt/radar_odometry.csv"};
  if (!args.params.empty()) inputs.emplace_back(args.params);
  result.report["provenance"] = make_provenance(inputs, "simulated");
  result.report["provenance"]["note"] =
      "compares real radar samples (radar_source real) with simulated frames; the simulated "
      "figures are not the datasets' radar";
  std::filesystem::create_directories(args.out);
  const auto json_path = std::filesystem::path(args.out) / "sim_vs_real.json";
  base::write_text_atomically(json_path, result.report.dump(2) + "\n");
  core::write_png_atomically(std::filesystem::path(args.out) / "sim_vs_real.png", result.picture);
  base::write_text_atomically(std::filesystem::path(args.out) / "sim_vs_real.md",
                              markdown_table(result.report));
  for (const char* block : {"mulran", "oxford"}) {
    const auto& b = result.report[block];
    std::cout << block << ": simulated vs real " << b["simulated_vs_real"].dump() << "\n"
              << block << ": naive vs real     " << b["naive_vs_real"].dump() << "\n";
  }
  std::cout << "all thresholds met: " << (result.report["all_pass"].get<bool>() ? "yes" : "NO")
            << "; naive baseline misses: "
            << (result.report["naive_fails_some"].get<bool>() ? "yes" : "NO") << "\n"
            << "wrote " << json_path.string() << "\n";
  return result.report["all_pass"].get<bool>() ? 0 : 3;
}

}  // namespace rall::tools
