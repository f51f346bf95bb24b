// RadarOdometryParams: validation and JSON in/out (angles in degrees at this boundary).
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

#include "rall/core/odometry/radar_odometry.hpp"

namespace rall::core {
namespace {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;

const char* metric_name(IcpMetric m) {
  return m == IcpMetric::kPointToLine ? "point_to_line" : "point_to_point";
}

const char* kernel_name(RobustKernel k) {
  switch (k) {
    case RobustKernel::kNone:
      return "none";
    case RobustKernel::kHuber:
      return "huber";
    case RobustKernel::kCauchy:
      return "cauchy";
  }
  return "none";
}

// Reads the keys of one JSON object, rejecting those not in the defaults' JSON.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& j, const nlohmann::json& defaults, std::string prefix,
               const std::string& source)
      : j_(j), prefix_(std::move(prefix)), source_(source) {
    if (!j.is_object())
      throw std::invalid_argument(
          source + ": " +
          (prefix_.empty() ? "the parameters" : "'" + prefix_.substr(0, prefix_.size() - 1) + "'") +
          " must be a JSON object");
    for (const auto& [key, value] : j.items())
      if (!defaults.contains(key))
        throw std::invalid_argument(source + ": unknown key '" + prefix_ + key + "'");
  }

  template <typename T>
  void read(const char* key, T& value) const {
    if (!j_.contains(key)) return;
    try {
      value = j_.at(key).get<T>();
    } catch (const nlohmann::json::exception&) {
      fail(key, "has the wrong type (" + j_.at(key).dump() + ")");
    }
  }
  void read_deg(const char* key, double& rad) const {
    double deg = rad * kDegPerRad;
    read(key, deg);
    rad = deg / kDegPerRad;
  }
  std::string read_choice(const char* key, const std::string& current,
                          const std::set<std::string>& allowed) const {
    std::string value = current;
    read(key, value);
    if (!allowed.count(value)) {
      std::string names;
      for (const auto& a : allowed) names += (names.empty() ? "" : ", ") + a;
      fail(key, "must be one of " + names + ", got \"" + value + "\"");
    }
    return value;
  }
  const nlohmann::json* child(const char* key) const {
    return j_.contains(key) ? &j_.at(key) : nullptr;
  }
  [[noreturn]] void fail(const char* key, const std::string& what) const {
    throw std::invalid_argument(source_ + ": key '" + prefix_ + key + "' " + what);
  }

 private:
  const nlohmann::json& j_;
  std::string prefix_;
  const std::string& source_;
};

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
  return {{"metric", metric_name(p.metric)},
          {"kernel", kernel_name(p.kernel)},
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

void read_features(const nlohmann::json& j, RadarFeatureParams& f, const std::string& source) {
  const ObjectReader r(j, features_json(f), "features.", source);
  r.read("max_points_per_azimuth", f.max_points_per_azimuth);
  r.read("min_intensity", f.min_intensity);
  r.read("noise_sigmas", f.noise_sigmas);
  r.read("nms_radius_m", f.nms_radius_m);
  r.read("min_range_m", f.min_range_m);
  r.read("max_range_m", f.max_range_m);
  r.read("grid_size_m", f.grid_size_m);
}

void read_icp(const nlohmann::json& j, IcpParams& p, const std::string& source) {
  const ObjectReader r(j, icp_json(p), "icp.", source);
  p.metric = r.read_choice("metric", metric_name(p.metric), {"point_to_line", "point_to_point"}) ==
                     "point_to_line"
                 ? IcpMetric::kPointToLine
                 : IcpMetric::kPointToPoint;
  const std::string kernel =
      r.read_choice("kernel", kernel_name(p.kernel), {"none", "huber", "cauchy"});
  p.kernel = kernel == "huber"    ? RobustKernel::kHuber
             : kernel == "cauchy" ? RobustKernel::kCauchy
                                  : RobustKernel::kNone;
  r.read("kernel_scale_ratio", p.kernel_scale_ratio);
  r.read("max_correspondence_m", p.max_correspondence_m);
  r.read("max_iterations_per_stage", p.max_iterations_per_stage);
  r.read("converge_translation_m", p.converge_translation_m);
  r.read_deg("converge_rotation_deg", p.converge_rotation_rad);
  r.read("normal_neighbours", p.normal_neighbours);
  r.read("normal_radius_m", p.normal_radius_m);
  r.read("max_line_eigen_ratio", p.max_line_eigen_ratio);
  r.read("min_incidence_cos", p.min_incidence_cos);
  r.read("min_correspondences", p.min_correspondences);
  r.read("covariance_scale", p.covariance_scale);
  r.read("covariance_floor_xy_m", p.covariance_floor_xy_m);
  r.read_deg("covariance_floor_theta_deg", p.covariance_floor_theta_rad);
}

}  // namespace

void validate(const RadarOdometryParams& p) {
  validate(p.features);
  validate(p.icp);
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
  const ObjectReader r(j, to_json(p), "", source);
  if (const auto* f = r.child("features")) read_features(*f, p.features, source);
  if (const auto* i = r.child("icp")) read_icp(*i, p.icp, source);
  r.read("local_map_keyframes", p.local_map_keyframes);
  r.read("keyframe_translation_m", p.keyframe_translation_m);
  r.read_deg("keyframe_rotation_deg", p.keyframe_rotation_rad);
  r.read("motion_compensation", p.motion_compensation);
  r.read("constant_velocity", p.constant_velocity);
  r.read("search_range_m", p.search_range_m);
  r.read("search_spacing_m", p.search_spacing_m);
  r.read("fallback_sigma_xy_m", p.fallback_sigma_xy_m);
  r.read_deg("fallback_sigma_theta_deg", p.fallback_sigma_theta_rad);
  try {
    validate(p);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return p;
}

}  // namespace rall::core
