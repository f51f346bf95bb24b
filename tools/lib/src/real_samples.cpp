#include "rall/tools/real_samples.hpp"

#include <algorithm>

#include "rall/base/input_error.hpp"
#include "rall/core/map_info.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/radar_map_alignment.hpp"
#include "rall/datasets/robotcar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "rall/datasets/sequence.hpp"
#include "rall/sim/radar_simulator.hpp"
#include "rall/sim/sim_world.hpp"

namespace rall::tools {

namespace {

namespace fs = std::filesystem;

// The first real scan's pose is refined by map correlation on a 0.5 m / 1.5 deg grid; the
// refinement's own spread is about a grid step.
constexpr double kRefinedPoseUncertaintyM = 0.5;
constexpr double kRefinedPoseUncertaintyDeg = 1.5;

fs::path require(const fs::path& path) {
  if (!fs::exists(path)) base::throw_input_error(path.string(), 0, "missing (real radar sample)");
  return path;
}

// A set on one of the release's maps, its world route the release GT file `gt_file`.
RealScanSet release_set(const std::string& name, const std::string& dataset,
                        const core::RadarSensor& sensor, const fs::path& data,
                        const std::string& png, const std::array<double, 4>& abcd,
                        const std::string& gt_file) {
  RealScanSet set;
  set.name = name;
  set.dataset = dataset;
  set.sensor = sensor;
  const fs::path release = data / "rall-official";
  set.map_info.image = require(release / "maps" / png);
  set.map_info.res_m = 0.25;
  set.map_info.convention_abcd = abcd;
  set.map = core::load_map_image(set.map_info);
  set.inputs.push_back(set.map_info.image);
  set.world_route = datasets::read_pose2_file(require(release / gt_file));
  return set;
}

nlohmann::json pose_json(const core::Pose2& p) {
  return {p.x, p.y, p.theta};
}

nlohmann::json refinement_json(const std::string& gt_file, int gt_line,
                               const datasets::AlignmentResult& a, const std::string& then) {
  return {{"method", "release GT line " + std::to_string(gt_line) + " of " + gt_file +
                         ", refined by map correlation" + then},
          {"gt_file", gt_file},
          {"gt_line", gt_line},
          {"pose_refined", pose_json(a.pose)},
          {"refine_offset", pose_json(a.offset)},
          {"zncc", a.zncc},
          {"uncertainty_m", kRefinedPoseUncertaintyM},
          {"uncertainty_deg", kRefinedPoseUncertaintyDeg}};
}

}  // namespace

RealScanSet load_robotcar_sample(const fs::path& data) {
  const std::string gt_file = "gt_poses/RobotCar/pose_xy_02.txt";
  constexpr int kGtLine = 4379;
  RealScanSet set = release_set("robotcar-sample", "RobotCar", core::cts350x(), data,
                                "oxford_laser_map.png", {-800, 1200, -500, 1500}, gt_file);
  const fs::path sample = data / "robotcar-sample";
  std::vector<int64_t> stamps;
  for (const auto& file : datasets::list_robotcar_scans(require(sample / "radar"))) {
    set.scans.push_back(datasets::read_robotcar_scan(file.path));
    stamps.push_back(file.stamp_us);
    set.inputs.push_back(file.path);
  }
  const auto aligned = datasets::align_scan_to_map(set.scans.at(0), set.map, set.map_info,
                                                   set.world_route.at(kGtLine));
  const fs::path odometry = require(sample / "gt/radar_odometry.csv");
  set.inputs.push_back(odometry);
  const auto chain = datasets::integrate_robotcar_odometry(
      datasets::read_robotcar_radar_odometry(odometry), stamps, aligned.pose);
  set.poses = chain.poses;
  set.scans.resize(set.poses.size());
  set.ground_truth = refinement_json(
      gt_file, kGtLine, aligned,
      " for the first scan; the others chained from it by the sample's gt/radar_odometry.csv "
      "(the dataset's own scan-matching GT, centimetres per step)");
  return set;
}

RealScanSet load_mulran_sample(const fs::path& data) {
  const std::string gt_file = "gt_poses/MulRan/pose_dcc_01.txt";
  RealScanSet set = release_set("mulran-sample", "MulRan", core::cir204h(), data,
                                "laser_map_dcc.png", {-200, 600, -200, 600}, gt_file);
  const fs::path ray = require(data / "mulran-sample/ray/1564718976161407002.csv");
  set.inputs.push_back(ray);
  set.scans = {datasets::read_mulran_ray_csv(ray)};
  const auto aligned =
      datasets::align_scan_to_map(set.scans[0], set.map, set.map_info, set.world_route.at(0));
  set.poses = {aligned.pose};
  set.ground_truth = refinement_json(gt_file, 0, aligned, "");
  return set;
}

RealScanSet load_real_sequence(const fs::path& dir, int max_frames) {
  const datasets::Sequence sequence = datasets::Sequence::open(dir);
  const auto& d = sequence.description();
  if (d.radar_source != datasets::RadarSource::kReal)
    base::throw_input_error(
        (dir / "sequence.json").string(), 0,
        "radar_source is '" + datasets::name_of(d.radar_source) + "', expected real");
  RealScanSet set;
  set.name = d.name;
  set.dataset = d.layout == datasets::SequenceLayout::kMulRan ? "MulRan" : "RobotCar";
  set.sensor = datasets::sensor_of(d);
  set.map_info = core::read_map_json(sequence.map_json());
  set.map = core::load_map_image(set.map_info);
  set.inputs = {dir / "sequence.json", set.map_info.image};
  const auto gt = sequence.gt_poses();
  set.world_route = gt;
  const int n = static_cast<int>(sequence.size());
  const int count = std::min(n, std::max(1, max_frames));
  for (int k = 0; k < count; ++k) {
    const int i = count == 1 ? 0 : static_cast<int>(static_cast<long>(k) * (n - 1) / (count - 1));
    set.scans.push_back(sequence.scan(i));
    set.poses.push_back(gt[i]);
  }
  set.ground_truth = {{"method", "the sequence's own GT (" + d.gt_file + ")"},
                      {"frames_used", count},
                      {"frames", n}};
  return set;
}

nlohmann::json check_poses_by_map_correlation(const RealScanSet& set) {
  nlohmann::json per_scan = nlohmann::json::array();
  for (std::size_t i = 0; i < set.scans.size(); ++i) {
    const auto a = datasets::align_scan_to_map(set.scans[i], set.map, set.map_info, set.poses[i]);
    per_scan.push_back({{"refine_offset", pose_json(a.offset)},
                        {"zncc_at_pose", a.zncc_start},
                        {"zncc_refined", a.zncc}});
  }
  const auto chain = datasets::align_chain_to_map(set.scans, set.map, set.map_info, set.poses);
  return {{"per_scan", per_scan},
          {"whole_set_as_one_body",
           {{"refine_offset", pose_json(chain.offset)},
            {"mean_zncc_at_poses", chain.zncc_start},
            {"mean_zncc_refined", chain.zncc}}}};
}

std::vector<core::PolarScan> simulate_at_poses(const RealScanSet& set,
                                               const sim::RadarSimParams& params, uint64_t seed) {
  const sim::SimWorld world(set.map, set.map_info, set.world_route, params, seed);
  const sim::RadarSimulator simulator(world, set.sensor, params, seed);
  std::vector<core::PolarScan> scans;
  for (std::size_t i = 0; i < set.poses.size(); ++i)
    scans.push_back(simulator.render(static_cast<int>(i), set.poses[i], 0.25 * i, 0));
  return scans;
}

}  // namespace rall::tools
