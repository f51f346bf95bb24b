#pragma once
// The world a simulated radar sees: the prior map's structure, edited once per sequence seed
// so the world differs from the map (structures removed, structures added, vegetation
// clutter), plus traffic driving along the route that no map holds.
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "rall/sim/sim_params.hpp"

namespace rall::sim {

enum Material : uint8_t { kFree = 0, kStructure = 1, kVegetation = 2 };

struct CarBox {
  double x = 0.0, y = 0.0, theta = 0.0;  // centre and heading, world frame
  double length_m = 0.0, width_m = 0.0;
};

struct WorldEdits {
  int removed = 0, added = 0, vegetation_clumps = 0, moving_cars = 0;
  long route_cleared_cells = 0;  // occupied cells freed within route_clearance_m of the route
};

// A route sampled by arc length: positions and headings at any distance along it.
class Route {
 public:
  explicit Route(const std::vector<core::Pose2>& poses);
  double length_m() const { return cumulative_.empty() ? 0.0 : cumulative_.back(); }
  core::Pose2 at(double s_m) const;  // s clamped to [0, length]
  // Distance from (x, y) to the nearest route pose (poses are ~2 m apart at 4 Hz).
  double distance_to(double x, double y) const;
  const std::vector<core::Pose2>& poses() const { return poses_; }

 private:
  std::vector<core::Pose2> poses_;
  std::vector<double> cumulative_;
};

class SimWorld {
 public:
  // map: CV_8UC1, > 0 is structure. vegetation (optional, same size): > 0 marks cells whose
  // structure is vegetation (penetrable, weak). route: the GT poses, in the map's world frame.
  // Throws std::invalid_argument on an empty map, a mask of another size or an empty route.
  SimWorld(const cv::Mat& map, const core::MapInfo& info, const std::vector<core::Pose2>& route,
           const RadarSimParams& params, uint64_t seed, const cv::Mat& vegetation = {});

  const cv::Mat& materials() const { return materials_; }  // CV_8UC1 of Material
  // Per cell, fixed for the world and computed on demand (a raster of them would cost hundreds
  // of MB on the Oxford map): the facet's reflectivity gain, a standard normal draw hashed
  // from (seed, cell) (a wall is not equally bright everywhere), and the structure's surface
  // normal in the world frame from the gradient of the surrounding 5 x 5 cells (false where
  // the neighbourhood is uniform and no edge orients it).
  double facet_normal_draw(int col, int row) const;
  bool surface_normal(int col, int row, double* angle_rad) const;
  const core::MapInfo& info() const { return info_; }
  const WorldEdits& edits() const { return edits_; }
  // Moving cars at time t_s (seconds from the first frame) within radius_m of (x, y).
  std::vector<CarBox> cars_at(double t_s, double x, double y, double radius_m) const;

 private:
  struct Traffic {
    double s0_m, speed_mps, direction;  // direction +1 with the route, -1 against it
  };
  void edit_world(const RadarSimParams& params, uint64_t seed);
  void clear_route_corridor(double clearance_m);

  cv::Mat materials_;
  uint64_t facet_seed_ = 0;
  core::MapInfo info_;
  Route route_;
  std::vector<Traffic> traffic_;
  double car_length_m_, car_width_m_, lane_offset_m_;
  WorldEdits edits_;
};

}  // namespace rall::sim
