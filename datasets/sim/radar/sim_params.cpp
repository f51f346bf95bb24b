#include "rall/sim/sim_params.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "rall/base/json_reader.hpp"

namespace rall::sim {

namespace {

const base::NamedChoices<SpeckleKernel> kSpeckleKernels = {
    {"vectorised", SpeckleKernel::kVectorised}, {"reference", SpeckleKernel::kReference}};

struct Field {
  const char* key;
  double RadarSimParams::*member;
};

// One table drives writing, reading and validation, so no key can be forgotten in one of them.
const std::vector<Field>& fields() {
  using P = RadarSimParams;
  static const std::vector<Field> table = {
      {"beam_width_deg", &P::beam_width_deg},
      {"azimuth_sidelobe_db", &P::azimuth_sidelobe_db},
      {"azimuth_sidelobe_halfwidth_deg", &P::azimuth_sidelobe_halfwidth_deg},
      {"range_psf_sigma_m", &P::range_psf_sigma_m},
      {"azimuth_psf_sigma_deg", &P::azimuth_psf_sigma_deg},
      {"range_sidelobe_db", &P::range_sidelobe_db},
      {"range_sidelobe_decay_m", &P::range_sidelobe_decay_m},
      {"streak_threshold_db", &P::streak_threshold_db},
      {"streak_db", &P::streak_db},
      {"interference_streak_prob", &P::interference_streak_prob},
      {"interference_streak_db", &P::interference_streak_db},
      {"attenuation_ref_m", &P::attenuation_ref_m},
      {"attenuation_exponent", &P::attenuation_exponent},
      {"structure_reflectivity", &P::structure_reflectivity},
      {"structure_transmission", &P::structure_transmission},
      {"facet_sigma_db", &P::facet_sigma_db},
      {"incidence_exponent", &P::incidence_exponent},
      {"incidence_floor", &P::incidence_floor},
      {"vegetation_reflectivity", &P::vegetation_reflectivity},
      {"vegetation_transmission", &P::vegetation_transmission},
      {"car_reflectivity", &P::car_reflectivity},
      {"car_transmission", &P::car_transmission},
      {"ground_clutter_db", &P::ground_clutter_db},
      {"speckle_looks", &P::speckle_looks},
      {"ghost_db", &P::ghost_db},
      {"ghost_extra_range_min_m", &P::ghost_extra_range_min_m},
      {"ghost_extra_range_max_m", &P::ghost_extra_range_max_m},
      {"gain_db", &P::gain_db},
      {"noise_floor_db", &P::noise_floor_db},
      {"edit_corridor_m", &P::edit_corridor_m},
      {"removed_structures_per_km", &P::removed_structures_per_km},
      {"removed_radius_min_m", &P::removed_radius_min_m},
      {"removed_radius_max_m", &P::removed_radius_max_m},
      {"added_structures_per_km", &P::added_structures_per_km},
      {"added_size_min_m", &P::added_size_min_m},
      {"added_size_max_m", &P::added_size_max_m},
      {"vegetation_clumps_per_km", &P::vegetation_clumps_per_km},
      {"vegetation_radius_min_m", &P::vegetation_radius_min_m},
      {"vegetation_radius_max_m", &P::vegetation_radius_max_m},
      {"vegetation_fill", &P::vegetation_fill},
      {"traffic_per_km", &P::traffic_per_km},
      {"car_length_m", &P::car_length_m},
      {"car_width_m", &P::car_width_m},
      {"car_speed_min_mps", &P::car_speed_min_mps},
      {"car_speed_max_mps", &P::car_speed_max_mps},
      {"lane_offset_m", &P::lane_offset_m},
      {"route_clearance_m", &P::route_clearance_m},
      {"frame_period_s", &P::frame_period_s},
  };
  return table;
}

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw std::invalid_argument("sim_params key '" + key + "': " + what);
}

void validate(const RadarSimParams& p) {
  for (const Field& f : fields())
    if (!std::isfinite(p.*f.member)) fail(f.key, "must be a finite number");
  auto positive = [](const char* key, double v) {
    if (!(v > 0.0)) fail(key, "must be > 0");
  };
  auto fraction = [](const char* key, double v) {
    if (v < 0.0 || v > 1.0) fail(key, "must lie in [0, 1]");
  };
  positive("beam_width_deg", p.beam_width_deg);
  positive("range_psf_sigma_m", p.range_psf_sigma_m);
  if (p.azimuth_psf_sigma_deg < 0.0) fail("azimuth_psf_sigma_deg", "must be >= 0");
  positive("range_sidelobe_decay_m", p.range_sidelobe_decay_m);
  positive("attenuation_ref_m", p.attenuation_ref_m);
  positive("speckle_looks", p.speckle_looks);
  positive("frame_period_s", p.frame_period_s);
  fraction("structure_transmission", p.structure_transmission);
  fraction("vegetation_transmission", p.vegetation_transmission);
  fraction("car_transmission", p.car_transmission);
  fraction("vegetation_fill", p.vegetation_fill);
  fraction("incidence_floor", p.incidence_floor);
  if (p.route_clearance_m < 0.0) fail("route_clearance_m", "must be >= 0");
  if (p.facet_sigma_db < 0.0) fail("facet_sigma_db", "must be >= 0");
  if (p.incidence_exponent < 0.0) fail("incidence_exponent", "must be >= 0");
  fraction("interference_streak_prob", p.interference_streak_prob);
  if (p.subrays_per_azimuth < 1 || p.subrays_per_azimuth > 32)
    fail("subrays_per_azimuth", "must lie in [1, 32]");
  if (p.saturation_level < 1 || p.saturation_level > 255)
    fail("saturation_level", "must lie in [1, 255]");
  auto ordered = [](const char* lo_key, double lo, double hi) {
    if (lo < 0.0 || hi < lo) fail(lo_key, "must be >= 0 and not above its _max partner");
  };
  ordered("removed_radius_min_m", p.removed_radius_min_m, p.removed_radius_max_m);
  ordered("added_size_min_m", p.added_size_min_m, p.added_size_max_m);
  ordered("vegetation_radius_min_m", p.vegetation_radius_min_m, p.vegetation_radius_max_m);
  ordered("car_speed_min_mps", p.car_speed_min_mps, p.car_speed_max_mps);
  ordered("ghost_extra_range_min_m", p.ghost_extra_range_min_m, p.ghost_extra_range_max_m);
}

}  // namespace

