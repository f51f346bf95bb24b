// Streets, blocks and buildings of the generated city.
#include <algorithm>
#include <cmath>

#include "world_layout.hpp"
#include "world_random.hpp"

namespace rall::sim::world {

namespace {

double nearest_gap(const std::vector<double>& lines, double x) {
  if (lines.empty()) return 1e18;
  const auto it = std::lower_bound(lines.begin(), lines.end(), x);
  double best = 1e18;
  if (it != lines.end()) best = *it - x;
  if (it != lines.begin()) best = std::min(best, x - *(it - 1));
  return best;
}

// Street centrelines along one axis: a partial block at the edge, then full blocks; the last
// block keeps at least 20 m to the city's border.
std::vector<double> street_lines(const WorldParams& p, double size_m, Rng& rng) {
  const double w = p.street_width_m;
  std::vector<double> lines;
  double pos = rng.uniform(0.3, 0.8) * p.block_size_max_m + 0.5 * w;
  while (pos + 0.5 * w + 20.0 <= size_m) {
    lines.push_back(pos);
    pos += w + rng.uniform(p.block_size_min_m, p.block_size_max_m);
  }
  return lines;
}

// One side of a block's buildable area: corner `origin`, running `along` for `length`, with the
// block's inside towards `inward` for `depth`.
struct Side {
  Eigen::Vector2d origin, along, inward;
  double length, depth;

