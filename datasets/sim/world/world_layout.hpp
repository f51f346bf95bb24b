#pragma once
// The city in its own frame (u, v) [m], axis-aligned, covering [0, size]^2: a street grid of
// full-length streets, the blocks between them, and what stands on the blocks and kerbs.
#include <vector>

#include <Eigen/Core>

#include "rall/sim/world_generator.hpp"

namespace rall::sim::world {

constexpr double kParkingStripM = 2.2;  // kerb-side parking lane, inside the street width

struct Rect {
  double u0 = 0, v0 = 0, u1 = 0, v1 = 0;
  double width() const { return u1 - u0; }
  double height() const { return v1 - v0; }
  bool contains(double u, double v, double margin = 0.0) const {
    return u >= u0 - margin && u <= u1 + margin && v >= v0 - margin && v <= v1 + margin;
  }
  bool overlaps(const Rect& o) const { return u0 < o.u1 && o.u0 < u1 && v0 < o.v1 && o.v0 < v1; }
};

struct Tree {
  Eigen::Vector2d centre;
  double radius_m;
};

struct Hedge {
  Rect area;
};

struct Car {
  Eigen::Vector2d centre;
  double heading_rad, length_m, width_m;
  double street_side;  // +1: the side at +width/2 (left of the heading) faces the street; -1
};

struct Block {
  Rect kerb;  // the kerb line all round (sidewalk included)
  int col = 0, row = 0;
  bool park = false;
  // Which sides face a street (the city's border does not): -u, +u, -v, +v.
  bool street_west = false, street_east = false, street_south = false, street_north = false;
};

struct CityLayout {
  double size_m = 0;
  double street_width_m = 0;
  std::vector<double> streets_u, streets_v;  // centreline positions, increasing
  std::vector<Block> blocks;                 // row-major over (col, row)
  int cols = 0, rows = 0;                    // streets_u.size() + 1, streets_v.size() + 1

  std::vector<Rect> buildings;
  std::vector<Tree> trees;
  std::vector<Hedge> hedges;
  std::vector<Car> cars;
  std::vector<Eigen::Vector2d> poles;
  std::vector<Eigen::Vector2d> clutter;

  const Block& block(int col, int row) const { return blocks[row * cols + col]; }
  // Distance from (u, v) to the nearest street centreline (either direction).
  double street_distance(double u, double v) const;
  // Inside a driving lane: the carriageway less its parking strips.
  bool in_driving_lanes(double u, double v) const {
    return street_distance(u, v) < 0.5 * street_width_m - kParkingStripM;
  }
  // Inside a crossing (kerb to kerb both ways, plus margin_m), where turns cut the corners.
  bool in_crossing(double u, double v, double margin_m = 0.5) const;
  // Where nothing but parked cars may stand: the lanes and the crossings.
  bool kept_clear(double u, double v) const { return in_driving_lanes(u, v) || in_crossing(u, v); }
};

// The block less its sidewalks on the street-facing sides.
Rect buildable_area(const Block& block, double sidewalk_m);

// Streets, blocks and buildings (world_layout.cpp).
CityLayout make_city_streets(const WorldParams& params, double size_m);
void add_buildings(const WorldParams& params, CityLayout& city);
// Trees, hedges, parked cars, poles and isolated clutter (world_clutter.cpp).
void add_clutter(const WorldParams& params, CityLayout& city);

}  // namespace rall::sim::world
