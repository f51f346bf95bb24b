// The loop: grow a simply connected set of blocks until its boundary is about as long as the
// drive needs, trace the boundary along the street centrelines, move it into the lane and round
// its corners.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "world_random.hpp"
#include "world_route.hpp"

namespace rall::sim::world {

LoopPath::LoopPath(std::vector<Segment> segments) : segments_(std::move(segments)) {
  cumulative_.push_back(0.0);
  for (const Segment& s : segments_) cumulative_.push_back(cumulative_.back() + s.length_m);
}

PathPose LoopPath::at(double s) const {
  s = std::fmod(s, length());
  if (s < 0) s += length();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end() - 1, s);
  const std::size_t k = static_cast<std::size_t>(it - cumulative_.begin()) - 1;
  const Segment& seg = segments_[k];
  const double t = s - cumulative_[k];
  PathPose pose;
  pose.curvature_per_m = seg.curvature_per_m;
  pose.segment = k;
  if (seg.curvature_per_m == 0.0) {
    pose.heading_rad = seg.heading_rad;
    pose.position =
        seg.start + t * Eigen::Vector2d(std::cos(seg.heading_rad), std::sin(seg.heading_rad));
  } else {
    const double k0 = seg.curvature_per_m;
    pose.heading_rad = seg.heading_rad + k0 * t;
    pose.position =
        seg.start + Eigen::Vector2d((std::sin(pose.heading_rad) - std::sin(seg.heading_rad)) / k0,
                                    -(std::cos(pose.heading_rad) - std::cos(seg.heading_rad)) / k0);
  }
  return pose;
}

namespace {

// Blocks of the street grid: cell (i, j) lies between street lines i, i + 1 along u and j, j + 1
// along v. Stored with a ring of padding so neighbours outside the grid read as empty.
class BlockSet {
 public:
  BlockSet(int cols, int rows) : cols_(cols), rows_(rows), cells_((cols + 2) * (rows + 2), 0) {}
  bool has(int i, int j) const {
    if (i < -1 || j < -1 || i > cols_ || j > rows_) return false;
    return cells_[index(i, j)] != 0;
  }
  void set(int i, int j, bool value) { cells_[index(i, j)] = value ? 1 : 0; }

  // No two cells meeting only at a corner, and the empty cells all connected to the outside:
  // then the boundary is one simple cycle.
  bool simple() const {
    for (int j = -1; j < rows_; ++j) {
      for (int i = -1; i < cols_; ++i) {
        const bool a = has(i, j), b = has(i + 1, j), c = has(i, j + 1), d = has(i + 1, j + 1);
        if ((a && d && !b && !c) || (b && c && !a && !d)) return false;
      }
    }
    std::vector<char> seen(cells_.size(), 0);
    std::vector<std::pair<int, int>> stack{{-1, -1}};
    seen[index(-1, -1)] = 1;
    std::size_t reached = 1;
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int ni = i + di[k], nj = j + dj[k];
        if (ni < -1 || nj < -1 || ni > cols_ || nj > rows_) continue;
        if (seen[index(ni, nj)] || has(ni, nj)) continue;
        seen[index(ni, nj)] = 1;
        ++reached;
        stack.emplace_back(ni, nj);
      }
    }
    std::size_t empty = 0;
    for (char c : cells_) empty += c == 0;
    return reached == empty;
  }

 private:
  std::size_t index(int i, int j) const { return (j + 1) * (cols_ + 2) + (i + 1); }
  int cols_, rows_;
  std::vector<char> cells_;
};

struct Grid {
  const std::vector<double>& u;
  const std::vector<double>& v;
  int cols() const { return static_cast<int>(u.size()) - 1; }
  int rows() const { return static_cast<int>(v.size()) - 1; }
};

double perimeter(const BlockSet& set, const Grid& g) {
  double p = 0.0;
  for (int j = 0; j < g.rows(); ++j) {
    for (int i = 0; i < g.cols(); ++i) {
      if (!set.has(i, j)) continue;
      const double w = g.u[i + 1] - g.u[i], h = g.v[j + 1] - g.v[j];
      p += (!set.has(i, j - 1) + !set.has(i, j + 1)) * w;
      p += (!set.has(i - 1, j) + !set.has(i + 1, j)) * h;
    }
  }
  return p;
}

