// Rasterising the city into the map and its class masks.
#include "world_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "world_random.hpp"

namespace rall::sim::world {

Eigen::Vector2d CityFrame::to_world(const Eigen::Vector2d& c) const {
  const Eigen::Vector2d d = c - origin;
  const double cs = std::cos(phi_rad), sn = std::sin(phi_rad);
  return {cs * d.x() - sn * d.y(), sn * d.x() + cs * d.y()};
}

Eigen::Vector2d CityFrame::to_city(const Eigen::Vector2d& w) const {
  const double cs = std::cos(phi_rad), sn = std::sin(phi_rad);
  return origin + Eigen::Vector2d(cs * w.x() + sn * w.y(), -sn * w.x() + cs * w.y());
}

core::MapInfo map_info_for(const CityFrame& frame, double size_m, double res_m, double margin_m) {
  double min_x = 1e300, max_x = -1e300, min_my = 1e300, max_my = -1e300;
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(0, 0), Eigen::Vector2d(size_m, 0),
                                   Eigen::Vector2d(0, size_m), Eigen::Vector2d(size_m, size_m)}) {
    const Eigen::Vector2d w = frame.to_world(c);
    min_x = std::min(min_x, w.x());
    max_x = std::max(max_x, w.x());
    min_my = std::min(min_my, -w.y());
    max_my = std::max(max_my, -w.y());
  }
  const double margin_px = std::ceil(margin_m / res_m);
  const double a_px = std::floor(min_my / res_m) - margin_px;
  const double d_px = std::ceil(max_x / res_m) + margin_px;
  core::MapInfo info;
  info.image = "map.png";
  info.res_m = res_m;
  info.width_px = static_cast<int>(std::floor(max_my / res_m) - a_px + margin_px);
  info.height_px = static_cast<int>(d_px - std::floor(min_x / res_m) + margin_px);
  info.convention_abcd = {a_px * res_m, (a_px + info.width_px) * res_m,
                          (d_px - info.height_px) * res_m, d_px * res_m};
  return info;
}

namespace {

class Painter {
 public:
  Painter(const CityFrame& frame, const core::MapInfo& info) : frame_(frame), info_(info) {}

  cv::Mat blank() const { return cv::Mat::zeros(info_.height_px, info_.width_px, CV_8UC1); }

  // OpenCV drawing coordinates (pixel centres on integers) with 4 fractional bits.
  cv::Point draw_point(const Eigen::Vector2d& city) const {
    const Eigen::Vector2d w = frame_.to_world(city);
    const Eigen::Vector2d px = core::world_to_pixel(info_, w.x(), w.y());
    return {static_cast<int>(std::lround((px.x() - 0.5) * 16.0)),
            static_cast<int>(std::lround((px.y() - 0.5) * 16.0))};
  }

  void fill(cv::Mat& img, const std::array<Eigen::Vector2d, 4>& corners) const {
    std::array<cv::Point, 4> pts;
    for (int k = 0; k < 4; ++k) pts[k] = draw_point(corners[k]);
    cv::fillConvexPoly(img, pts.data(), 4, cv::Scalar(255), cv::LINE_8, 4);
  }

  // One occupied cell (the official cell of the point), or a 2 x 2 blob.
  void dot(cv::Mat& img, const Eigen::Vector2d& city, bool big = false) const {
    const Eigen::Vector2d w = frame_.to_world(city);
    const Eigen::Vector2i c = core::world_to_cell(info_, w.x(), w.y());
    for (int dr = 0; dr <= (big ? 1 : 0); ++dr)
      for (int dc = 0; dc <= (big ? 1 : 0); ++dc)
        if (c.x() + dc >= 0 && c.y() + dr >= 0 && c.x() + dc < img.cols && c.y() + dr < img.rows)
          img.at<unsigned char>(c.y() + dr, c.x() + dc) = 255;
  }

  Eigen::Vector2d cell_city(int col, int row) const {
    return frame_.to_city(core::cell_to_world(info_, col, row));
  }

 private:
  const CityFrame& frame_;
  const core::MapInfo& info_;
};

std::array<Eigen::Vector2d, 4> corners_of(const Rect& r) {
  return {Eigen::Vector2d(r.u0, r.v0), Eigen::Vector2d(r.u1, r.v0), Eigen::Vector2d(r.u1, r.v1),
          Eigen::Vector2d(r.u0, r.v1)};
}

// Smooth noise in about [0, 1] (value noise, 3 m and 1 m octaves) and its quantiles, so that
// "noise < quantile(p)" keeps a share p of the wall in runs metres long.
class WallNoise {
 public:
  explicit WallNoise(std::uint64_t seed) : seed_(seed) {
    std::vector<double> samples;
    for (int k = 0; k < 4096; ++k)
      samples.push_back(at(1e4 * hash_unit(seed_ ^ 0x51ull, k, 1), 1e4 * hash_unit(seed_, k, 2)));
    std::sort(samples.begin(), samples.end());
    for (int q = 0; q <= 64; ++q) quantiles_[q] = samples[std::min(4095, q * 64)];
  }
  double at(double u, double v) const {
    return 0.7 * octave(u, v, 3.0, 0) + 0.3 * octave(u, v, 1.0, 1);
  }
  double quantile(double p) const {
    if (p <= 0.0) return -1.0;
    if (p >= 1.0) return 2.0;
    return quantiles_[static_cast<int>(std::lround(p * 64))];
  }

