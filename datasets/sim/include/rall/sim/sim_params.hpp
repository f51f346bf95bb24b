#pragma once
// Every knob of the radar simulator, with units in the names. JSON in and out; an unknown key
// is an error naming it. The defaults were tuned against the real samples after the thresholds
// were fixed (datasets/README.md, "Simulated versus real radar").
#include <filesystem>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace rall::sim {

// How the speckle's complex Gaussian field is drawn: the same distribution, not the same bytes.
enum class SpeckleKernel {
  kVectorised,  // "vectorised": a row at a time in float (Eigen's vectorised log, sin, cos)
  kReference,   // "reference": per bin in double through libm, the bytes before 2026-12-18
};

struct RadarSimParams {
  // Beam: a Gaussian main lobe across azimuth, plus a flat sidelobe pedestal.
  double beam_width_deg = 1.56;  // main-lobe FWHM
  int subrays_per_azimuth = 4;   // rays traced per azimuth step
  double azimuth_sidelobe_db = -67.4;
  double azimuth_sidelobe_halfwidth_deg = 8.0;
  // Range response: Gaussian amplitude PSF and exponentially decaying power sidelobes.
  double range_psf_sigma_m = 0.107;     // amplitude PSF of the complex field, in range
  double azimuth_psf_sigma_deg = 0.53;  // and across azimuths
  double range_sidelobe_db = -48.9;
  double range_sidelobe_decay_m = 0.27;
  // Radial streaks: a ray whose strongest return exceeds streak_threshold_db (power, re the
  // unit reflector at 1 m) is raised along its whole length by streak_db below that return.
  double streak_threshold_db = 15.0;
  double streak_db = -80.1;
  double interference_streak_prob = 0.003;  // per azimuth and frame
  double interference_streak_db = -72.0;
  // Propagation and scattering.
  double attenuation_ref_m = 25.5;  // power / (1 + (r / ref)^exponent)
  double attenuation_exponent = 1.41;
  double structure_reflectivity = 1.0;
  double structure_transmission = 0.142;  // power passing one map cell of structure
  double facet_sigma_db = 14.7;           // cell-to-cell spread of structure reflectivity
  double incidence_exponent = 3.49;       // reflectivity * |cos(incidence)|^exponent on edges
  double incidence_floor = 0.01;          // diffuse share that no angle removes
  double vegetation_reflectivity = 0.01;
  double vegetation_transmission = 0.85;
  double car_reflectivity = 3.0;
  double car_transmission = 0.05;
  double ground_clutter_db = -92.5;  // diffuse return of free space, per metre of range
  double speckle_looks = 1.0;        // 1: exponential power (fully developed speckle)
  SpeckleKernel speckle_kernel = SpeckleKernel::kVectorised;
  // Multipath: a copy of each ray's strong returns, further out.
  double ghost_db = -15.0;
  double ghost_extra_range_min_m = 2.0;
  double ghost_extra_range_max_m = 12.0;
  // Receiver: amplitude counts = sqrt(power) * 10^(gain_db / 20) + noise; output level =
  // round(20 log10(counts)) for counts >= 1 (else 0), clipped at saturation_level.
  double gain_db = 84.6;
  double noise_floor_db = -76.9;  // thermal noise power before the range PSF
  int saturation_level = 140;
  // The world differs from the map, edited once per sequence seed within edit_corridor_m of
  // the route.
  double edit_corridor_m = 60.0;
  double removed_structures_per_km = 4.0;
  double removed_radius_min_m = 2.0;
  double removed_radius_max_m = 8.0;
  double added_structures_per_km = 4.0;
  double added_size_min_m = 2.0;
  double added_size_max_m = 10.0;
  double vegetation_clumps_per_km = 6.0;
  double vegetation_radius_min_m = 1.5;
  double vegetation_radius_max_m = 5.0;
  double vegetation_fill = 0.15;
  // The vehicle is never inside a wall: occupied map cells within this distance of the route's
  // centre line (the GT poses joined in order) are not solid at radar height (overhead
  // structure, canopy, or things gone since mapping: the vehicle drove through them) and are
  // rendered as free space. 1 m, about the car's half width, from the training drive: on
  // oxford-sim-01 it takes the sweeps the odometry finds blinded from 73 to 13, and 1.5 or 2 m
  // take none more while freeing 60 % or 130 % more cells (datasets/README.md, "Route
  // clearance"). A sequence.json written before the key existed renders with 0
  // (sim_params_as_written).
  double route_clearance_m = 1.0;
  // Moving cars that no map holds, driving along the route in both directions.
  double traffic_per_km = 6.0;
  double car_length_m = 4.5;
  double car_width_m = 1.8;
  double car_speed_min_mps = 3.0;
  double car_speed_max_mps = 13.0;
  double lane_offset_m = 3.2;
  // Time.
  double frame_period_s = 0.25;
};

nlohmann::json to_json(const RadarSimParams& params);
// Keys absent from `json` keep their defaults; an unknown key, a wrong type or an
// out-of-range value throws base::InputError naming `source` and the key.
RadarSimParams sim_params_from_json(const nlohmann::json& json,
                                    const std::string& source = "sim_params");
RadarSimParams load_sim_params(const std::filesystem::path& path);
// sim_params_from_json for a sequence.json's own sim_params: a key that did not exist when the
// file was written takes the value that renders what was rendered then (route_clearance_m: 0),
// so an existing sequence keeps its bytes until it is built again.
RadarSimParams sim_params_as_written(const nlohmann::json& json, const std::string& source);
// The params with all world and traffic effects off (the map is the world): a diagnostic.
RadarSimParams without_world_changes(RadarSimParams params);

}  // namespace rall::sim
