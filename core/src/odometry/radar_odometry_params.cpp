// RadarOdometryParams: validation and JSON in/out (angles in degrees at this boundary).
#include <cmath>
#include <stdexcept>
#include <string>

#include "rall/base/json_reader.hpp"
#include "rall/core/odometry/radar_odometry.hpp"

namespace rall::core {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

const base::NamedChoices<IcpMetric> kMetrics = {{"point_to_line", IcpMetric::kPointToLine},
                                                {"point_to_point", IcpMetric::kPointToPoint}};
const base::NamedChoices<RobustKernel> kKernels = {{"none", RobustKernel::kNone},
                                                   {"huber", RobustKernel::kHuber},
                                                   {"cauchy", RobustKernel::kCauchy}};

// Angles are degrees in the file, radians in the struct.
void read_deg(base::JsonObjectReader& r, const std::string& key, double& rad) {
  double deg = rad * kDegPerRad;
  if (r.read(key, deg)) rad = deg / kDegPerRad;
}

nlohmann::json features_json(const RadarFeatureParams& f) {
  return {{"max_points_per_azimuth", f.max_points_per_azimuth},
          {"min_intensity", f.min_intensity},
          {"noise_sigmas", f.noise_sigmas},
          {"nms_radius_m", f.nms_radius_m},
          {"min_range_m", f.min_range_m},
          {"max_range_m", f.max_range_m},
          {"grid_size_m", f.grid_size_m}};
}

nlohmann::json icp_json(const IcpParams& p) {
  return {{"metric", base::name_in(kMetrics, p.metric)},
          {"kernel", base::name_in(kKernels, p.kernel)},
          {"kernel_scale_ratio", p.kernel_scale_ratio},
          {"max_correspondence_m", p.max_correspondence_m},
          {"max_iterations_per_stage", p.max_iterations_per_stage},
          {"converge_translation_m", p.converge_translation_m},
          {"converge_rotation_deg", p.converge_rotation_rad * kDegPerRad},
          {"normal_neighbours", p.normal_neighbours},
          {"normal_radius_m", p.normal_radius_m},
          {"max_line_eigen_ratio", p.max_line_eigen_ratio},
          {"min_incidence_cos", p.min_incidence_cos},
          {"min_correspondences", p.min_correspondences},
          {"covariance_scale", p.covariance_scale},
          {"covariance_floor_xy_m", p.covariance_floor_xy_m},
          {"covariance_floor_theta_deg", p.covariance_floor_theta_rad * kDegPerRad}};
}

nlohmann::json guards_json(const OdometryGuardParams& g) {
  return {{"enabled", g.enabled},
          {"near_range_m", g.near_range_m},
          {"max_near_fraction", g.max_near_fraction},
          {"min_features", g.min_features},
          {"near_blind_inlier_fraction", g.near_blind_inlier_fraction},
          {"max_step_sigma_m", g.max_step_sigma_m},
          {"min_inlier_fraction", g.min_inlier_fraction},
          {"informative_near_fraction", g.informative_near_fraction},
          {"restart_after_rejections", g.restart_after_rejections},
          {"max_forward_change_m", g.max_forward_change_m},
          {"max_lateral_change_m", g.max_lateral_change_m},
          {"max_yaw_change_deg", g.max_yaw_change_rad * kDegPerRad}};
}

void read_guards(const nlohmann::json& j, OdometryGuardParams& g, const std::string& source) {
  base::JsonObjectReader r(j, source, "guards.");
  r.read("enabled", g.enabled);
  r.read("near_range_m", g.near_range_m);
  r.read("max_near_fraction", g.max_near_fraction);
  r.read("min_features", g.min_features);
  r.read("near_blind_inlier_fraction", g.near_blind_inlier_fraction);
  r.read("max_step_sigma_m", g.max_step_sigma_m);
  r.read("min_inlier_fraction", g.min_inlier_fraction);
  r.read("informative_near_fraction", g.informative_near_fraction);
  r.read("restart_after_rejections", g.restart_after_rejections);
  r.read("max_forward_change_m", g.max_forward_change_m);
  r.read("max_lateral_change_m", g.max_lateral_change_m);
  read_deg(r, "max_yaw_change_deg", g.max_yaw_change_rad);
  r.reject_unknown();
}

void read_features(const nlohmann::json& j, RadarFeatureParams& f, const std::string& source) {
  base::JsonObjectReader r(j, source, "features.");
  r.read("max_points_per_azimuth", f.max_points_per_azimuth);
  r.read("min_intensity", f.min_intensity);
  r.read("noise_sigmas", f.noise_sigmas);
  r.read("nms_radius_m", f.nms_radius_m);
  r.read("min_range_m", f.min_range_m);
  r.read("max_range_m", f.max_range_m);
  r.read("grid_size_m", f.grid_size_m);
  r.reject_unknown();
}

void read_icp(const nlohmann::json& j, IcpParams& p, const std::string& source) {
  base::JsonObjectReader r(j, source, "icp.");
  r.read_choice("metric", p.metric, kMetrics);
  r.read_choice("kernel", p.kernel, kKernels);
  r.read("kernel_scale_ratio", p.kernel_scale_ratio);
  r.read("max_correspondence_m", p.max_correspondence_m);
  r.read("max_iterations_per_stage", p.max_iterations_per_stage);
  r.read("converge_translation_m", p.converge_translation_m);
  read_deg(r, "converge_rotation_deg", p.converge_rotation_rad);
  r.read("normal_neighbours", p.normal_neighbours);
  r.read("normal_radius_m", p.normal_radius_m);
  r.read("max_line_eigen_ratio", p.max_line_eigen_ratio);
  r.read("min_incidence_cos", p.min_incidence_cos);
  r.read("min_correspondences", p.min_correspondences);
  r.read("covariance_scale", p.covariance_scale);
  r.read("covariance_floor_xy_m", p.covariance_floor_xy_m);
  read_deg(r, "covariance_floor_theta_deg", p.covariance_floor_theta_rad);
  r.reject_unknown();
}

}  // namespace

