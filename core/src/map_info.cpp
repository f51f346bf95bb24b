#include "rall/core/map_info.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rall::core {
namespace {

// a / res or d / res as the whole number of pixels the formula needs.
double whole_pixels(double metres, double res_m, const char* name) {
  if (!(res_m > 0.0) || !std::isfinite(res_m)) {
    throw std::invalid_argument("MapInfo.res_m must be finite and > 0, got " +
                                std::to_string(res_m));
  }
  const double px = metres / res_m;
  const double rounded = std::round(px);
  if (!std::isfinite(px) || std::abs(px - rounded) > 1e-6) {
    throw std::invalid_argument(std::string("MapInfo convention ") + name + " / res_m = " +
                                std::to_string(px) + " is not a whole number of pixels");
  }
  return rounded;
}

double a_px(const MapInfo& info) {
  return whole_pixels(info.convention_abcd[0], info.res_m, "a");
}
double d_px(const MapInfo& info) {
  return whole_pixels(info.convention_abcd[3], info.res_m, "d");
}

}  // namespace

WorldToPixel world_to_pixel_transform(const MapInfo& info) {
  return {info.res_m, a_px(info), d_px(info)};
}

int cell_index(double v) {
  if (std::isnan(v)) throw std::invalid_argument("world_to_cell: non-finite coordinate");
  constexpr double kLo = std::numeric_limits<int>::min();
  constexpr double kHi = std::numeric_limits<int>::max();
  return static_cast<int>(v < kLo ? kLo : (v > kHi ? kHi : v));
}

Eigen::Vector2d world_to_pixel(const MapInfo& info, double x, double y) {
  const WorldToPixel t = world_to_pixel_transform(info);
  return {t.col(y), t.row(x)};
}

Eigen::Vector2d pixel_to_world(const MapInfo& info, double col, double row) {
  return {(d_px(info) - row) * info.res_m, -(col + 1.0 + a_px(info)) * info.res_m};
}

Eigen::Vector2i world_to_cell(const MapInfo& info, double x, double y) {
  const WorldToPixel t = world_to_pixel_transform(info);
  return {cell_index(t.cell_col(y)), cell_index(t.cell_row(x))};
}

Eigen::Vector2d cell_to_world(const MapInfo& info, int col, int row) {
  return pixel_to_world(info, col + 0.5, row + 0.5);
}

bool cell_in_map(const MapInfo& info, const Eigen::Vector2i& cell) {
  if (info.width_px <= 0 || info.height_px <= 0) {
    throw std::logic_error("cell_in_map: MapInfo has no size; load the image first");
  }
  return cell.x() >= 0 && cell.y() >= 0 && cell.x() < info.width_px && cell.y() < info.height_px;
}

}  // namespace rall::core