nlohmann::json to_json(const RadarSimParams& p) {
  nlohmann::json j;
  for (const Field& f : fields()) j[f.key] = p.*f.member;
  j["subrays_per_azimuth"] = p.subrays_per_azimuth;
  j["saturation_level"] = p.saturation_level;
  j["speckle_kernel"] = base::name_in(kSpeckleKernels, p.speckle_kernel);
  return j;
}

RadarSimParams sim_params_from_json(const nlohmann::json& json, const std::string& source) {
  base::JsonObjectReader r(json, source);
  RadarSimParams p;
  for (const Field& f : fields()) r.read(f.key, p.*f.member);
  r.read("subrays_per_azimuth", p.subrays_per_azimuth);
  r.read("saturation_level", p.saturation_level);
  r.read_choice("speckle_kernel", p.speckle_kernel, kSpeckleKernels);
  r.reject_unknown();
  r.validated([&] { validate(p); });
  return p;
}

RadarSimParams load_sim_params(const std::filesystem::path& path) {
  return sim_params_from_json(base::read_json_file(path), path.string());
}

RadarSimParams sim_params_as_written(const nlohmann::json& json, const std::string& source) {
  RadarSimParams p = sim_params_from_json(json, source);
  if (json.is_object() && !json.contains("route_clearance_m")) p.route_clearance_m = 0.0;
  return p;
}

RadarSimParams without_world_changes(RadarSimParams p) {
  p.removed_structures_per_km = 0.0;
  p.added_structures_per_km = 0.0;
  p.vegetation_clumps_per_km = 0.0;
  p.traffic_per_km = 0.0;
  return p;
}

}  // namespace rall::sim
