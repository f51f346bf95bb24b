// `rall sim clearance`: how close a route drives to the occupied cells of its map. The route
// is the sensor's path, so occupied cells right on it are structure the vehicle drove through
// (overhead, canopy, gone since mapping); the report says how many poses sit inside such cells
// and how many cells each route_clearance_m would free (sim_params.hpp), so the simulator's
// clearance can be chosen from the data.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "commands/commands.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/core/map_info.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/sim/route_corridor.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::floor(q * (v.size() - 1)))];
}

// Stretches of consecutive poses closer than bound_m to structure, as [first, end) frames.
nlohmann::json stretches_below(const std::vector<double>& clearance, double bound_m) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < clearance.size();) {
    if (clearance[i] >= bound_m) {
      ++i;
      continue;
    }
    std::size_t end = i;
    double lowest = clearance[i];
    while (end < clearance.size() && clearance[end] < bound_m)
      lowest = std::min(lowest, clearance[end++]);
    out.push_back({{"frames", {i, end}}, {"min_clearance_m", lowest}});
    i = end;
  }
  return out;
}

}  // namespace

int run_sim_clearance(const SimClearanceArgs& args) {
  core::MapInfo info = core::read_map_json(args.map);
  const cv::Mat map = core::load_map_image(info);
  const std::vector<core::Pose2> route = datasets::read_pose2_file(args.poses);
  const sim::RouteClearanceProfile p =
      sim::route_clearance_profile(map, info, route, args.radius_m);
  double length_m = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i)
    length_m += std::hypot(route[i].x - route[i - 1].x, route[i].y - route[i - 1].y);

  nlohmann::json poses = {{"count", route.size()},
                          {"length_m", length_m},
                          {"clearance_p0_1_m", quantile(p.pose_clearance_m, 0.001)},
                          {"clearance_p1_m", quantile(p.pose_clearance_m, 0.01)},
                          {"clearance_p5_m", quantile(p.pose_clearance_m, 0.05)},
                          {"clearance_median_m", quantile(p.pose_clearance_m, 0.5)}};
  nlohmann::json sweep = nlohmann::json::array();
  for (double c : {0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.5, 3.0}) {
    if (c > args.radius_m + 1e-9) break;
    const auto cells = std::upper_bound(p.cell_distance_m.begin(), p.cell_distance_m.end(), c) -
                       p.cell_distance_m.begin();
    const auto near = std::count_if(p.pose_clearance_m.begin(), p.pose_clearance_m.end(),
                                    [c](double d) { return d < c; });
    sweep.push_back({{"route_clearance_m", c},
                     {"cleared_cells", cells},
                     {"cleared_cells_per_km", length_m > 0 ? cells / (length_m / 1000.0) : 0.0},
                     {"poses_closer_than_clearance", near},
                     {"fraction_of_poses_closer", static_cast<double>(near) / route.size()}});
  }
  nlohmann::json report = {
      {"map", provenance_path(args.map)},
      {"poses_file", provenance_path(args.poses)},
      {"radius_m", args.radius_m},
      {"res_m", info.res_m},
      {"poses", poses},
      {"by_clearance", sweep},
      {"stretches_inside_structure", stretches_below(p.pose_clearance_m, args.inside_m)},
      {"inside_bound_m", args.inside_m},
      {"provenance", make_provenance({args.map, args.poses, info.image}, "none")}};
  const std::string text = report.dump(2) + "\n";
  if (args.out.empty())
    std::cout << text;
  else
    base::write_text_atomically(args.out, text);
  return 0;
}

}  // namespace rall::tools
