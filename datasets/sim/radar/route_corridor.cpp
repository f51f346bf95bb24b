#include "rall/sim/route_corridor.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace rall::sim {

void visit_cells_near_route(cv::Mat& cells, const core::MapInfo& info,
                            const std::vector<core::Pose2>& route, double radius_m,
                            const std::function<void(uint8_t& cell, double distance_m)>& visit) {
  if (radius_m <= 0.0 || cells.empty()) return;
  const double r2 = radius_m * radius_m;
  for (std::size_t i = 0; i < route.size(); ++i) {
    const Eigen::Vector2d a(route[i].x, route[i].y);
    const Eigen::Vector2d b =
        i + 1 < route.size() ? Eigen::Vector2d(route[i + 1].x, route[i + 1].y) : a;
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    // The segment's bounding box, widened by the radius, in cells.
    int col0 = INT_MAX, col1 = INT_MIN, row0 = INT_MAX, row1 = INT_MIN;
    for (double dx : {-radius_m, radius_m})
      for (double dy : {-radius_m, radius_m})
        for (const Eigen::Vector2d& e : {a, b}) {
          const Eigen::Vector2i c = core::world_to_cell(info, e.x() + dx, e.y() + dy);
          col0 = std::min(col0, c.x());
          col1 = std::max(col1, c.x());
          row0 = std::min(row0, c.y());
          row1 = std::max(row1, c.y());
        }
    col0 = std::max(col0, 0);
    row0 = std::max(row0, 0);
    col1 = std::min(col1, cells.cols - 1);
    row1 = std::min(row1, cells.rows - 1);
    for (int row = row0; row <= row1; ++row) {
      uint8_t* line = cells.ptr<uint8_t>(row);
      for (int col = col0; col <= col1; ++col) {
        if (line[col] == 0) continue;
        const Eigen::Vector2d p = core::cell_to_world(info, col, row);
        const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const double d2 = (a + t * ab - p).squaredNorm();
        if (d2 <= r2) visit(line[col], std::sqrt(d2));
      }
    }
  }
}

RouteClearanceProfile route_clearance_profile(const cv::Mat& map, const core::MapInfo& info,
                                              const std::vector<core::Pose2>& route,
                                              double radius_m) {
  if (map.empty() || map.type() != CV_8UC1)
    throw std::invalid_argument("route clearance: the map must be a non-empty 8-bit image");
  if (route.empty()) throw std::invalid_argument("route clearance: empty route");
  if (!(radius_m > 0.0)) throw std::invalid_argument("route clearance: radius must be > 0");
  RouteClearanceProfile p;
  p.radius_m = radius_m;
  // Cells are told apart by their address in the (continuous) image.
  cv::Mat cells = map.clone();
  std::unordered_map<const uint8_t*, double> nearest;
  visit_cells_near_route(cells, info, route, radius_m, [&](uint8_t& cell, double d) {
    auto [it, inserted] = nearest.emplace(&cell, d);
    if (!inserted) it->second = std::min(it->second, d);
  });
  p.cell_distance_m.reserve(nearest.size());
  for (const auto& [cell, d] : nearest) p.cell_distance_m.push_back(d);
  std::sort(p.cell_distance_m.begin(), p.cell_distance_m.end());
  const int reach = static_cast<int>(std::ceil(radius_m / info.res_m)) + 1;
  for (const core::Pose2& pose : route) {
    const Eigen::Vector2i c = core::world_to_cell(info, pose.x, pose.y);
    double best = radius_m;
    for (int row = std::max(0, c.y() - reach); row <= std::min(map.rows - 1, c.y() + reach); ++row)
      for (int col = std::max(0, c.x() - reach); col <= std::min(map.cols - 1, c.x() + reach);
           ++col) {
        if (map.at<uint8_t>(row, col) == 0) continue;
        const Eigen::Vector2d w = core::cell_to_world(info, col, row);
        best = std::min(best, std::hypot(w.x() - pose.x, w.y() - pose.y));
      }
    p.pose_clearance_m.push_back(best);
  }
  return p;
}

}  // namespace rall::sim
