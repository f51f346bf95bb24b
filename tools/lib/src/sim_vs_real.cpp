#include "rall/tools/sim_vs_real.hpp"

#include <opencv2/imgproc.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/radar_realism_stats.hpp"
#include "rall/datasets/radar_texture_stats.hpp"
#include "rall/sim/radar_simulator.hpp"
#include "rall/tools/real_samples.hpp"

namespace rall::tools {

namespace {

constexpr double kOccupiedRadiusM = 1.0;  // GT and map are good to about a metre
constexpr int kPicturePx = 400;
constexpr double kPictureResM = 0.3;
constexpr double kPictureGain = 2.0;

cv::Mat view(const core::PolarScan& scan, double gain) {
  datasets::CartesianGrid grid;
  grid.size_px = kPicturePx;
  grid.res_m = kPictureResM;
  cv::Mat image = datasets::polar_to_cartesian(scan, grid), out;
  image.convertTo(image, CV_8UC1, gain);
  cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  return out;
}

cv::Mat labelled(cv::Mat tile, const std::string& text) {
  cv::putText(tile, text, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 220, 255}, 2);
  return tile;
}

struct Side {
  std::vector<core::PolarScan> scans;
  std::vector<datasets::MapReference> refs;
};

nlohmann::json compare_block(const Side& real, const Side& sim, const Side& naive,
                             const datasets::TextureThresholds& thresholds) {
  const datasets::TextureWindow window;
  const auto real_stats = datasets::compute_texture_stats(real.scans, window, real.refs);
  const auto sim_stats = datasets::compute_texture_stats(sim.scans, window, sim.refs);
  const auto naive_stats = datasets::compute_texture_stats(naive.scans, window, naive.refs);
  nlohmann::json j;
  j["real"] = datasets::to_json(real_stats);
  j["real"]["radar_source"] = "real";
  j["simulated"] = datasets::to_json(sim_stats);
  j["simulated"]["radar_source"] = "simulated";
  j["naive_map_as_radar"] = datasets::to_json(naive_stats);
  j["naive_map_as_radar"]["radar_source"] = "simulated";
  j["simulated_vs_real"] =
      datasets::to_json(datasets::compare_texture(real_stats, sim_stats, thresholds));
  j["naive_vs_real"] =
      datasets::to_json(datasets::compare_texture(real_stats, naive_stats, thresholds));
  return j;
}

nlohmann::json realism_block(const Side& real, const Side& sim, const Side& naive,
                             const cv::Mat& map, const datasets::RealismThresholds& thresholds) {
  const auto real_stats = datasets::compute_realism_stats(real.scans, map, real.refs);
  const auto sim_stats = datasets::compute_realism_stats(sim.scans, map, sim.refs);
  const auto naive_stats = datasets::compute_realism_stats(naive.scans, map, naive.refs);
  return {{"real", datasets::to_json(real_stats)},
          {"simulated", datasets::to_json(sim_stats)},
          {"naive_map_as_radar", datasets::to_json(naive_stats)},
          {"simulated_vs_real",
           datasets::to_json(datasets::compare_realism(real_stats, sim_stats, thresholds))},
          {"naive_vs_real",
           datasets::to_json(datasets::compare_realism(real_stats, naive_stats, thresholds))}};
}

// Real scans, the poses where they were taken, simulated and naive scans at those poses.
struct Block {
  Side real, sim, naive;
  cv::Mat row;
};

Block build_block(const RealScanSet& set, const SimVsRealOptions& options) {
  Block b;
  const cv::Mat occupied = datasets::dilate_occupied(set.map, set.map_info.res_m, kOccupiedRadiusM);
  b.real.scans = set.scans;
  b.sim.scans = simulate_at_poses(set, options.params, options.seed);
  for (std::size_t i = 0; i < set.scans.size(); ++i) {
    const core::Pose2& pose = set.poses[i];
    const datasets::MapReference ref{occupied, set.map_info, pose};
    b.naive.scans.push_back(sim::render_map_as_radar(set.map, set.map_info, set.sensor, pose));
    b.real.refs.push_back(ref);
    b.sim.refs.push_back(ref);
    b.naive.refs.push_back(ref);
  }
  const auto crop = core::crop_map(set.map, set.map_info, set.poses[0], kPicturePx, kPicturePx,
                                   kPictureResM, core::Sampling::kBilinear);
  cv::Mat map_tile;
  cv::cvtColor(crop.image, map_tile, cv::COLOR_GRAY2BGR);
  cv::hconcat(std::vector<cv::Mat>{labelled(map_tile, "lidar map"),
                                   labelled(view(b.real.scans[0], kPictureGain), "real"),
                                   labelled(view(b.sim.scans[0], kPictureGain), "simulated"),
                                   labelled(view(b.naive.scans[0], 1.0), "naive: map as radar")},
              b.row);
  return b;
}

}  // namespace

