#include "rall/tools/sim_vs_real.hpp"

#include <opencv2/imgproc.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/radar_map_alignment.hpp"
#include "rall/datasets/radar_simulator.hpp"
#include "rall/datasets/radar_texture_stats.hpp"
#include "rall/datasets/robotcar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "rall/metrics/input_error.hpp"

namespace rall::tools {

namespace {

namespace fs = std::filesystem;
constexpr double kOccupiedRadiusM = 1.0;  // GT and map are good to about a metre
constexpr int kPicturePx = 400;
constexpr double kPictureResM = 0.3;
constexpr double kPictureGain = 2.0;

struct Place {
  std::string name, map_png, gt_file;
  std::array<double, 4> abcd;
  int gt_line;
};

fs::path require(const fs::path& path) {
  if (!fs::exists(path))
    metrics::throw_input_error(path.string(), 0, "missing (sim-vs-real input)");
  return path;
}

struct LoadedMap {
  cv::Mat image;
  core::MapInfo info;
};

LoadedMap load_map(const fs::path& release, const Place& place) {
  LoadedMap m;
  m.info.image = require(release / "maps" / place.map_png);
  m.info.res_m = 0.25;
  m.info.convention_abcd = place.abcd;
  m.image = core::load_map_image(m.info);
  return m;
}

cv::Mat view(const datasets::PolarScan& scan, double gain) {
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
  std::vector<datasets::PolarScan> scans;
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

// Real scans, the poses where they were taken, simulated and naive scans at those poses.
struct Block {
  Side real, sim, naive;
  nlohmann::json where;
  cv::Mat row;
};

Block build_block(const std::vector<datasets::PolarScan>& real_scans,
                  const std::vector<core::Pose2>& poses, const LoadedMap& map,
                  const std::vector<core::Pose2>& route, const datasets::RadarSensor& sensor,
                  const SimVsRealOptions& options) {
  Block b;
  const cv::Mat occupied = datasets::dilate_occupied(map.image, map.info.res_m, kOccupiedRadiusM);
  const datasets::SimWorld world(map.image, map.info, route, options.params, options.seed);
  const datasets::RadarSimulator simulator(world, sensor, options.params, options.seed);
  for (std::size_t i = 0; i < real_scans.size(); ++i) {
    const datasets::MapReference ref{occupied, map.info, poses[i]};
    b.real.scans.push_back(real_scans[i]);
    b.sim.scans.push_back(simulator.render(static_cast<int>(i), poses[i], 0.25 * i, 0));
    b.naive.scans.push_back(datasets::render_map_as_radar(map.image, map.info, sensor, poses[i]));
    b.real.refs.push_back(ref);
    b.sim.refs.push_back(ref);
    b.naive.refs.push_back(ref);
  }
  const auto crop = core::crop_map(map.image, map.info, poses[0], kPicturePx, kPicturePx,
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

nlohmann::json pose_json(const core::Pose2& p) {
  return {p.x, p.y, p.theta};
}

}  // namespace

SimVsRealResult compare_sim_with_real(const SimVsRealOptions& options) {
  const fs::path release = options.data / "rall-official";
  const datasets::TextureThresholds thresholds;
  SimVsRealResult result;
  result.report["thresholds"] = datasets::to_json(thresholds);
  result.report["sim_params"] = datasets::to_json(options.params);
  result.report["sim_seed"] = options.seed;
  result.report["window"] = {{"min_range_m", datasets::TextureWindow{}.min_range_m},
                             {"occupied_radius_m", kOccupiedRadiusM}};
  std::vector<cv::Mat> rows;
  std::vector<datasets::PolarScan> mulran_real, oxford_real;

  {  // MulRan: the ray sample at DCC-01 frame 0, pose refined on the DCC map.
    const Place place{"mulran",
                      "laser_map_dcc.png",
                      "gt_poses/MulRan/pose_dcc_01.txt",
                      {-200, 600, -200, 600},
                      0};
    const LoadedMap map = load_map(release, place);
    const auto route = datasets::read_pose2_file(require(release / place.gt_file));
    const auto scan = datasets::read_mulran_ray_csv(
        require(options.data / "mulran-sample/ray/1564718976161407002.csv"));
    const auto aligned = datasets::align_scan_to_map(scan, map.image, map.info, route[0]);
    mulran_real = {scan};
    Block b = build_block({scan}, {aligned.pose}, map, route, datasets::cir204h(), options);
    nlohmann::json j = compare_block(b.real, b.sim, b.naive, thresholds);
    j["sensor"] = "cir204h";
    j["place"] = {{"gt_file", place.gt_file},
                  {"gt_line", 0},
                  {"pose_refined", pose_json(aligned.pose)},
                  {"refine_offset", pose_json(aligned.offset)},
                  {"zncc", aligned.zncc}};
    result.report["mulran"] = j;
    rows.push_back(b.row);
  }
  {  // Oxford: the eleven sample scans, the first placed at Oxford-02 frame 4379 and refined,
     // the rest chained with the sample's GT radar odometry.
    const Place place{"oxford",
                      "oxford_laser_map.png",
                      "gt_poses/RobotCar/pose_xy_02.txt",
                      {-800, 1200, -500, 1500},
                      4379};
    const LoadedMap map = load_map(release, place);
    const auto route = datasets::read_pose2_file(require(release / place.gt_file));
    const fs::path sample = options.data / "robotcar-sample";
    std::vector<datasets::PolarScan> scans;
    std::vector<int64_t> stamps;
    for (const auto& file : datasets::list_robotcar_scans(require(sample / "radar"))) {
      scans.push_back(datasets::read_robotcar_scan(file.path));
      stamps.push_back(file.stamp_us);
    }
    const auto aligned =
        datasets::align_scan_to_map(scans[0], map.image, map.info, route[place.gt_line]);
    const auto chain = datasets::integrate_robotcar_odometry(
        datasets::read_robotcar_radar_odometry(require(sample / "gt/radar_odometry.csv")), stamps,
        aligned.pose);
    scans.resize(chain.poses.size());
    oxford_real = scans;
    Block b = build_block(scans, chain.poses, map, route, datasets::cts350x(), options);
    nlohmann::json j = compare_block(b.real, b.sim, b.naive, thresholds);
    j["sensor"] = "cts350x";
    j["scans"] = scans.size();
    j["place"] = {{"gt_file", place.gt_file},
                  {"gt_line", place.gt_line},
                  {"pose_refined", pose_json(aligned.pose)},
                  {"refine_offset", pose_json(aligned.offset)},
                  {"zncc", aligned.zncc}};
    result.report["oxford"] = j;
    rows.push_back(b.row);
  }
  {  // How far apart real radar is from real radar: the scale the thresholds were set on.
    const datasets::TextureWindow window;
    const std::vector<datasets::PolarScan> first(oxford_real.begin(), oxford_real.begin() + 5);
    const std::vector<datasets::PolarScan> rest(oxford_real.begin() + 5, oxford_real.end());
    result.report["real_vs_real"]["oxford_first5_vs_rest"] = datasets::to_json(
        datasets::compare_texture(datasets::compute_texture_stats(first, window),
                                  datasets::compute_texture_stats(rest, window), thresholds));
    result.report["real_vs_real"]["oxford_vs_mulran"] = datasets::to_json(datasets::compare_texture(
        datasets::compute_texture_stats(oxford_real, window),
        datasets::compute_texture_stats(mulran_real, window), thresholds));
  }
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
