#include "world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "rall/metrics/kitti_drift.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/sim/world_generator.hpp"

namespace rall::tools {

namespace {

metrics::Trajectory trajectory_of(const std::vector<core::Pose2>& poses) {
  metrics::Trajectory t;
  for (const core::Pose2& p : poses)
    t.poses.push_back(metrics::pose_from_xytheta(p.x, p.y, p.theta));
  return t;
}

// The odometry's drift: KITTI figures and where dead reckoning ends against the last GT pose.
std::string drift_summary(const sim::GeneratedWorld& w) {
  const metrics::Trajectory gt = trajectory_of(w.gt);
  std::vector<metrics::OdometryStep> steps;
  for (const core::Pose2& s : w.odometry) steps.push_back({s.x, s.y, s.theta});
  const metrics::Trajectory est = metrics::integrate_odometry(gt.poses.front(), steps);
  const metrics::KittiResult kitti = metrics::compute_kitti_drift(gt, est);
  const double end_m = (est.poses.back().translation() - gt.poses.back().translation()).norm();
  std::ostringstream s;
  s << std::fixed << std::setprecision(2);
  if (kitti.segments > 0)
    s << "KITTI drift " << kitti.trans_pct << " % and " << kitti.rot_deg_per_100m
      << " deg/100 m over " << kitti.segments << " segments, ";
  else
    s << "no KITTI segment (path under 100 m), ";
  s << "dead reckoning " << end_m << " m off at the last frame";
  return s.str();
}

}  // namespace

int run_world(const WorldArgs& args) {
  sim::WorldParams params =
      args.params.empty() ? sim::WorldParams{} : sim::load_world_params(args.params);
  if (args.seed) params.seed = *args.seed;
  if (args.frames) params.frames = *args.frames;

  const auto start = std::chrono::steady_clock::now();
  const sim::GeneratedWorld world = sim::generate_world(params);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  sim::write_generated_world(world, params, args.out);

  const auto [vmin, vmax] =
      std::minmax_element(world.speed_m_per_s.begin(), world.speed_m_per_s.end());
  std::cout << std::fixed << std::setprecision(1) << "rall world: seed " << params.seed << ", a "
            << world.world_size_m << " m city (map " << world.map.cols << " x " << world.map.rows
            << " px at " << std::defaultfloat << std::setprecision(6) << world.info.res_m
            << std::fixed << std::setprecision(1) << " m/px, "
            << 100.0 * cv::countNonZero(world.map) / static_cast<double>(world.map.total())
            << " % occupied), " << params.laps << " lap(s) of a " << world.loop_length_m
            << " m loop in " << world.gt.size() << " frames at " << params.rate_hz << " Hz ("
            << *vmin << "-" << *vmax << " m/s); odometry with " << 100.0 * params.odom_scale_error
            << " % scale error and " << params.odom_yaw_bias_deg_per_m * 100.0
            << " deg/100 m yaw bias: " << drift_summary(world) << ". Generated in " << seconds
            << " s; wrote " << args.out
            << " (map.png, map.json, gt.txt, odom.txt, stamps.txt, world.json, vegetation.png, "
               "parked_cars.png)\n";
  return 0;
}

}  // namespace rall::tools