SimVsRealResult compare_sim_with_real(const SimVsRealOptions& options) {
  const datasets::TextureThresholds thresholds;
  const datasets::RealismThresholds realism_thresholds;
  SimVsRealResult result;
  result.report["realism"]["thresholds"] = datasets::to_json(realism_thresholds);
  result.report["thresholds"] = datasets::to_json(thresholds);
  result.report["sim_params"] = sim::to_json(options.params);
  result.report["sim_seed"] = options.seed;
  result.report["window"] = {{"min_range_m", datasets::TextureWindow{}.min_range_m},
                             {"occupied_radius_m", kOccupiedRadiusM}};
  std::vector<cv::Mat> rows;
  std::vector<core::PolarScan> mulran_real, oxford_real;
  std::vector<datasets::MapReference> oxford_refs;
  cv::Mat oxford_map;
  for (const RealScanSet& set :
       {load_mulran_sample(options.data), load_robotcar_sample(options.data)}) {
    const bool mulran = set.dataset == "MulRan";
    (mulran ? mulran_real : oxford_real) = set.scans;
    Block b = build_block(set, options);
    if (!mulran) {
      oxford_refs = b.real.refs;
      oxford_map = set.map;
    }
    nlohmann::json j = compare_block(b.real, b.sim, b.naive, thresholds);
    j["sensor"] = set.sensor.name;
    if (!mulran) j["scans"] = set.scans.size();
    nlohmann::json place = set.ground_truth;
    place.erase("method");
    place.erase("uncertainty_m");
    place.erase("uncertainty_deg");
    j["place"] = place;
    result.report[mulran ? "mulran" : "oxford"] = j;
    result.report["realism"][mulran ? "mulran" : "oxford"] =
        realism_block(b.real, b.sim, b.naive, set.map, realism_thresholds);
    rows.push_back(b.row);
  }
  {  // How far apart real radar is from real radar: the scale the thresholds were set on.
    const datasets::TextureWindow window;
    const std::vector<core::PolarScan> first(oxford_real.begin(), oxford_real.begin() + 5);
    const std::vector<core::PolarScan> rest(oxford_real.begin() + 5, oxford_real.end());
    result.report["real_vs_real"]["oxford_first5_vs_rest"] = datasets::to_json(
        datasets::compare_texture(datasets::compute_texture_stats(first, window),
                                  datasets::compute_texture_stats(rest, window), thresholds));
    result.report["real_vs_real"]["oxford_vs_mulran"] = datasets::to_json(datasets::compare_texture(
        datasets::compute_texture_stats(oxford_real, window),
        datasets::compute_texture_stats(mulran_real, window), thresholds));
  }
  {  // The realism statistics' scale, real against real (across sensors without the maps).
    auto split = [](const auto& v, std::size_t a, std::size_t b) {
      return std::vector<typename std::decay_t<decltype(v)>::value_type>(v.begin() + a,
                                                                         v.begin() + b);
    };
    const std::size_t n = oxford_real.size();
    const cv::Mat no_map;
    auto& rr = result.report["realism"]["real_vs_real"];
    rr["oxford_first5_vs_rest"] = datasets::to_json(datasets::compare_realism(
        datasets::compute_realism_stats(split(oxford_real, 0, 5), oxford_map,
                                        split(oxford_refs, 0, 5)),
        datasets::compute_realism_stats(split(oxford_real, 5, n), oxford_map,
                                        split(oxford_refs, 5, n)),
        realism_thresholds));
    rr["oxford_vs_mulran"] = datasets::to_json(datasets::compare_realism(
        datasets::compute_realism_stats(oxford_real, no_map, {}),
        datasets::compute_realism_stats(mulran_real, no_map, {}), realism_thresholds));
  }
  result.report["realism_all_pass"] =
      result.report["realism"]["mulran"]["simulated_vs_real"]["pass"]["all"].get<bool>() &&
      result.report["realism"]["oxford"]["simulated_vs_real"]["pass"]["all"].get<bool>();
  result.report["all_pass"] =
      result.report["mulran"]["simulated_vs_real"]["pass"]["all"].get<bool>() &&
      result.report["oxford"]["simulated_vs_real"]["pass"]["all"].get<bool>();
  result.report["naive_fails_some"] =
      !result.report["mulran"]["naive_vs_real"]["pass"]["all"].get<bool>() &&
      !result.report["oxford"]["naive_vs_real"]["pass"]["all"].get<bool>();
  cv::vconcat(rows, result.picture);
  return result;
}

}  // namespace rall::tools
