// A sequence folder opened through its sequence.json.
#include "rall/datasets/sequence.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "rall/base/input_error.hpp"
#include "rall/datasets/mulran_global_pose.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/release_catalog.hpp"
#include "rall/datasets/robotcar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "rall/datasets/simulated_sequence.hpp"
#include "rall/datasets/sweep_instant.hpp"
#include "rall/sim/radar_simulator.hpp"
#include "rall/sim/sim_params.hpp"
#include "rall/sim/sim_world.hpp"

namespace rall::datasets {

namespace fs = std::filesystem;

struct Sequence::OnDemand {
  cv::Mat map;
  core::MapInfo info;
  sim::RadarSimParams params;
  std::unique_ptr<sim::SimWorld> world;
  std::unique_ptr<sim::RadarSimulator> simulator;
  std::vector<core::Pose2> route;
};

namespace {

fs::path resolve(const fs::path& dir, const std::string& file) {
  const fs::path p(file);
  return p.is_absolute() ? p : dir / p;
}

std::vector<std::pair<int64_t, fs::path>> list_numbered_pngs(const fs::path& folder,
                                                             bool allow_empty = false) {
  if (!fs::is_directory(folder))
    base::throw_input_error(folder.string(), 0, "missing radar folder");
  std::vector<std::pair<int64_t, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".png") continue;
    const std::string stem = entry.path().stem().string();
    int64_t stamp = 0;
    const auto [end, ec] = std::from_chars(stem.data(), stem.data() + stem.size(), stamp);
    if (ec != std::errc() || end != stem.data() + stem.size())
      base::throw_input_error(entry.path().string(), 0, "a radar file name must be a timestamp");
    files.emplace_back(stamp, entry.path());
  }
  if (files.empty() && !allow_empty)
    base::throw_input_error(folder.string(), 0, "no radar scans (.png) in the folder");
  std::sort(files.begin(), files.end());
  return files;
}

// The GT at `stamp` (a sweep's middle), linear between the neighbouring rows. A simulated
// sequence has one row per frame at exactly that instant (`exact`): a sequence written before
// the rows moved from the last azimuth to mid-sweep fails here instead of shifting by half a
// sweep.
core::Pose2 interpolate(const MulRanGlobalPoses& gt, int64_t stamp, const fs::path& file,
                        bool exact) {
  const auto it = std::lower_bound(gt.stamps_ns.begin(), gt.stamps_ns.end(), stamp);
  if (exact && (it == gt.stamps_ns.end() || *it != stamp))
    base::throw_input_error(file.string(), 0,
                            "a simulated sequence needs a GT row at each sweep's middle; none at " +
                                std::to_string(stamp) +
                                " ns (written by an older rall? simulate it again)");
  if (it == gt.stamps_ns.end() || (it == gt.stamps_ns.begin() && *it != stamp))
    base::throw_input_error(file.string(), 0,
                            "no GT around radar stamp " + std::to_string(stamp) + " ns (GT spans " +
                                std::to_string(gt.stamps_ns.front()) + ".." +
                                std::to_string(gt.stamps_ns.back()) + ")");
  const std::size_t k = static_cast<std::size_t>(it - gt.stamps_ns.begin());
  if (*it == stamp) return gt.poses[k];
  const core::Pose2& a = gt.poses[k - 1];
  const core::Pose2& b = gt.poses[k];
  const double f = static_cast<double>(stamp - gt.stamps_ns[k - 1]) /
                   static_cast<double>(gt.stamps_ns[k] - gt.stamps_ns[k - 1]);
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          core::wrap_angle(a.theta + f * core::wrap_angle(b.theta - a.theta))};
}

}  // namespace

Sequence::~Sequence() = default;
Sequence::Sequence(Sequence&&) noexcept = default;
Sequence& Sequence::operator=(Sequence&&) noexcept = default;

