// WorldParams: validation and JSON in / out (units in the keys, unknown keys refused).
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "rall/base/json_reader.hpp"
#include "rall/sim/world_generator.hpp"

namespace rall::sim {

namespace {

// Every key once, with the field it binds; to_json and the reader both walk this list.
template <typename Params>
auto fields(Params& p) {
  using Field =
      std::pair<const char*,
                std::function<void(nlohmann::json*, base::JsonObjectReader*, const char*)>>;
  auto bind = [](auto& field) {
    return [&field](nlohmann::json* out, base::JsonObjectReader* in, const char* key) {
      if (out) *out = field;
      if (in) in->read(key, field);
    };
  };
  return std::vector<Field>{
      {"seed", bind(p.seed)},
      {"world_size_m", bind(p.world_size_m)},
      {"res_m_per_px", bind(p.res_m_per_px)},
      {"grid_rotation_deg", bind(p.grid_rotation_deg)},
      {"block_size_min_m", bind(p.block_size_min_m)},
      {"block_size_max_m", bind(p.block_size_max_m)},
      {"street_width_m", bind(p.street_width_m)},
      {"sidewalk_width_m", bind(p.sidewalk_width_m)},
      {"park_block_fraction", bind(p.park_block_fraction)},
      {"lot_frontage_min_m", bind(p.lot_frontage_min_m)},
      {"lot_frontage_max_m", bind(p.lot_frontage_max_m)},
      {"building_depth_min_m", bind(p.building_depth_min_m)},
      {"building_depth_max_m", bind(p.building_depth_max_m)},
      {"building_fill_fraction", bind(p.building_fill_fraction)},
      {"building_setback_max_m", bind(p.building_setback_max_m)},
      {"wall_thickness_m", bind(p.wall_thickness_m)},
      {"facade_gap_fraction", bind(p.facade_gap_fraction)},
      {"back_wall_visibility", bind(p.back_wall_visibility)},
      {"street_trees_per_100m", bind(p.street_trees_per_100m)},
      {"garden_trees_per_ha", bind(p.garden_trees_per_ha)},
      {"hedges_per_ha", bind(p.hedges_per_ha)},
      {"parked_car_fill_fraction", bind(p.parked_car_fill_fraction)},
      {"pole_spacing_m", bind(p.pole_spacing_m)},
      {"sidewalk_points_per_m", bind(p.sidewalk_points_per_m)},
      {"clutter_points_per_ha", bind(p.clutter_points_per_ha)},
      {"frames", bind(p.frames)},
      {"laps", bind(p.laps)},
      {"rate_hz", bind(p.rate_hz)},
      {"speed_min_m_per_s", bind(p.speed_min_m_per_s)},
      {"speed_max_m_per_s", bind(p.speed_max_m_per_s)},
      {"accel_max_m_per_s2", bind(p.accel_max_m_per_s2)},
      {"lateral_accel_max_m_per_s2", bind(p.lateral_accel_max_m_per_s2)},
      {"corner_radius_m", bind(p.corner_radius_m)},
      {"lane_offset_m", bind(p.lane_offset_m)},
      {"odom_scale_error", bind(p.odom_scale_error)},
      {"odom_yaw_bias_deg_per_m", bind(p.odom_yaw_bias_deg_per_m)},
      {"odom_sigma_x_m", bind(p.odom_sigma_x_m)},
      {"odom_sigma_y_m", bind(p.odom_sigma_y_m)},
      {"odom_sigma_theta_deg", bind(p.odom_sigma_theta_deg)},
  };
}

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw std::invalid_argument("world key '" + key + "': " + what);
}

void positive(const std::string& key, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) fail(key, "must be finite and > 0");
}
void non_negative(const std::string& key, double v) {
  if (!(v >= 0.0) || !std::isfinite(v)) fail(key, "must be finite and >= 0");
}
void fraction(const std::string& key, double v) {
  if (!(v >= 0.0 && v <= 1.0)) fail(key, "must lie in [0, 1]");
}

}  // namespace