void validate(const RadarOdometryParams& p) {
  validate(p.features);
  validate(p.icp);
  validate(p.guards);
  auto fail = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("odometry parameter '" + key + "': " + what);
  };
  if (p.local_map_keyframes < 1) fail("local_map_keyframes", "must be >= 1");
  if (!(p.keyframe_translation_m >= 0)) fail("keyframe_translation_m", "must be >= 0");
  if (!(p.keyframe_rotation_rad >= 0)) fail("keyframe_rotation_deg", "must be >= 0");
  if (!(p.search_range_m >= 0)) fail("search_range_m", "must be >= 0");
  if (!(p.search_spacing_m > 0)) fail("search_spacing_m", "must be > 0");
  if (p.search_range_m / p.search_spacing_m > 50)
    fail("search_spacing_m", "more than 101 starts: raise it or lower search_range_m");
  if (!(p.fallback_sigma_xy_m > 0)) fail("fallback_sigma_xy_m", "must be > 0");
  if (!(p.fallback_sigma_theta_rad > 0)) fail("fallback_sigma_theta_deg", "must be > 0");
}

nlohmann::json to_json(const RadarOdometryParams& p) {
  return {{"features", features_json(p.features)},
          {"icp", icp_json(p.icp)},
          {"guards", guards_json(p.guards)},
          {"local_map_keyframes", p.local_map_keyframes},
          {"keyframe_translation_m", p.keyframe_translation_m},
          {"keyframe_rotation_deg", p.keyframe_rotation_rad * kDegPerRad},
          {"motion_compensation", p.motion_compensation},
          {"constant_velocity", p.constant_velocity},
          {"search_range_m", p.search_range_m},
          {"search_spacing_m", p.search_spacing_m},
          {"fallback_sigma_xy_m", p.fallback_sigma_xy_m},
          {"fallback_sigma_theta_deg", p.fallback_sigma_theta_rad * kDegPerRad}};
}

RadarOdometryParams radar_odometry_params_from_json(const nlohmann::json& j,
                                                    const std::string& source) {
  RadarOdometryParams p;
  base::JsonObjectReader r(j, source);
  if (const auto* f = r.child("features")) read_features(*f, p.features, source);
  if (const auto* i = r.child("icp")) read_icp(*i, p.icp, source);
  if (const auto* g = r.child("guards")) read_guards(*g, p.guards, source);
  r.read("local_map_keyframes", p.local_map_keyframes);
  r.read("keyframe_translation_m", p.keyframe_translation_m);
  read_deg(r, "keyframe_rotation_deg", p.keyframe_rotation_rad);
  r.read("motion_compensation", p.motion_compensation);
  r.read("constant_velocity", p.constant_velocity);
  r.read("search_range_m", p.search_range_m);
  r.read("search_spacing_m", p.search_spacing_m);
  r.read("fallback_sigma_xy_m", p.fallback_sigma_xy_m);
  read_deg(r, "fallback_sigma_theta_deg", p.fallback_sigma_theta_rad);
  r.reject_unknown();
  r.validated([&] { validate(p); });
  return p;
}

}  // namespace rall::core