BlockSet grow_blocks(const Grid& g, double size_m, double target_m, double margin_m, Rng& rng) {
  BlockSet set(g.cols(), g.rows());
  std::vector<std::pair<int, int>> eligible;
  for (int j = 0; j < g.rows(); ++j) {
    for (int i = 0; i < g.cols(); ++i) {
      const double cu = 0.5 * (g.u[i] + g.u[i + 1]), cv = 0.5 * (g.v[j] + g.v[j + 1]);
      if (cu >= margin_m && cu <= size_m - margin_m && cv >= margin_m && cv <= size_m - margin_m)
        eligible.emplace_back(i, j);
    }
  }
  if (eligible.empty())
    throw std::invalid_argument(
        "world: no street block lies inside the city's margin; "
        "increase world_size_m");
  auto centre_distance = [&](const std::pair<int, int>& c) {
    const double cu = 0.5 * (g.u[c.first] + g.u[c.first + 1]) - 0.5 * size_m;
    const double cv = 0.5 * (g.v[c.second] + g.v[c.second + 1]) - 0.5 * size_m;
    return cu * cu + cv * cv;
  };
  auto block_perimeter = [&](const std::pair<int, int>& c) {
    return 2.0 * (g.u[c.first + 1] - g.u[c.first] + g.v[c.second + 1] - g.v[c.second]);
  };
  // The block nearest the centre, or the smallest one when that alone is too long already.
  auto start = *std::min_element(
      eligible.begin(), eligible.end(),
      [&](const auto& a, const auto& b) { return centre_distance(a) < centre_distance(b); });
  if (block_perimeter(start) > target_m)
    start = *std::min_element(eligible.begin(), eligible.end(), [&](const auto& a, const auto& b) {
      return block_perimeter(a) < block_perimeter(b);
    });
  set.set(start.first, start.second, true);
  double p = perimeter(set, g);
  while (p < target_m) {
    std::vector<std::pair<std::pair<int, int>, double>> growing, all;
    for (const auto& [i, j] : eligible) {
      if (set.has(i, j)) continue;
      if (!set.has(i - 1, j) && !set.has(i + 1, j) && !set.has(i, j - 1) && !set.has(i, j + 1))
        continue;
      set.set(i, j, true);
      if (set.simple()) {
        const double np = perimeter(set, g);
        if (np > p) all.push_back({{i, j}, np});
        if (np > p && np <= target_m) growing.push_back({{i, j}, np});
      }
      set.set(i, j, false);
    }
    if (!growing.empty()) {
      const auto& pick = growing[rng.below(static_cast<int>(growing.size()))];
      set.set(pick.first.first, pick.first.second, true);
      p = pick.second;
      continue;
    }
    // Every growing step overshoots: take the closest one if it beats stopping here.
    if (all.empty()) break;
    const auto best = *std::min_element(all.begin(), all.end(), [&](const auto& a, const auto& b) {
      return std::abs(a.second - target_m) < std::abs(b.second - target_m);
    });
    if (std::abs(best.second - target_m) < std::abs(p - target_m))
      set.set(best.first.first, best.first.second, true);
    break;
  }
  return set;
}