void validate(const WorldParams& p) {
  non_negative("world_size_m", p.world_size_m);
  if (p.world_size_m > 0.0 && p.world_size_m < 200.0)
    fail("world_size_m", "must be 0 (auto) or >= 200");
  if (p.world_size_m > 20000.0) fail("world_size_m", "must be <= 20000");
  positive("res_m_per_px", p.res_m_per_px);
  if (p.res_m_per_px > 2.0) fail("res_m_per_px", "must be <= 2");
  if (!std::isfinite(p.grid_rotation_deg)) fail("grid_rotation_deg", "must be finite");
  positive("block_size_min_m", p.block_size_min_m);
  if (p.block_size_min_m < 30.0) fail("block_size_min_m", "must be >= 30");
  if (!(p.block_size_max_m >= p.block_size_min_m))
    fail("block_size_max_m", "must be >= block_size_min_m");
  if (p.block_size_max_m > 1000.0) fail("block_size_max_m", "must be <= 1000");
  positive("street_width_m", p.street_width_m);
  non_negative("sidewalk_width_m", p.sidewalk_width_m);
  fraction("park_block_fraction", p.park_block_fraction);
  positive("lot_frontage_min_m", p.lot_frontage_min_m);
  if (!(p.lot_frontage_max_m >= p.lot_frontage_min_m))
    fail("lot_frontage_max_m", "must be >= lot_frontage_min_m");
  positive("building_depth_min_m", p.building_depth_min_m);
  if (!(p.building_depth_max_m >= p.building_depth_min_m))
    fail("building_depth_max_m", "must be >= building_depth_min_m");
  fraction("building_fill_fraction", p.building_fill_fraction);
  non_negative("building_setback_max_m", p.building_setback_max_m);
  positive("wall_thickness_m", p.wall_thickness_m);
  fraction("facade_gap_fraction", p.facade_gap_fraction);
  fraction("back_wall_visibility", p.back_wall_visibility);
  non_negative("street_trees_per_100m", p.street_trees_per_100m);
  non_negative("garden_trees_per_ha", p.garden_trees_per_ha);
  non_negative("hedges_per_ha", p.hedges_per_ha);
  fraction("parked_car_fill_fraction", p.parked_car_fill_fraction);
  non_negative("pole_spacing_m", p.pole_spacing_m);
  if (p.pole_spacing_m > 0.0 && p.pole_spacing_m < 7.0)
    fail("pole_spacing_m", "must be 0 (none) or >= 7");
  non_negative("sidewalk_points_per_m", p.sidewalk_points_per_m);
  non_negative("clutter_points_per_ha", p.clutter_points_per_ha);
  if (p.frames < 2) fail("frames", "must be >= 2");
  if (p.laps < 1) fail("laps", "must be >= 1");
  positive("rate_hz", p.rate_hz);
  positive("speed_min_m_per_s", p.speed_min_m_per_s);
  if (!(p.speed_max_m_per_s >= p.speed_min_m_per_s) || !std::isfinite(p.speed_max_m_per_s))
    fail("speed_max_m_per_s", "must be finite and >= speed_min_m_per_s");
  positive("accel_max_m_per_s2", p.accel_max_m_per_s2);
  positive("lateral_accel_max_m_per_s2", p.lateral_accel_max_m_per_s2);
  positive("corner_radius_m", p.corner_radius_m);
  if (!std::isfinite(p.lane_offset_m)) fail("lane_offset_m", "must be finite");
  // The lane must keep 1.5 m clear of the parked cars, and the rounded corner of the inner kerb.
  const double half_free = 0.5 * p.street_width_m - 2.2;  // the parking strip is 2.2 m
  if (std::abs(p.lane_offset_m) > half_free - 1.5)
    fail("lane_offset_m", "leaves under 1.5 m to the parking strip: |lane_offset_m| must be <= " +
                              std::to_string(half_free - 1.5) + " for street_width_m " +
                              std::to_string(p.street_width_m));
  const double k = 0.5 * p.street_width_m - std::abs(p.lane_offset_m);
  const double kerb_clearance =
      std::abs(std::sqrt(2.0) * std::abs(p.corner_radius_m - k) - p.corner_radius_m);
  if (kerb_clearance < 2.0 || p.corner_radius_m > 0.5 * (p.block_size_min_m + p.street_width_m) -
                                                      std::abs(p.lane_offset_m) - 5.0)
    fail("corner_radius_m", "cuts the inner kerb (" + std::to_string(kerb_clearance) +
                                " m clear, 2 m needed) or is too large for block_size_min_m");
  if (!std::isfinite(p.odom_scale_error) || std::abs(p.odom_scale_error) >= 0.5)
    fail("odom_scale_error", "must lie in (-0.5, 0.5)");
  if (!std::isfinite(p.odom_yaw_bias_deg_per_m)) fail("odom_yaw_bias_deg_per_m", "must be finite");
  non_negative("odom_sigma_x_m", p.odom_sigma_x_m);
  non_negative("odom_sigma_y_m", p.odom_sigma_y_m);
  non_negative("odom_sigma_theta_deg", p.odom_sigma_theta_deg);
}

nlohmann::json to_json(const WorldParams& params) {
  WorldParams copy = params;
  nlohmann::json j = nlohmann::json::object();
  for (auto& [key, io] : fields(copy)) io(&j[key], nullptr, key);
  return j;
}

WorldParams world_params_from_json(const nlohmann::json& j, const std::string& source) {
  base::JsonObjectReader r(j, source);
  WorldParams p;
  for (auto& [key, io] : fields(p)) io(nullptr, &r, key);
  r.reject_unknown();
  r.validated([&] { validate(p); });
  return p;
}

WorldParams load_world_params(const std::filesystem::path& path) {
  return world_params_from_json(base::read_json_file(path), path.string());
}

}  // namespace rall::sim
