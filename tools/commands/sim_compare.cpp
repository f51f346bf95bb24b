#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/sim_vs_real.hpp"

namespace rall::tools {

datasets::RadarSimParams load_sim_params(const std::string& path) {
  if (path.empty()) return {};
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the simulator parameters");
  try {
    return datasets::sim_params_from_json(nlohmann::json::parse(in));
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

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
  metrics::write_text_atomically(json_path, result.report.dump(2) + "\n");
  datasets::write_png_atomically(std::filesystem::path(args.out) / "sim_vs_real.png", result.picture);
  for (const char* block : {"mulran", "oxford"}) {
    const auto& b = result.report[block];
    std::cout << block << ": simulated vs real " << b["simulated_vs_real"].dump() << "\n"
              << block << ": naive vs real     " << b["naive_vs_real"].dump() << "\n";
  }
  std::cout << "all thresholds met: " << (result.report["all_pass"].get<bool>() ? "yes" : "NO")
            << "; naive baseline misses: "
            << (result.report["naive_fails_some"].get<bool>() ? "yes" : "NO") << "\n"
            << "wrote " << json_path.string() << "\n";
  return result.report["all_pass"].get<bool>() ? 0 : 4;
}

}  // namespace rall::tools