Sequence Sequence::open(const fs::path& dir) {
  Sequence s;
  s.dir_ = dir;
  s.description_ = read_sequence_json(dir / "sequence.json");
  const SequenceDescription& d = s.description_;
  const fs::path root = d.data_dir.empty() ? dir : resolve(dir, d.data_dir);
  const fs::path gt_path = resolve(root, d.gt_file);
  const std::size_t first = static_cast<std::size_t>(d.first_frame);
  const std::size_t n = static_cast<std::size_t>(d.num_frames);
  auto need = [&](std::size_t available, const fs::path& what) {
    if (available < first + n)
      base::throw_input_error(what.string(), 0,
                              "holds " + std::to_string(available) +
                                  " frames; sequence.json asks for " + std::to_string(first + n) +
                                  " (first_frame + num_frames)");
  };

  std::vector<std::pair<int64_t, fs::path>> radar;  // the file's stamp in the layout's unit, file
  SweepTiming timing;
  if (d.layout != SequenceLayout::kRelease) timing.azimuths = sensor_of(d).azimuths;
  const bool simulated = d.radar_source == RadarSource::kSimulated;
  if (d.layout == SequenceLayout::kRobotCar) {
    for (const auto& st : read_robotcar_timestamps(root / "radar.timestamps"))
      radar.emplace_back(st.stamp_us, root / "radar" / (std::to_string(st.stamp_us) + ".png"));
  } else if (d.layout == SequenceLayout::kMulRan) {
    radar = list_numbered_pngs(root / "sensor_data/radar/polar", simulated);
    // A simulated MulRan sequence written with --describe-only (or partly rendered) has its
    // sweeps' middles in global_pose.csv, one row per frame; missing files render on demand.
    if (simulated && radar.size() < first + n) {
      radar.clear();
      for (const int64_t mid : read_mulran_global_pose(gt_path, std::nullopt).stamps_ns) {
        const int64_t stamp = from_mid_sweep_ns(mid, SweepStamp::kLastAzimuth, timing);
        radar.emplace_back(stamp,
                           root / "sensor_data/radar/polar" / (std::to_string(stamp) + ".png"));
      }
    }
  }
  // Each frame's stamp is its sweep's middle (sweep_instant.hpp), whatever the files are named by.
  auto mid_sweep_ns = [&](std::size_t i) {
    return d.layout == SequenceLayout::kRobotCar
               ? to_mid_sweep_ns(radar[i].first * 1000, SweepStamp::kFirstAzimuth, timing)
               : to_mid_sweep_ns(radar[i].first, SweepStamp::kLastAzimuth, timing);
  };

  std::vector<core::Pose2> gt;
  switch (d.gt_format) {
    case GtFormat::kRall: {
      gt = read_pose2_file(gt_path);
      need(gt.size(), gt_path);
      gt = std::vector<core::Pose2>(gt.begin() + first, gt.begin() + first + n);
      for (core::Pose2& p : gt) p = core::compose(d.gt_to_map, p);
      break;
    }
    case GtFormat::kRobotCarRadarOdometry: {
      need(radar.size(), root / "radar.timestamps");
      std::vector<int64_t> stamps;
      for (std::size_t i = first; i < first + n; ++i) stamps.push_back(radar[i].first);
      const auto chain =
          integrate_robotcar_odometry(read_robotcar_radar_odometry(gt_path), stamps, d.gt_to_map);
      if (chain.poses.size() < n)
        base::throw_input_error(gt_path.string(), 0,
                                "joins only " + std::to_string(chain.poses.size()) + " of the " +
                                    std::to_string(n) + " scans into a trajectory");
      gt = chain.poses;
      break;
    }
    case GtFormat::kMulRanGlobalPose: {
      need(radar.size(), root / "sensor_data/radar/polar");
      std::optional<Eigen::Vector2d> origin;
      if (d.utm_origin_m) origin = Eigen::Vector2d((*d.utm_origin_m)[0], (*d.utm_origin_m)[1]);
      const MulRanGlobalPoses poses = read_mulran_global_pose(gt_path, origin);
      for (std::size_t i = first; i < first + n; ++i)
        gt.push_back(
            core::compose(d.gt_to_map, interpolate(poses, mid_sweep_ns(i), gt_path, simulated)));
      break;
    }
  }

  if (!radar.empty()) need(radar.size(), root);
  for (std::size_t k = 0; k < n; ++k) {
    SequenceFrame f;
    f.gt = gt[k];
    if (d.layout == SequenceLayout::kRelease) {
      f.stamp_ns = static_cast<int64_t>(k) * 250'000'000;  // the release has no stamps: 4 Hz
      if (!d.radar_dir.empty())
        f.radar_file = resolve(root, d.radar_dir) / (std::to_string(first + k + 1) + ".png");
    } else if (!radar.empty()) {
      f.stamp_ns = mid_sweep_ns(first + k);
      f.radar_file = radar[first + k].second;
    }
    s.frames_.push_back(f);
  }

  if (!d.odom_file.empty()) {
    const fs::path odom = resolve(root, d.odom_file);
    const std::vector<core::Pose2> steps = read_odometry_steps_file(odom);
    if (n > 0 && steps.size() < first + n - 1)
      base::throw_input_error(odom.string(), 0,
                              "holds " + std::to_string(steps.size()) + " steps; " +
                                  std::to_string(first + n - 1) + " needed");
    if (n > 0) s.odometry_.assign(steps.begin() + first, steps.begin() + first + n - 1);
  }
  return s;
}