// The boundary's corners, counter-clockwise (the blocks on the left), as street-line indices.
std::vector<Eigen::Vector2d> boundary_corners(const BlockSet& set, const Grid& g) {
  const int nu = static_cast<int>(g.u.size()), nv = static_cast<int>(g.v.size());
  std::vector<int> next(nu * nv, -1);
  auto node = [&](int a, int b) { return b * nu + a; };
  for (int j = 0; j < g.rows(); ++j) {
    for (int i = 0; i < g.cols(); ++i) {
      if (!set.has(i, j)) continue;
      if (!set.has(i, j - 1)) next[node(i, j)] = node(i + 1, j);
      if (!set.has(i + 1, j)) next[node(i + 1, j)] = node(i + 1, j + 1);
      if (!set.has(i, j + 1)) next[node(i + 1, j + 1)] = node(i, j + 1);
      if (!set.has(i - 1, j)) next[node(i, j + 1)] = node(i, j);
    }
  }
  const int first = static_cast<int>(
      std::find_if(next.begin(), next.end(), [](int n) { return n >= 0; }) - next.begin());
  std::vector<int> cycle{first};
  for (int n = next[first]; n != first; n = next[n]) cycle.push_back(n);
  auto position = [&](int n) { return Eigen::Vector2d(g.u[n % nu], g.v[n / nu]); };
  std::vector<Eigen::Vector2d> corners;
  const std::size_t m = cycle.size();
  for (std::size_t k = 0; k < m; ++k) {
    const Eigen::Vector2d prev = position(cycle[(k + m - 1) % m]), here = position(cycle[k]),
                          after = position(cycle[(k + 1) % m]);
    const Eigen::Vector2d d_in = (here - prev).normalized(), d_out = (after - here).normalized();
    if (d_in.dot(d_out) < 0.5) corners.push_back(here);
  }
  return corners;
}

Eigen::Vector2d right_of(const Eigen::Vector2d& d) {
  return {d.y(), -d.x()};
}

std::vector<LoopPath::Segment> rounded_lane(const std::vector<Eigen::Vector2d>& corners,
                                            double lane_offset_m, double radius_m) {
  const std::size_t n = corners.size();
  std::vector<Eigen::Vector2d> t_in(n), t_out(n), d_ins(n);
  std::vector<double> turn(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector2d d_in = (corners[k] - corners[(k + n - 1) % n]).normalized();
    const Eigen::Vector2d d_out = (corners[(k + 1) % n] - corners[k]).normalized();
    const Eigen::Vector2d vertex = corners[k] + lane_offset_m * (right_of(d_in) + right_of(d_out));
    t_in[k] = vertex - radius_m * d_in;
    t_out[k] = vertex + radius_m * d_out;
    d_ins[k] = d_in;
    turn[k] = d_in.x() * d_out.y() - d_in.y() * d_out.x();  // +1 left, -1 right
  }
  // Straight k runs from corner k - 1's arc to corner k's arc; start at the longest one's middle.
  std::vector<double> straight(n);
  for (std::size_t k = 0; k < n; ++k) straight[k] = (t_in[k] - t_out[(k + n - 1) % n]).norm();
  const std::size_t m = static_cast<std::size_t>(
      std::max_element(straight.begin(), straight.end()) - straight.begin());
  auto heading = [](const Eigen::Vector2d& d) { return std::atan2(d.y(), d.x()); };
  std::vector<LoopPath::Segment> segs;
  const Eigen::Vector2d mid = 0.5 * (t_in[m] + t_out[(m + n - 1) % n]);
  segs.push_back({mid, heading(d_ins[m]), 0.5 * straight[m], 0.0});
  for (std::size_t step = 0; step < n; ++step) {
    const std::size_t k = (m + step) % n;
    segs.push_back({t_in[k], heading(d_ins[k]), 0.5 * M_PI * radius_m, turn[k] / radius_m});
    const std::size_t k1 = (k + 1) % n;
    const double len = k1 == m ? 0.5 * straight[m] : straight[k1];
    segs.push_back({t_out[k], heading(d_ins[k1]), len, 0.0});
  }
  return segs;
}

}  // namespace

LoopPath plan_loop(const WorldParams& p, const CityLayout& city, double target_length_m,
                   double margin_m) {
  const Grid g{city.streets_u, city.streets_v};
  if (g.cols() < 1 || g.rows() < 1)
    throw std::invalid_argument(
        "world: the city has too few streets for a loop; increase "
        "world_size_m");
  Rng rng(p.seed, Stream::kRoute);
  const BlockSet set = grow_blocks(g, city.size_m, target_length_m, margin_m, rng);
  std::vector<Eigen::Vector2d> corners = boundary_corners(set, g);
  if (rng.chance(0.5)) std::reverse(corners.begin(), corners.end());  // clockwise instead
  return LoopPath(rounded_lane(corners, p.lane_offset_m, p.corner_radius_m));
}

}  // namespace rall::sim::world
