// What stands between the buildings: street trees, garden and park trees in clumps, hedges,
// cars parked along the kerbs, poles and isolated returns.
#include <algorithm>
#include <cmath>

#include "world_layout.hpp"
#include "world_random.hpp"

namespace rall::sim::world {

namespace {

// A kerb facing a street: from corner `origin` along `along` for `length`; `outward` points into
// the street.
struct Kerb {
  Eigen::Vector2d origin, along, outward;
  double length;
  Eigen::Vector2d at(double t, double out) const { return origin + along * t + outward * out; }
};

std::vector<Kerb> kerbs(const Block& b) {
  const Rect& k = b.kerb;
  std::vector<Kerb> out;
  if (b.street_south) out.push_back({{k.u0, k.v0}, {1, 0}, {0, -1}, k.width()});
  if (b.street_north) out.push_back({{k.u0, k.v1}, {1, 0}, {0, 1}, k.width()});
  if (b.street_west) out.push_back({{k.u0, k.v0}, {0, 1}, {-1, 0}, k.height()});
  if (b.street_east) out.push_back({{k.u1, k.v0}, {0, 1}, {1, 0}, k.height()});
  return out;
}

bool hits_any(const Rect& r, const std::vector<Rect>& rects) {
  for (const Rect& o : rects)
    if (r.overlaps(o)) return true;
  return false;
}

Rect around(const Eigen::Vector2d& c, double half) {
  return {c.x() - half, c.y() - half, c.x() + half, c.y() + half};
}

void street_trees(const WorldParams& p, const Kerb& kerb, Rng& rng, std::vector<Tree>& out) {
  if (p.street_trees_per_100m <= 0.0) return;
  constexpr double kPresent = 0.85;
  const double spacing = std::min(10.0, 100.0 * kPresent / p.street_trees_per_100m);
  const double row_chance = p.street_trees_per_100m * spacing / (100.0 * kPresent);
  if (!rng.chance(row_chance)) return;
  for (double t = 5.0 + rng.uniform(0.0, spacing); t < kerb.length - 5.0; t += spacing) {
    if (!rng.chance(kPresent)) continue;
    const double along = t + rng.uniform(-1.0, 1.0);
    out.push_back({kerb.at(along, -1.3), rng.uniform(1.8, 3.2)});
  }
}

void poles_along(const WorldParams& p, const Kerb& kerb, Rng& rng,
                 std::vector<Eigen::Vector2d>& out) {
  if (p.pole_spacing_m <= 0.0) return;
  for (double t = 3.0 + rng.uniform(0.0, p.pole_spacing_m); t < kerb.length - 3.0;
       t += p.pole_spacing_m + rng.uniform(-3.0, 3.0))
    out.push_back(kerb.at(t, -0.6));
  if (rng.chance(0.4)) out.push_back(kerb.at(2.5, -0.6));  // signs and lights at the corners
  if (rng.chance(0.4)) out.push_back(kerb.at(kerb.length - 2.5, -0.6));
}

// Street furniture, bins, bicycles, kerb returns: scattered cells on the sidewalk.
void sidewalk_points(const WorldParams& p, const Kerb& kerb, Rng& rng,
                     std::vector<Eigen::Vector2d>& out) {
  const int count = rng.poisson(kerb.length * p.sidewalk_points_per_m);
  for (int k = 0; k < count; ++k)
    out.push_back(kerb.at(rng.uniform(0.0, kerb.length), -rng.uniform(0.2, p.sidewalk_width_m)));
}

void parked_cars(const WorldParams& p, const Kerb& kerb, Rng& rng, std::vector<Car>& out) {
  constexpr double kSlotM = 6.0, kCornerM = 7.0;
  const int slots = static_cast<int>((kerb.length - 2 * kCornerM) / kSlotM);
  for (int k = 0; k < slots; ++k) {
    if (!rng.chance(p.parked_car_fill_fraction)) continue;
    const bool van = rng.chance(0.1);
    const double length = van ? rng.uniform(5.2, 5.9) : rng.uniform(4.1, 4.9);
    const double width = van ? rng.uniform(1.95, 2.0) : rng.uniform(1.7, 1.9);
    const double t = kCornerM + (k + 0.5) * kSlotM + rng.uniform(-0.5, 0.5);
    const double out_m = 0.15 + 0.5 * width + rng.uniform(0.0, 0.05);
    const double heading = std::atan2(kerb.along.y(), kerb.along.x()) + rng.uniform(-0.02, 0.02);
    const Eigen::Vector2d left(-std::sin(heading), std::cos(heading));
    out.push_back(
        {kerb.at(t, out_m), heading, length, width, left.dot(kerb.outward) > 0 ? 1.0 : -1.0});
  }
}

// Trees in clumps round a few centres inside `area`, clear of `obstacles`.
void tree_clumps(int count, double per_clump, double spread_m, const Rect& area,
                 const std::vector<Rect>& obstacles, Rng& rng, std::vector<Tree>& out) {
  if (count <= 0 || area.width() <= 2.0 || area.height() <= 2.0) return;
  const int clumps = std::max(1, static_cast<int>(std::round(count / per_clump)));
  std::vector<Eigen::Vector2d> centres;
  for (int c = 0; c < clumps; ++c)
    centres.emplace_back(rng.uniform(area.u0, area.u1), rng.uniform(area.v0, area.v1));
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector2d& c = centres[k % clumps];
    const Eigen::Vector2d pos(c.x() + spread_m * rng.normal(), c.y() + spread_m * rng.normal());
    const double radius = rng.uniform(1.5, 4.0);
    if (!area.contains(pos.x(), pos.y())) continue;
    if (hits_any(around(pos, 0.5 * radius + 0.5), obstacles)) continue;
    out.push_back({pos, radius});
  }
}

void hedges_in(int count, const Rect& area, const std::vector<Rect>& obstacles, Rng& rng,
               std::vector<Hedge>& out) {
  for (int k = 0; k < count; ++k) {
    const double length = rng.uniform(6.0, 25.0), width = rng.uniform(0.8, 1.5);
    const bool along_u = rng.chance(0.5);
    const double su = along_u ? length : width, sv = along_u ? width : length;
    if (area.width() <= su || area.height() <= sv) continue;
    const double u = rng.uniform(area.u0, area.u1 - su), v = rng.uniform(area.v0, area.v1 - sv);
    const Rect hedge{u, v, u + su, v + sv};
    const Rect inflated{u - 0.5, v - 0.5, u + su + 0.5, v + sv + 0.5};
    if (!hits_any(inflated, obstacles)) out.push_back({hedge});
  }
}

// A park's edge: a hedge along each side (most sides), broken by an entrance.
void park_edge(const Rect& in, Rng& rng, std::vector<Hedge>& out) {
  const double w = 1.2, gate = 5.0;
  const double mu = 0.5 * (in.u0 + in.u1), mv = 0.5 * (in.v0 + in.v1);
  if (rng.chance(0.7)) {
    out.push_back({{in.u0, in.v0, mu - gate, in.v0 + w}});
    out.push_back({{mu + gate, in.v0, in.u1, in.v0 + w}});
  }
  if (rng.chance(0.7)) {
    out.push_back({{in.u0, in.v1 - w, mu - gate, in.v1}});
    out.push_back({{mu + gate, in.v1 - w, in.u1, in.v1}});
  }
  if (rng.chance(0.7)) {
    out.push_back({{in.u0, in.v0, in.u0 + w, mv - gate}});
    out.push_back({{in.u0, mv + gate, in.u0 + w, in.v1}});
  }
  if (rng.chance(0.7)) {
    out.push_back({{in.u1 - w, in.v0, in.u1, mv - gate}});
    out.push_back({{in.u1 - w, mv + gate, in.u1, in.v1}});
  }
}

}  // namespace