SequenceDescription describe_real_sequence(const fs::path& data_dir, SequenceLayout layout,
                                           const std::string& map_json, const std::string& name) {
  SequenceDescription d;
  d.name = name;
  d.layout = layout;
  d.map = map_json;
  d.data_dir = fs::absolute(data_dir).lexically_normal().string();
  d.radar_source = RadarSource::kReal;
  if (layout == SequenceLayout::kRobotCar) {
    d.sensor = "cts350x";
    d.range_res_m = core::cts350x().range_res_m;
    d.gt_file = "gt/radar_odometry.csv";
    d.gt_format = GtFormat::kRobotCarRadarOdometry;
    d.num_frames = static_cast<int>(read_robotcar_timestamps(data_dir / "radar.timestamps").size());
  } else if (layout == SequenceLayout::kMulRan) {
    d.sensor = "cir204h";
    d.range_res_m = core::cir204h().range_res_m;
    d.gt_file = "global_pose.csv";
    d.gt_format = GtFormat::kMulRanGlobalPose;
    d.num_frames =
        static_cast<int>(list_numbered_pngs(data_dir / "sensor_data/radar/polar").size());
  } else {
    throw std::invalid_argument("describe_real_sequence: layout must be robotcar or mulran, got " +
                                name_of(layout));
  }
  if (!fs::exists(data_dir / d.gt_file))
    base::throw_input_error((data_dir / d.gt_file).string(), 0, "missing GT of the layout");
  return d;
}

std::vector<core::Pose2> Sequence::gt_poses() const {
  std::vector<core::Pose2> poses;
  for (const SequenceFrame& f : frames_) poses.push_back(f.gt);
  return poses;
}

fs::path Sequence::map_json() const {
  return resolve(dir_, description_.map);
}

core::PolarScan Sequence::scan(std::size_t i) const {
  const SequenceFrame& f = frames_.at(i);
  const core::RadarSensor sensor = sensor_of(description_);
  if (description_.layout == SequenceLayout::kRelease)
    throw std::invalid_argument("frame " + std::to_string(i) +
                                ": the release layout holds pre-rendered cartesian images, no "
                                "polar scans (use Sequence::cartesian)");
  if (!f.radar_file.empty() && fs::exists(f.radar_file)) {
    if (description_.layout == SequenceLayout::kRobotCar)
      return read_robotcar_scan(f.radar_file, sensor);
    return read_mulran_polar_png(f.radar_file, sensor);
  }
  if (description_.radar_source != RadarSource::kSimulated)
    base::throw_input_error(f.radar_file.empty() ? dir_.string() : f.radar_file.string(), 0,
                            "missing radar scan of frame " + std::to_string(i));
  return render_on_demand(i, nullptr);
}

void Sequence::prepare_on_demand() const {
  if (on_demand_) return;
  const core::RadarSensor sensor = sensor_of(description_);
  auto od = std::make_unique<OnDemand>();
  od->info = core::read_map_json(map_json());
  od->map = core::load_map_image(od->info);
  od->params = sim::sim_params_as_written(*description_.sim_params,
                                          (dir_ / "sequence.json").string() + " sim_params");
  od->route = read_pose2_file(resolve(dir_, description_.sim_route));
  const cv::Mat vegetation = load_vegetation_mask(
      description_.sim_vegetation.empty() ? fs::path() : resolve(dir_, description_.sim_vegetation),
      od->map);
  od->world = std::make_unique<sim::SimWorld>(od->map, od->info, od->route, od->params,
                                              *description_.sim_seed, vegetation);
  od->simulator =
      std::make_unique<sim::RadarSimulator>(*od->world, sensor, od->params, *description_.sim_seed);
  on_demand_ = std::move(od);
}

