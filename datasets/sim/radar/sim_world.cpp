#include "rall/sim/sim_world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "rall/base/random.hpp"
#include "rall/sim/route_corridor.hpp"

namespace rall::sim {

namespace {

constexpr uint64_t kWorldStream = 1;
constexpr uint64_t kTrafficStream = 2;
constexpr uint64_t kFacetStream = 3;
constexpr double kRoadClearanceM = 3.5;  // added things keep this far from the route
constexpr double kEditSpacingM = 10.0;   // edits are drawn per 10 m of route

cv::Point2f to_pixel(const core::MapInfo& info, double x, double y) {
  const Eigen::Vector2d p = core::world_to_pixel(info, x, y);
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}

}  // namespace

Route::Route(const std::vector<core::Pose2>& poses) : poses_(poses) {
  cumulative_.reserve(poses.size());
  double s = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) s += std::hypot(poses[i].x - poses[i - 1].x, poses[i].y - poses[i - 1].y);
    cumulative_.push_back(s);
  }
}

core::Pose2 Route::at(double s_m) const {
  if (poses_.size() == 1) return poses_.front();
  s_m = std::clamp(s_m, 0.0, length_m());
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s_m);
  const std::size_t i = std::min<std::size_t>(
      poses_.size() - 2,
      static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - cumulative_.begin()) - 1)));
  const double span = cumulative_[i + 1] - cumulative_[i];
  const double f = span > 0.0 ? (s_m - cumulative_[i]) / span : 0.0;
  const core::Pose2& a = poses_[i];
  const core::Pose2& b = poses_[i + 1];
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          core::wrap_angle(a.theta + f * core::wrap_angle(b.theta - a.theta))};
}

double Route::distance_to(double x, double y) const {
  double best = INFINITY;
  for (const core::Pose2& p : poses_) best = std::min(best, std::hypot(p.x - x, p.y - y));
  return best;
}

SimWorld::SimWorld(const cv::Mat& map, const core::MapInfo& info,
                   const std::vector<core::Pose2>& route, const RadarSimParams& params,
                   uint64_t seed, const cv::Mat& vegetation)
    : info_(info),
      route_(route),
      car_length_m_(params.car_length_m),
      car_width_m_(params.car_width_m),
      lane_offset_m_(params.lane_offset_m) {
  if (map.empty() || map.type() != CV_8UC1)
    throw std::invalid_argument("SimWorld: the map must be a non-empty 8-bit single-channel image");
  if (!vegetation.empty() && (vegetation.size() != map.size() || vegetation.type() != CV_8UC1))
    throw std::invalid_argument("SimWorld: the vegetation mask must be 8-bit and the map's size");
  if (route.empty()) throw std::invalid_argument("SimWorld: empty route");
  info_.width_px = map.cols;
  info_.height_px = map.rows;
  materials_ = cv::Mat(map.size(), CV_8UC1, cv::Scalar(kFree));
  materials_.setTo(kStructure, map > 0);
  if (!vegetation.empty()) materials_.setTo(kVegetation, (map > 0) & (vegetation > 0));
  clear_route_corridor(params.route_clearance_m);
  edit_world(params, seed);
  facet_seed_ = base::stream_seed(seed, kFacetStream, 0);

  base::Random rng(base::stream_seed(seed, kTrafficStream, 0));
  const int cars = rng.poisson(params.traffic_per_km * route_.length_m() / 1000.0);
  for (int i = 0; i < cars; ++i) {
    Traffic t;
    t.s0_m = rng.uniform(0.0, route_.length_m());
    t.speed_mps = rng.uniform(params.car_speed_min_mps, params.car_speed_max_mps);
    t.direction = rng.uniform() < 0.5 ? 1.0 : -1.0;
    traffic_.push_back(t);
  }
  edits_.moving_cars = cars;
}

// Before the edits, which keep their own distance from the route and whose random stream does
// not depend on the materials.
void SimWorld::clear_route_corridor(double clearance_m) {
  visit_cells_near_route(materials_, info_, route_.poses(), clearance_m,
                         [this](uint8_t& cell, double) {
                           if (cell == kFree) return;
                           cell = kFree;
                           ++edits_.route_cleared_cells;
                         });
}

