#pragma once
// The corridor a route drives through: map cells near its centre line (consecutive GT poses
// joined). The simulator frees the occupied ones within route_clearance_m (sim_world.hpp), and
// `rall sim clearance` profiles them so the clearance can be chosen from the data.
#include <functional>
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"

namespace rall::sim {

// Calls visit(col, row, distance_m) for the non-zero cells of `cells` (CV_8UC1) whose centre
// lies within radius_m of a segment of the route, once per segment that reaches it (a cell near
// a bend may be visited more than once; visit may change the cell).
void visit_cells_near_route(cv::Mat& cells, const core::MapInfo& info,
                            const std::vector<core::Pose2>& route, double radius_m,
                            const std::function<void(uint8_t& cell, double distance_m)>& visit);

struct RouteClearanceProfile {
  double radius_m = 0.0;
  // Per route pose: the distance from the pose to the nearest occupied cell centre, capped at
  // radius_m (a pose inside structure has ~0).
  std::vector<double> pose_clearance_m;
  // Per occupied cell within radius_m of the centre line: its distance to the line.
  std::vector<double> cell_distance_m;
};

// Throws std::invalid_argument on an empty map or route, or radius_m not > 0.
RouteClearanceProfile route_clearance_profile(const cv::Mat& map, const core::MapInfo& info,
                                              const std::vector<core::Pose2>& route,
                                              double radius_m);

}  // namespace rall::sim