  Rect rect(double t0, double t1, double d0, double d1) const {
    const Eigen::Vector2d a = origin + along * t0 + inward * d0;
    const Eigen::Vector2d b = origin + along * t1 + inward * d1;
    return {std::min(a.x(), b.x()), std::min(a.y(), b.y()), std::max(a.x(), b.x()),
            std::max(a.y(), b.y())};
  }
};

std::vector<Side> street_sides(const Block& b, const Rect& in) {
  std::vector<Side> sides;
  const double du = in.width(), dv = in.height();
  if (b.street_south) sides.push_back({{in.u0, in.v0}, {1, 0}, {0, 1}, du, dv});
  if (b.street_north) sides.push_back({{in.u0, in.v1}, {1, 0}, {0, -1}, du, dv});
  if (b.street_west) sides.push_back({{in.u0, in.v0}, {0, 1}, {1, 0}, dv, du});
  if (b.street_east) sides.push_back({{in.u1, in.v0}, {0, 1}, {-1, 0}, dv, du});
  return sides;
}

// Row buildings on lots along one side, some with a rear wing.
void lots_along(const WorldParams& p, const Side& side, Rng& rng, std::vector<Rect>& out) {
  const double side_setback = rng.uniform(0.0, p.building_setback_max_m);
  double t = 0.0;
  while (t < side.length - 4.0) {
    double f = rng.uniform(p.lot_frontage_min_m, p.lot_frontage_max_m);
    if (side.length - (t + f) < 0.5 * p.lot_frontage_min_m) f = side.length - t;
    if (rng.chance(p.building_fill_fraction)) {
      const double gap = rng.chance(0.3) ? rng.uniform(1.0, 4.0) : 0.0;
      const double setback =
          std::clamp(side_setback + rng.uniform(-0.75, 0.75), 0.0, p.building_setback_max_m);
      const double depth = std::min(rng.uniform(p.building_depth_min_m, p.building_depth_max_m),
                                    0.6 * side.depth - setback);
      const double front = f - gap;
      if (front >= 4.0 && depth >= 4.0) {
        out.push_back(side.rect(t, t + front, setback, setback + depth));
        if (rng.chance(0.25)) {  // a narrower rear wing: an L-shaped footprint
          const double wing = rng.uniform(0.3, 0.6) * front;
          const double off = rng.uniform(0.0, front - wing);
          const double end = std::min(setback + depth + rng.uniform(4.0, 10.0), 0.8 * side.depth);
          if (end > setback + depth + 1.0)
            out.push_back(side.rect(t + off, t + off + wing, setback + depth - 0.5, end));
        }
      }
    }
    t += f;
  }
}

// One large building (offices, a hall) filling the block, sometimes round a courtyard.
void large_building(const WorldParams& p, const Rect& in, Rng& rng, std::vector<Rect>& out) {
  const double s = rng.uniform(0.0, p.building_setback_max_m + 3.0);
  const Rect r{in.u0 + s, in.v0 + s, in.u1 - s, in.v1 - s};
  if (r.width() < 10.0 || r.height() < 10.0) return;
  const double ring = rng.uniform(12.0, 20.0);
  if (r.width() > 2 * ring + 12.0 && r.height() > 2 * ring + 12.0 && rng.chance(0.6)) {
    out.push_back({r.u0, r.v0, r.u1, r.v0 + ring});
    out.push_back({r.u0, r.v1 - ring, r.u1, r.v1});
    out.push_back({r.u0, r.v0, r.u0 + ring, r.v1});
    out.push_back({r.u1 - ring, r.v0, r.u1, r.v1});
  } else {
    out.push_back(r);
  }
}

}  // namespace

double CityLayout::street_distance(double u, double v) const {
  return std::min(nearest_gap(streets_u, u), nearest_gap(streets_v, v));
}

bool CityLayout::in_crossing(double u, double v, double margin_m) const {
  const double reach = 0.5 * street_width_m + margin_m;
  return nearest_gap(streets_u, u) < reach && nearest_gap(streets_v, v) < reach;
}

CityLayout make_city_streets(const WorldParams& p, double size_m) {
  Rng rng(p.seed, Stream::kStreets);
  CityLayout city;
  city.size_m = size_m;
  city.street_width_m = p.street_width_m;
  city.streets_u = street_lines(p, size_m, rng);
  city.streets_v = street_lines(p, size_m, rng);
  city.cols = static_cast<int>(city.streets_u.size()) + 1;
  city.rows = static_cast<int>(city.streets_v.size()) + 1;
  const double hw = 0.5 * p.street_width_m;
  for (int row = 0; row < city.rows; ++row) {
    for (int col = 0; col < city.cols; ++col) {
      Block b;
      b.col = col;
      b.row = row;
      b.street_west = col > 0;
      b.street_east = col < city.cols - 1;
      b.street_south = row > 0;
      b.street_north = row < city.rows - 1;
      b.kerb.u0 = b.street_west ? city.streets_u[col - 1] + hw : 0.0;
      b.kerb.u1 = b.street_east ? city.streets_u[col] - hw : size_m;
      b.kerb.v0 = b.street_south ? city.streets_v[row - 1] + hw : 0.0;
      b.kerb.v1 = b.street_north ? city.streets_v[row] - hw : size_m;
      b.park = rng.chance(p.park_block_fraction);
      city.blocks.push_back(b);
    }
  }
  return city;
}

Rect buildable_area(const Block& b, double sidewalk_m) {
  return {b.kerb.u0 + (b.street_west ? sidewalk_m : 0.0),
          b.kerb.v0 + (b.street_south ? sidewalk_m : 0.0),
          b.kerb.u1 - (b.street_east ? sidewalk_m : 0.0),
          b.kerb.v1 - (b.street_north ? sidewalk_m : 0.0)};
}

void add_buildings(const WorldParams& p, CityLayout& city) {
  Rng rng(p.seed, Stream::kBuildings);
  for (const Block& b : city.blocks) {
    if (b.park) continue;
    const Rect in = buildable_area(b, p.sidewalk_width_m);
    if (in.width() < 8.0 || in.height() < 8.0) continue;
    if (rng.chance(0.12)) {
      large_building(p, in, rng, city.buildings);
      continue;
    }
    const std::size_t first = city.buildings.size();
    for (const Side& side : street_sides(b, in)) lots_along(p, side, rng, city.buildings);
    // A few sheds and garages in the yard.
    const int sheds = rng.below(3);
    for (int k = 0; k < sheds; ++k) {
      const double su = rng.uniform(3.0, 7.0), sv = rng.uniform(3.0, 7.0);
      const double u = rng.uniform(in.u0 + 12.0, in.u1 - 12.0 - su);
      const double v = rng.uniform(in.v0 + 12.0, in.v1 - 12.0 - sv);
      if (!(u > in.u0) || !(v > in.v0)) continue;
      const Rect shed{u, v, u + su, v + sv};
      bool clear = true;
      for (std::size_t i = first; i < city.buildings.size(); ++i)
        clear = clear && !shed.overlaps(city.buildings[i]);
      if (clear) city.buildings.push_back(shed);
    }
  }
}

}  // namespace rall::sim::world