core::PolarScan Sequence::render_on_demand(std::size_t i, const sim::RadarSimParams* params) const {
  prepare_on_demand();
  const int route_frame =
      description_.sim_route_first + description_.first_frame + static_cast<int>(i);
  if (route_frame >= static_cast<int>(on_demand_->route.size()))
    base::throw_input_error(resolve(dir_, description_.sim_route).string(), 0,
                            "has no pose for frame " + std::to_string(route_frame));
  // The route's own pose, not the GT read back from text: the same bytes as when written.
  const core::Pose2& pose = on_demand_->route[route_frame];
  if (!params)
    return render_as_written(*on_demand_->simulator, route_frame, pose,
                             on_demand_->params.frame_period_s, description_.layout);
  const sim::RadarSimulator other(*on_demand_->world, sensor_of(description_), *params,
                                  *description_.sim_seed);
  return render_as_written(other, route_frame, pose, on_demand_->params.frame_period_s,
                           description_.layout);
}

const sim::RadarSimParams& Sequence::sim_params() const {
  if (!is_simulated())
    throw std::invalid_argument(dir_.string() + ": not a simulated sequence (no sim_params)");
  prepare_on_demand();
  return on_demand_->params;
}

core::PolarScan Sequence::scan_rendered_with(std::size_t i,
                                             const sim::RadarSimParams& params) const {
  frames_.at(i);
  if (!is_simulated())
    throw std::invalid_argument(dir_.string() +
                                ": only a simulated sequence renders with other parameters");
  return render_on_demand(i, &params);
}

cv::Mat Sequence::cartesian(std::size_t i, const CartesianGrid& grid) const {
  if (description_.layout != SequenceLayout::kRelease) return polar_to_cartesian(scan(i), grid);
  const SequenceFrame& f = frames_.at(i);
  if (f.radar_file.empty())
    base::throw_input_error((dir_ / "sequence.json").string(), 0,
                            "the release layout needs radar_dir for its radar images");
  const cv::Mat image = read_png(f.radar_file);
  if (image.type() != CV_8UC1 || image.rows != grid.size_px || image.cols != grid.size_px)
    base::throw_input_error(f.radar_file.string(), 0,
                            "expected an 8-bit gray " + std::to_string(grid.size_px) + " x " +
                                std::to_string(grid.size_px) + " cartesian radar image, got " +
                                std::to_string(image.rows) + " x " + std::to_string(image.cols) +
                                " with " + std::to_string(image.channels()) + " channel(s)");
  return image;
}

SequenceDescription describe_release_sequence(const fs::path& release_root,
                                              const std::string& paper_name,
                                              const std::string& map_json,
                                              const std::string& radar_dir) {
  const auto seq = find_release_sequence(paper_name);
  if (!seq) throw std::invalid_argument("unknown release sequence '" + paper_name + "'");
  check_release_folder(release_root, {*seq});
  SequenceDescription d;
  d.name = seq->name;
  d.layout = SequenceLayout::kRelease;
  const bool robotcar = seq->group == "RobotCar";
  d.sensor = robotcar ? "cts350x" : "cir204h";
  d.range_res_m = robotcar ? core::cts350x().range_res_m : core::cir204h().range_res_m;
  d.map = map_json;
  d.data_dir = fs::absolute(release_root).lexically_normal().string();
  d.gt_file = seq->gt;
  d.gt_format = GtFormat::kRall;
  d.odom_file = seq->odom;
  d.odom_format = OdomFormat::kRallRel;
  d.radar_dir = radar_dir;
  // GT and odometry differ by a line or two: the common prefix (datasets/README.md).
  const std::size_t gt = read_pose2_file(release_root / seq->gt).size();
  const std::size_t odom = read_odometry_steps_file(release_root / seq->odom).size();
  d.num_frames = static_cast<int>(std::min(gt, odom + 1));
  return d;
}

double Sequence::length_m() const {
  double s = 0.0;
  for (std::size_t i = 1; i < frames_.size(); ++i)
    s += std::hypot(frames_[i].gt.x - frames_[i - 1].gt.x, frames_[i].gt.y - frames_[i - 1].gt.y);
  return s;
}

double Sequence::duration_s() const {
  if (frames_.size() < 2) return 0.0;
  return static_cast<double>(frames_.back().stamp_ns - frames_.front().stamp_ns) * 1e-9;
}

}  // namespace rall::datasets
