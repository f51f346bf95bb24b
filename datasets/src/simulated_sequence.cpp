#include "rall/datasets/simulated_sequence.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/map_info.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "rall/datasets/sequence.hpp"
#include "rall/datasets/sweep_instant.hpp"
#include "rall/sim/sim_world.hpp"

namespace rall::datasets {

namespace fs = std::filesystem;

namespace {

int64_t first_azimuth_ns(int route_frame, double period_s) {
  return kSimEpochNs + static_cast<int64_t>(std::llround(route_frame * period_s * 1e6)) * 1000;
}

SweepTiming sweep_timing(int azimuths) {
  SweepTiming timing;
  timing.azimuths = azimuths;
  return timing;
}

int64_t mid_sweep_ns(int64_t first_ns, int azimuths) {
  return to_mid_sweep_ns(first_ns, SweepStamp::kFirstAzimuth, sweep_timing(azimuths));
}

int64_t last_azimuth_ns(int64_t first_ns, int azimuths) {
  return from_mid_sweep_ns(mid_sweep_ns(first_ns, azimuths), SweepStamp::kLastAzimuth,
                           sweep_timing(azimuths));
}

fs::path scan_path(const fs::path& dir, SequenceLayout layout, int64_t first_ns, int azimuths) {
  if (layout == SequenceLayout::kRobotCar)
    return dir / "radar" / (std::to_string(first_ns / 1000) + ".png");
  return dir / "sensor_data/radar/polar" /
         (std::to_string(last_azimuth_ns(first_ns, azimuths)) + ".png");
}

std::string format(const char* fmt, double a, double b, double c) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

void write_robotcar_side_files(const SimulationRequest& r, const fs::path& dir) {
  std::string stamps,
      csv =
          "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw,source_radar_timestamp,"
          "destination_radar_timestamp\n";
  // The first two columns are the sweeps' middles, as in the dataset.
  const int64_t half_us =
      mid_sweep_offset_ns(SweepStamp::kFirstAzimuth, sweep_timing(r.sensor.azimuths)) / 1000;
  for (int f = r.first; f < r.end; ++f) {
    const int64_t us = first_azimuth_ns(f, r.params.frame_period_s) / 1000;
    stamps += std::to_string(us) + " 1\n";
    if (f == r.first) continue;
    const int64_t prev_us = first_azimuth_ns(f - 1, r.params.frame_period_s) / 1000;
    // The later scan's pose in the earlier scan's frame, in the dataset's y-right frame.
    const core::Pose2 step = core::between(r.route[f - 1], r.route[f]);
    csv += std::to_string(us + half_us) + "," + std::to_string(prev_us + half_us) + "," +
           format("%.9g,%.9g,0,0,0,%.9g,", step.x, -step.y, -step.theta) + std::to_string(us) +
           "," + std::to_string(prev_us) + "\n";
  }
  fs::create_directories(dir / "gt");
  base::write_text_atomically(dir / "radar.timestamps", stamps);
  base::write_text_atomically(dir / "gt/radar_odometry.csv", csv);
}

void write_mulran_side_files(const SimulationRequest& r, const fs::path& dir) {
  std::string csv;
  char buf[320];
  for (int f = r.first; f < r.end; ++f) {
    const core::Pose2& p = r.route[f];
    // The row stands at the sweep's middle, the instant a sequence interpolates its GT at; the
    // simulated sweep is seen from one pose, so any instant of it would be as true.
    const int64_t stamp =
        mid_sweep_ns(first_azimuth_ns(f, r.params.frame_period_s), r.sensor.azimuths);
    const double c = std::cos(p.theta), s = std::sin(p.theta);
    std::snprintf(buf, sizeof buf, ",%.9f,%.9f,0,%.6f,%.9f,%.9f,0,%.6f,0,0,1,0\n", c, -s,
                  p.x + kSimUtmEasting, s, c, p.y + kSimUtmNorthing);
    csv += std::to_string(stamp) + buf;
  }
  base::write_text_atomically(dir / "global_pose.csv", csv);
}

SequenceDescription describe(const SimulationRequest& r) {
  SequenceDescription d;
  d.name = r.name;
  d.layout = r.layout;
  d.sensor = r.sensor.name;
  d.range_res_m = r.sensor.range_res_m;
  d.azimuth_ccw = r.sensor.azimuth_ccw;
  d.map = fs::absolute(r.map_json).lexically_normal().string();
  d.first_frame = 0;
  d.num_frames = r.end - r.first;
  d.radar_source = RadarSource::kSimulated;
  d.sim_seed = r.seed;
  d.sim_params = to_json(r.params);
  d.sim_route = "route.txt";
  if (!r.vegetation_png.empty())
    d.sim_vegetation = fs::absolute(r.vegetation_png).lexically_normal().string();
  d.sim_route_first = r.first;
  if (r.layout == SequenceLayout::kRobotCar) {
    d.gt_file = "gt/radar_odometry.csv";
    d.gt_format = GtFormat::kRobotCarRadarOdometry;
    d.gt_to_map = r.route[r.first];
  } else {
    d.gt_file = "global_pose.csv";
    d.gt_format = GtFormat::kMulRanGlobalPose;
    d.utm_origin_m = std::array<double, 2>{kSimUtmEasting, kSimUtmNorthing};
  }
  if (!r.odometry.empty()) {
    d.odom_file = "odom.txt";
    d.odom_format = OdomFormat::kRallRel;
  }
  return d;
}

}  // namespace

cv::Mat load_vegetation_mask(const fs::path& png, const cv::Mat& map) {
  if (png.empty()) return {};
  const cv::Mat mask = read_png(png);
  if (mask.type() != CV_8UC1 || mask.size() != map.size())
    base::throw_input_error(png.string(), 0,
                            "expected an 8-bit gray vegetation mask of the map's size " +
                                std::to_string(map.cols) + " x " + std::to_string(map.rows) +
                                ", got " + std::to_string(mask.cols) + " x " +
                                std::to_string(mask.rows));
  return mask;
}

core::PolarScan render_as_written(const sim::RadarSimulator& simulator, int route_frame,
                                  const core::Pose2& pose, double period_s, SequenceLayout layout) {
  const core::RadarSensor& sensor = simulator.sensor();
  const int64_t first_ns = first_azimuth_ns(route_frame, period_s);
  core::PolarScan scan = simulator.render(route_frame, pose, route_frame * period_s, first_ns);
  if (layout == SequenceLayout::kMulRan) {
    scan.stamp_ns = last_azimuth_ns(first_ns, sensor.azimuths);
    scan.azimuth_stamps_ns.clear();
    scan.valid.clear();
    for (int a = 0; a < scan.azimuth_count(); ++a)
      scan.azimuths_rad[a] = 2.0 * M_PI * a / scan.azimuth_count();
  }
  return scan;
}

SimulationSummary write_simulated_sequence(const SimulationRequest& r, const fs::path& dir) {
  if (r.layout != SequenceLayout::kRobotCar && r.layout != SequenceLayout::kMulRan)
    throw std::invalid_argument("cannot simulate the " + name_of(r.layout) +
                                " layout (expected robotcar or mulran)");
  if (r.first < 0 || r.end <= r.first || r.end > static_cast<int>(r.route.size()))
    throw std::invalid_argument("frames " + std::to_string(r.first) + ":" + std::to_string(r.end) +
                                " are not a non-empty span of the route's " +
                                std::to_string(r.route.size()) + " poses");
  if (!r.odometry.empty() && static_cast<int>(r.odometry.size()) < r.end - 1)
    throw std::invalid_argument("the odometry has " + std::to_string(r.odometry.size()) +
                                " steps; frames up to " + std::to_string(r.end) + " need " +
                                std::to_string(r.end - 1));
  fs::create_directories(
      dir / (r.layout == SequenceLayout::kRobotCar ? "radar" : "sensor_data/radar/polar"));

  core::MapInfo info = core::read_map_json(r.map_json);
  const cv::Mat map = core::load_map_image(info);
  const cv::Mat vegetation = load_vegetation_mask(r.vegetation_png, map);
  const sim::SimWorld world(map, info, r.route, r.params, r.seed, vegetation);
  const sim::RadarSimulator simulator(world, r.sensor, r.params, r.seed);

  SimulationSummary summary;
  summary.dir = dir;
  summary.route_cleared_cells = world.edits().route_cleared_cells;
  std::atomic<int> next{r.first}, done{0}, rendered{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (int f = next++; f < r.end; f = next++) {
      const fs::path path =
          scan_path(dir, r.layout, first_azimuth_ns(f, r.params.frame_period_s), r.sensor.azimuths);
      if (!fs::exists(path)) {
        const core::PolarScan scan =
            render_as_written(simulator, f, r.route[f], r.params.frame_period_s, r.layout);
        if (r.layout == SequenceLayout::kRobotCar)
          write_robotcar_scan(path, scan, r.sensor.encoder_size);
        else
          write_mulran_polar_png(path, scan);
        ++rendered;
      }
      const int d = ++done;
      if (r.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        r.progress(d, r.end - r.first);
      }
    }
  };
  std::vector<std::thread> pool;
  if (r.render_frames)
    for (int t = 0; t < std::max(1, r.threads); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  summary.rendered = rendered;
  summary.kept = r.render_frames ? (r.end - r.first) - rendered : 0;

  write_pose2_file(dir / "route.txt", r.route);
  if (!r.odometry.empty())
    write_odometry_steps_file(
        dir / "odom.txt",
        std::vector<core::Pose2>(r.odometry.begin() + r.first, r.odometry.begin() + r.end - 1));
  if (r.layout == SequenceLayout::kRobotCar)
    write_robotcar_side_files(r, dir);
  else
    write_mulran_side_files(r, dir);
  write_sequence_json(dir / "sequence.json", describe(r));
  return summary;
}

}  // namespace rall::datasets
