// generate_world: lay out the city, plan and drive the loop, render the map, add odometry drift;
// write_generated_world: the world folder.
#include "rall/sim/world_generator.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "rall/base/atomic_write.hpp"
#include "rall/core/png_write.hpp"
#include "world_drive.hpp"
#include "world_random.hpp"
#include "world_render.hpp"
#include "world_route.hpp"

namespace rall::sim {

namespace {

constexpr double kContextM = 120.0;   // city kept round the loop (loop blocks' centres inside)
constexpr double kMapMarginM = 20.0;  // empty map round the city
constexpr double kClearanceM = 1.5;   // no occupied cell this close to any GT pose

double deg2rad(double deg) {
  return deg * M_PI / 180.0;
}

double context_margin(double size_m) {
  return std::min(kContextM, 0.25 * size_m);
}

// A city with room for a loop of target_m: enough whole blocks inside the context margin.
double auto_size(const WorldParams& p, double target_m) {
  const double pitch = 0.5 * (p.block_size_min_m + p.block_size_max_m) + p.street_width_m;
  const double blocks = std::max(2.0, std::ceil(std::sqrt(1.2 * target_m / pitch)));
  return (blocks + 1.0) * pitch + 2.0 * kContextM;
}

std::vector<core::Pose2> noisy_odometry(const WorldParams& p, const std::vector<core::Pose2>& gt) {
  world::Rng rng(p.seed, world::Stream::kOdometry);
  const double bias = deg2rad(p.odom_yaw_bias_deg_per_m);
  const double sigma_theta = deg2rad(p.odom_sigma_theta_deg);
  std::vector<core::Pose2> steps;
  for (std::size_t i = 0; i + 1 < gt.size(); ++i) {
    const core::Pose2 step = core::between(gt[i], gt[i + 1]);
    const double nx = rng.normal(), ny = rng.normal(), nt = rng.normal();
    const double length = std::hypot(step.x, step.y);
    steps.push_back({(1.0 + p.odom_scale_error) * step.x + p.odom_sigma_x_m * nx,
                     (1.0 + p.odom_scale_error) * step.y + p.odom_sigma_y_m * ny,
                     core::wrap_angle(step.theta + bias * length + sigma_theta * nt)});
  }
  return steps;
}

// The guarantee the drive is built to keep: free space all round every GT pose.
void check_clearance(const GeneratedWorld& w) {
  const int r = static_cast<int>(std::ceil(kClearanceM / w.info.res_m));
  for (std::size_t k = 0; k < w.gt.size(); ++k) {
    const Eigen::Vector2i c = core::world_to_cell(w.info, w.gt[k].x, w.gt[k].y);
    for (int dr = -r; dr <= r; ++dr) {
      for (int dc = -r; dc <= r; ++dc) {
        const Eigen::Vector2d q = core::cell_to_world(w.info, c.x() + dc, c.y() + dr);
        if (std::hypot(q.x() - w.gt[k].x, q.y() - w.gt[k].y) > kClearanceM) continue;
        const Eigen::Vector2i cell(c.x() + dc, c.y() + dr);
        if (core::cell_in_map(w.info, cell) && w.map.at<unsigned char>(cell.y(), cell.x()))
          throw std::runtime_error("world: frame " + std::to_string(k) + " passes within " +
                                   std::to_string(kClearanceM) +
                                   " m of an occupied cell (a generator bug)");
      }
    }
  }
}

}  // namespace

GeneratedWorld generate_world(const WorldParams& p) {
  validate(p);
  const double lap_s = p.frames / p.rate_hz / p.laps;
  double target_m = lap_s * world::typical_speed_m_per_s(p);
  double size_m = p.world_size_m > 0.0 ? p.world_size_m : auto_size(p, target_m);

  // Re-plan a loop that is too long for the frames shorter; one that is too short longer, in a
  // larger city when the size is automatic.
  world::CityLayout city;
  std::optional<world::LoopPath> path;
  for (int attempt = 0; attempt < 8; ++attempt) {
    city = world::make_city_streets(p, size_m);
    path.emplace(world::plan_loop(p, city, target_m, context_margin(size_m)));
    const world::LapTimes range = world::lap_time_range(p, *path);
    if (lap_s < range.fastest_s) {
      target_m *= 0.85;
    } else if (lap_s > range.slowest_s) {
      target_m *= 1.15;
      if (p.world_size_m == 0.0) size_m = std::max(size_m, auto_size(p, target_m));
    } else {
      break;
    }
  }
  const world::Drive drive = world::drive_loop(p, *path);
  world::add_buildings(p, city);
  world::add_clutter(p, city);

  GeneratedWorld w;
  w.world_size_m = size_m;
  w.loop_length_m = path->length();
  world::CityFrame frame;
  frame.origin = path->at(0.0).position;
  frame.phi_rad = deg2rad(p.grid_rotation_deg);
  w.info = world::map_info_for(frame, size_m, p.res_m_per_px, kMapMarginM);
  world::Layers layers = world::render_city(city, frame, w.info, p);
  w.map = layers.map;
  w.vegetation = layers.vegetation;
  w.parked_cars = layers.parked_cars;

  for (std::size_t k = 0; k < drive.poses.size(); ++k) {
    const Eigen::Vector2d pos = frame.to_world(drive.poses[k].position);
    w.gt.push_back(
        {pos.x(), pos.y(), core::wrap_angle(drive.poses[k].heading_rad + frame.phi_rad)});
    w.stamps_s.push_back(static_cast<double>(k) / p.rate_hz);
  }
  w.speed_m_per_s = drive.speed_m_per_s;
  w.odometry = noisy_odometry(p, w.gt);
  for (const world::Rect& r : city.buildings) {
    std::vector<Eigen::Vector2d> corners;
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(r.u0, r.v0), Eigen::Vector2d(r.u1, r.v0),
                                     Eigen::Vector2d(r.u1, r.v1), Eigen::Vector2d(r.u0, r.v1)})
      corners.push_back(frame.to_world(c));
    w.buildings.push_back(corners);
  }
  check_clearance(w);
  return w;
}

namespace {

std::string numbers(const std::vector<std::vector<double>>& rows) {
  std::string out;
  char buffer[32];
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < row.size(); ++k) {
      const int n = std::snprintf(buffer, sizeof buffer, "%.15g", row[k]);
      if (k) out.push_back(' ');
      out.append(buffer, static_cast<std::size_t>(n));
    }
    out.push_back('\n');
  }
  return out;
}

}  // namespace

void write_generated_world(const GeneratedWorld& w, const WorldParams& params,
                           const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  core::write_png_atomically(dir / "map.png", w.map);
  core::write_png_atomically(dir / "vegetation.png", w.vegetation);
  core::write_png_atomically(dir / "parked_cars.png", w.parked_cars);
  core::MapInfo info = w.info;
  info.image = dir / "map.png";
  core::write_map_json(dir / "map.json", info);
  std::vector<std::vector<double>> gt, odom, stamps;
  for (const core::Pose2& q : w.gt) gt.push_back({q.x, q.y, q.theta});
  for (const core::Pose2& q : w.odometry) odom.push_back({q.x, q.y, q.theta});
  for (double t : w.stamps_s) stamps.push_back({t});
  base::write_text_atomically(dir / "gt.txt", numbers(gt));
  base::write_text_atomically(dir / "odom.txt", numbers(odom));
  base::write_text_atomically(dir / "stamps.txt", numbers(stamps));
  base::write_text_atomically(dir / "world.json", to_json(params).dump(2) + "\n");
}

}  // namespace rall::sim