 private:
  double octave(double u, double v, double cell_m, int layer) const {
    const double gu = u / cell_m, gv = v / cell_m;
    const double iu = std::floor(gu), iv = std::floor(gv);
    auto smooth = [](double t) { return t * t * (3 - 2 * t); };
    const double fu = smooth(gu - iu), fv = smooth(gv - iv);
    const auto i = static_cast<std::int64_t>(iu), j = static_cast<std::int64_t>(iv);
    const double h00 = hash_unit(seed_, i, j, layer), h10 = hash_unit(seed_, i + 1, j, layer);
    const double h01 = hash_unit(seed_, i, j + 1, layer),
                 h11 = hash_unit(seed_, i + 1, j + 1, layer);
    return (1 - fv) * ((1 - fu) * h00 + fu * h10) + fv * ((1 - fu) * h01 + fu * h11);
  }
  std::uint64_t seed_;
  std::array<double, 65> quantiles_{};
};

// Building outlines seen from the streets: the street-facing walls nearly whole, the courtyard
// sides in part, with gaps, dropped cells, a thicker band in places and a rough face.
// Full-size images cost little to compute but much to allocate on some machines, so the two
// erosions are handed back as scratch for the other layers.
cv::Mat render_walls(const CityLayout& city, const Painter& paint, const core::MapInfo& info,
                     const WorldParams& p, cv::Mat& scratch_a, cv::Mat& scratch_b) {
  cv::Mat footprint = paint.blank();
  for (const Rect& r : city.buildings) paint.fill(footprint, corners_of(r));
  const int t = std::max(1, static_cast<int>(std::lround(p.wall_thickness_m / p.res_m_per_px)));
  cv::Mat inner, deeper;  // inside the wall; inside a wall one cell thicker
  cv::erode(footprint, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * t + 1, 2 * t + 1}));
  cv::erode(footprint, deeper,
            cv::getStructuringElement(cv::MORPH_ELLIPSE, {2 * t + 3, 2 * t + 3}));
  const WallNoise noise(p.seed ^ 0xFACADEull), thick(p.seed ^ 0x7A1Cull);
  const double q_thick = thick.quantile(0.3);  // where the face is rougher (bays, balconies)
  Rng rng(p.seed, Stream::kFacades);
  const double front_m = p.sidewalk_width_m + p.building_setback_max_m + 1.0;
  const double q_front = noise.quantile(1.0 - p.facade_gap_fraction);
  cv::Mat walls = paint.blank();
  for (int row = 0; row < info.height_px; ++row) {
    const unsigned char* f = footprint.ptr<unsigned char>(row);
    const unsigned char* in = inner.ptr<unsigned char>(row);
    const unsigned char* deep = deeper.ptr<unsigned char>(row);
    for (int col = 0; col < info.width_px; ++col) {
      if (!f[col] || deep[col]) continue;
      const Eigen::Vector2d c = paint.cell_city(col, row);
      if (in[col] && thick.at(c.x(), c.y()) >= q_thick) continue;
      const double beyond_kerb = city.street_distance(c.x(), c.y()) - 0.5 * city.street_width_m;
      double q = q_front;
      if (beyond_kerb > front_m) {
        const double w = std::min(1.0, (beyond_kerb - front_m) / 12.0);
        q = noise.quantile((1 - w) * (1.0 - p.facade_gap_fraction) + w * p.back_wall_visibility);
      }
      if (noise.at(c.x(), c.y()) >= q || rng.chance(0.03)) continue;
      walls.at<unsigned char>(row, col) = 255;
      if (rng.chance(0.12)) {  // facade detail: a cell beside the wall
        const int r2 = std::clamp(row + rng.below(3) - 1, 0, info.height_px - 1);
        const int c2 = std::clamp(col + rng.below(3) - 1, 0, info.width_px - 1);
        walls.at<unsigned char>(r2, c2) = 255;
      }
    }
  }
  scratch_a = inner;
  scratch_b = deeper;
  return walls;
}