void add_clutter(const WorldParams& p, CityLayout& city) {
  Rng veg(p.seed, Stream::kVegetation), cars(p.seed, Stream::kCars), poles(p.seed, Stream::kPoles);
  for (const Block& b : city.blocks) {
    for (const Kerb& kerb : kerbs(b)) {
      street_trees(p, kerb, veg, city.trees);
      poles_along(p, kerb, poles, city.poles);
      parked_cars(p, kerb, cars, city.cars);
      sidewalk_points(p, kerb, poles, city.clutter);
    }
    const Rect in = buildable_area(b, p.sidewalk_width_m);
    if (in.width() <= 2.0 || in.height() <= 2.0) continue;
    std::vector<Rect> obstacles;
    for (const Rect& r : city.buildings)
      if (r.overlaps(b.kerb)) obstacles.push_back(r);
    const double area_ha = in.width() * in.height() / 1e4;
    if (b.park) {
      const Rect inner{in.u0 + 2.0, in.v0 + 2.0, in.u1 - 2.0, in.v1 - 2.0};
      tree_clumps(veg.poisson(5.0 * p.garden_trees_per_ha * area_ha), 5.0, 6.0, inner, obstacles,
                  veg, city.trees);
      if (p.hedges_per_ha > 0.0) park_edge(in, veg, city.hedges);
      hedges_in(veg.poisson(p.hedges_per_ha * area_ha), inner, obstacles, veg, city.hedges);
    } else {
      tree_clumps(veg.poisson(p.garden_trees_per_ha * area_ha), 3.0, 4.0, in, obstacles, veg,
                  city.trees);
      hedges_in(veg.poisson(p.hedges_per_ha * area_ha), in, obstacles, veg, city.hedges);
    }
  }
  Rng rng(p.seed, Stream::kClutter);
  const int points = rng.poisson(p.clutter_points_per_ha * city.size_m * city.size_m / 1e4);
  for (int k = 0; k < points; ++k) {
    const double u = rng.uniform(0.0, city.size_m), v = rng.uniform(0.0, city.size_m);
    if (!city.kept_clear(u, v)) city.clutter.emplace_back(u, v);
  }
}

}  // namespace rall::sim::world