void SimWorld::edit_world(const RadarSimParams& p, uint64_t seed) {
  base::Random rng(base::stream_seed(seed, kWorldStream, 0));
  const double per_step = kEditSpacingM / 1000.0;
  const double px_per_m = 1.0 / info_.res_m;
  for (double s = 0.0; s <= route_.length_m(); s += kEditSpacingM) {
    const core::Pose2 at = route_.at(s);
    auto place = [&](double clearance_m, double* x, double* y) {
      const double lateral = rng.uniform(-p.edit_corridor_m, p.edit_corridor_m);
      const double along = rng.uniform(-0.5, 0.5) * kEditSpacingM;
      *x = at.x + along * std::cos(at.theta) - lateral * std::sin(at.theta);
      *y = at.y + along * std::sin(at.theta) + lateral * std::cos(at.theta);
      return clearance_m <= 0.0 || route_.distance_to(*x, *y) > clearance_m;
    };
    double x = 0.0, y = 0.0;
    for (int k = rng.poisson(p.removed_structures_per_km * per_step); k > 0; --k) {
      const double radius = rng.uniform(p.removed_radius_min_m, p.removed_radius_max_m);
      place(0.0, &x, &y);
      cv::circle(materials_, to_pixel(info_, x, y), static_cast<int>(radius * px_per_m),
                 cv::Scalar(kFree), cv::FILLED);
      ++edits_.removed;
    }
    for (int k = rng.poisson(p.added_structures_per_km * per_step); k > 0; --k) {
      const double length = rng.uniform(p.added_size_min_m, p.added_size_max_m);
      const double width = rng.uniform(p.added_size_min_m, p.added_size_max_m);
      const double heading = rng.uniform(0.0, M_PI);
      if (!place(0.5 * std::hypot(length, width) + kRoadClearanceM, &x, &y)) continue;
      const cv::RotatedRect box(to_pixel(info_, x, y),
                                cv::Size2f(length * px_per_m, width * px_per_m),
                                static_cast<float>(-heading * 180.0 / M_PI));
      cv::Point2f corners[4];
      box.points(corners);
      std::vector<cv::Point> polygon(corners, corners + 4);
      cv::polylines(materials_, polygon, true, cv::Scalar(kStructure), 1);
      ++edits_.added;
    }
    for (int k = rng.poisson(p.vegetation_clumps_per_km * per_step); k > 0; --k) {
      const double radius = rng.uniform(p.vegetation_radius_min_m, p.vegetation_radius_max_m);
      if (!place(radius + kRoadClearanceM, &x, &y)) continue;
      const cv::Point2f c = to_pixel(info_, x, y);
      const int r = static_cast<int>(radius * px_per_m);
      for (int dr = -r; dr <= r; ++dr)
        for (int dc = -r; dc <= r; ++dc) {
          const int row = static_cast<int>(c.y) + dr, col = static_cast<int>(c.x) + dc;
          const bool inside = dr * dr + dc * dc <= r * r && row >= 0 && col >= 0 &&
                              row < materials_.rows && col < materials_.cols;
          // Draw the fill for every cell so the stream does not depend on the map's edges.
          const bool filled = rng.uniform() < p.vegetation_fill;
          if (inside && filled && materials_.at<uint8_t>(row, col) == kFree)
            materials_.at<uint8_t>(row, col) = kVegetation;
        }
      ++edits_.vegetation_clumps;
    }
  }
}

double SimWorld::facet_normal_draw(int col, int row) const {
  uint64_t state = facet_seed_ ^ (static_cast<uint64_t>(static_cast<uint32_t>(row)) << 32 |
                                  static_cast<uint32_t>(col));
  const double u1 = (static_cast<double>(base::splitmix64(state) >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(base::splitmix64(state) >> 11) * 0x1.0p-53;
  return base::box_muller(u1, u2).first;
}

bool SimWorld::surface_normal(int col, int row, double* angle_rad) const {
  // Sobel-like weights over 5 x 5: the direction in which structure thins out is the normal.
  double gc = 0.0, gr = 0.0;
  for (int dr = -2; dr <= 2; ++dr)
    for (int dc = -2; dc <= 2; ++dc) {
      const int r = row + dr, c = col + dc;
      if (r < 0 || c < 0 || r >= materials_.rows || c >= materials_.cols) continue;
      if (materials_.at<uint8_t>(r, c) != kStructure) continue;
      gc += dc;
      gr += dr;
    }
  if (gc * gc + gr * gr < 1.0) return false;
  // Columns grow towards world -y and rows towards world -x; the normal points away from the
  // structure's mass.
  *angle_rad = std::atan2(gc, gr);
  return true;
}

std::vector<CarBox> SimWorld::cars_at(double t_s, double x, double y, double radius_m) const {
  std::vector<CarBox> cars;
  const double length = route_.length_m();
  if (length <= 0.0) return cars;
  for (const Traffic& t : traffic_) {
    double s = std::fmod(t.s0_m + t.direction * t.speed_mps * t_s, length);
    if (s < 0.0) s += length;
    const core::Pose2 at = route_.at(s);
    // Oncoming cars keep to one side of the route, cars going its way to the other.
    const double lateral = t.direction * lane_offset_m_;
    CarBox car;
    car.x = at.x - lateral * std::sin(at.theta);
    car.y = at.y + lateral * std::cos(at.theta);
    car.theta = t.direction > 0.0 ? at.theta : core::wrap_angle(at.theta + M_PI);
    car.length_m = car_length_m_;
    car.width_m = car_width_m_;
    if (std::hypot(car.x - x, car.y - y) <= radius_m) cars.push_back(car);
  }
  return cars;
}

}  // namespace rall::sim
