#pragma once
// The loop the vehicle drives, in the city frame: the boundary of a random simply connected set
// of blocks (so every edge is a street), shifted into the lane and rounded at the corners.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "world_layout.hpp"

namespace rall::sim::world {

struct PathPose {
  Eigen::Vector2d position;
  double heading_rad = 0;
  double curvature_per_m = 0;
  std::size_t segment = 0;  // index into LoopPath::segments()
};

// Straight lines and circular arcs, arc length from 0 to length().
class LoopPath {
 public:
  struct Segment {
    Eigen::Vector2d start;
    double heading_rad;
    double length_m;
    double curvature_per_m;  // 0 on straights, +-1/r on arcs (+ turns left)
  };

  explicit LoopPath(std::vector<Segment> segments);
  double length() const { return cumulative_.back(); }
  const std::vector<Segment>& segments() const { return segments_; }
  // The pose at arc length s, taken modulo length().
  PathPose at(double s) const;

 private:
  std::vector<Segment> segments_;
  std::vector<double> cumulative_;  // segment start distances, then the total
};

// A loop of about target_length_m (as close as whole blocks allow) through the blocks whose
// centres lie at least margin_m inside the city. Starts in the middle of its longest straight.
LoopPath plan_loop(const WorldParams& params, const CityLayout& city, double target_length_m,
                   double margin_m);

}  // namespace rall::sim::world