void render_tree(const CityLayout& city, const Painter& paint, const Tree& tree, double res_m,
                 Rng& rng, cv::Mat& out) {
  const int subs = 1 + rng.below(3);
  std::array<Eigen::Vector2d, 3> centres;
  for (int k = 0; k < subs; ++k)
    centres[k] = tree.centre +
                 0.45 * tree.radius_m * Eigen::Vector2d(rng.uniform(-1, 1), rng.uniform(-1, 1));
  const int dots = static_cast<int>(0.3 * M_PI * tree.radius_m * tree.radius_m / (res_m * res_m));
  for (int k = 0; k < dots; ++k) {
    const Eigen::Vector2d& c = centres[k % subs];
    const Eigen::Vector2d pos =
        c + 0.5 * tree.radius_m * Eigen::Vector2d(rng.normal(), rng.normal());
    if ((pos - tree.centre).norm() > tree.radius_m) continue;
    if (city.kept_clear(pos.x(), pos.y())) continue;
    paint.dot(out, pos, rng.chance(0.25));
  }
}

// A parked car as a scan from the street sees it: the street side nearly whole, the ends in
// part, the kerb side and the inside sparsely.
void render_car(const Painter& paint, const Car& car, double res_m, Rng& rng, cv::Mat& out) {
  const Eigen::Vector2d a(std::cos(car.heading_rad), std::sin(car.heading_rad));
  const Eigen::Vector2d n = car.street_side * Eigen::Vector2d(-a.y(), a.x());  // towards the street
  const Eigen::Vector2d hl = 0.5 * car.length_m * a, hw = 0.5 * car.width_m * n;
  const Eigen::Vector2d street_rear = car.centre - hl + hw, street_front = car.centre + hl + hw;
  const Eigen::Vector2d kerb_rear = car.centre - hl - hw, kerb_front = car.centre + hl - hw;
  const struct {
    Eigen::Vector2d from, to;
    double presence;
  } sides[4] = {{street_rear, street_front, 0.85},
                {kerb_rear, street_rear, 0.6},
                {kerb_front, street_front, 0.6},
                {kerb_rear, kerb_front, 0.2}};
  for (const auto& side : sides) {
    const int steps = static_cast<int>(std::ceil((side.to - side.from).norm() / (0.5 * res_m)));
    for (int k = 0; k <= steps; ++k)
      if (rng.chance(side.presence))
        paint.dot(out, side.from + (side.to - side.from) * (static_cast<double>(k) / steps));
  }
  const int dots = static_cast<int>(0.05 * car.length_m * car.width_m / (res_m * res_m));
  for (int k = 0; k < dots; ++k)
    paint.dot(out, car.centre + rng.uniform(-1, 1) * hl + rng.uniform(-1, 1) * hw);
}

}  // namespace

Layers render_city(const CityLayout& city, const CityFrame& frame, const core::MapInfo& info,
                   const WorldParams& p) {
  const Painter paint(frame, info);
  const double px_area = p.res_m_per_px * p.res_m_per_px;
  Layers layers;
  cv::Mat scratch_a, scratch_b;
  layers.map = render_walls(city, paint, info, p, scratch_a, scratch_b);

  Rng veg(p.seed ^ 0x7EEull, Stream::kVegetation);
  layers.vegetation = scratch_a.setTo(0);
  for (const Tree& tree : city.trees)
    render_tree(city, paint, tree, p.res_m_per_px, veg, layers.vegetation);
  for (const Hedge& h : city.hedges) {
    const int dots = static_cast<int>(0.45 * h.area.width() * h.area.height() / px_area);
    for (int k = 0; k < dots; ++k) {
      const Eigen::Vector2d pos(veg.uniform(h.area.u0, h.area.u1),
                                veg.uniform(h.area.v0, h.area.v1));
      if (!city.kept_clear(pos.x(), pos.y())) paint.dot(layers.vegetation, pos);
    }
  }

  Rng cars(p.seed ^ 0xCA5ull, Stream::kCars);
  layers.parked_cars = scratch_b.setTo(0);
  for (const Car& car : city.cars) render_car(paint, car, p.res_m_per_px, cars, layers.parked_cars);

  Rng small(p.seed ^ 0x9013ull, Stream::kPoles);
  for (const Eigen::Vector2d& pole : city.poles) paint.dot(layers.map, pole, small.chance(0.4));
  for (const Eigen::Vector2d& c : city.clutter) paint.dot(layers.map, c);

  layers.vegetation.setTo(0, layers.parked_cars);  // under a crown, a car is the stronger return
  cv::bitwise_or(layers.map, layers.vegetation, layers.map);
  cv::bitwise_or(layers.map, layers.parked_cars, layers.map);
  return layers;
}

}  // namespace rall::sim::world
