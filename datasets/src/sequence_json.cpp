// sequence.json in and out.
#include <fstream>
#include <vector>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/base/json_reader.hpp"
#include "rall/datasets/sequence.hpp"

namespace rall::datasets {

namespace {

using base::Presence;

const std::vector<std::string> kSensors = {"cts350x", "cir204h"};

// A count or frame index: whole and not negative.
void read_count(base::JsonObjectReader& r, const std::string& key, int& out, Presence presence) {
  if (r.read(key, out, presence) && out < 0) r.fail(key, "must be an integer >= 0");
}

}  // namespace

nlohmann::json to_json(const SequenceDescription& d) {
  nlohmann::json j = {{"name", d.name},
                      {"layout", name_of(d.layout)},
                      {"sensor", d.sensor},
                      {"range_res_m", d.range_res_m},
                      {"azimuth_ccw", d.azimuth_ccw},
                      {"map", d.map},
                      {"gt_file", d.gt_file},
                      {"gt_format", name_of(d.gt_format)},
                      {"odom_file", d.odom_file},
                      {"odom_format", name_of(d.odom_format)},
                      {"first_frame", d.first_frame},
                      {"num_frames", d.num_frames},
                      {"radar_source", name_of(d.radar_source)},
                      {"gt_to_map", {d.gt_to_map.x, d.gt_to_map.y, d.gt_to_map.theta}}};
  if (d.utm_origin_m) j["utm_origin_m"] = *d.utm_origin_m;
  if (d.sim_seed) j["sim_seed"] = *d.sim_seed;
  if (d.sim_params) j["sim_params"] = *d.sim_params;
  if (!d.data_dir.empty()) j["data_dir"] = d.data_dir;
  if (!d.sim_vegetation.empty()) j["sim_vegetation"] = d.sim_vegetation;
  if (!d.radar_dir.empty()) j["radar_dir"] = d.radar_dir;
  if (!d.sim_route.empty()) {
    j["sim_route"] = d.sim_route;
    j["sim_route_first"] = d.sim_route_first;
  }
  return j;
}

SequenceDescription sequence_description_from_json(const nlohmann::json& j,
                                                   const std::string& source) {
  base::JsonObjectReader r(j, source);
  constexpr Presence kRequired = Presence::kRequired;
  SequenceDescription d;
  r.read("name", d.name, kRequired);
  r.read_choice("layout", d.layout, sequence_layouts(), kRequired);
  r.read_choice("sensor", d.sensor, kSensors, kRequired);
  r.read("range_res_m", d.range_res_m, kRequired);
  if (!(d.range_res_m > 0.0)) r.fail("range_res_m", "must be > 0");
  r.read("azimuth_ccw", d.azimuth_ccw, kRequired);
  r.read("map", d.map, kRequired);
  r.read("gt_file", d.gt_file, kRequired);
  r.read_choice("gt_format", d.gt_format, gt_formats(), kRequired);
  r.read("odom_file", d.odom_file);
  r.read_choice("odom_format", d.odom_format, odom_formats());
  if (d.odom_file.empty() != (d.odom_format == OdomFormat::kNone))
    r.fail("odom_format", "odom_file and odom_format go together");
  read_count(r, "first_frame", d.first_frame, kRequired);
  read_count(r, "num_frames", d.num_frames, kRequired);
  r.read_choice("radar_source", d.radar_source, radar_sources(), kRequired);
  std::vector<double> v;
  if (r.read_numbers("gt_to_map", 3, v)) d.gt_to_map = {v[0], v[1], v[2]};
  if (r.read_numbers("utm_origin_m", 2, v)) d.utm_origin_m = std::array<double, 2>{v[0], v[1]};
  uint64_t seed = 0;
  if (r.read("sim_seed", seed)) d.sim_seed = seed;
  if (const nlohmann::json* params = r.child("sim_params")) {
    if (!params->is_object()) r.fail("sim_params", "must be an object");
    d.sim_params = *params;
  }
  r.read("sim_route", d.sim_route);
  read_count(r, "sim_route_first", d.sim_route_first, Presence::kOptional);
  r.read("data_dir", d.data_dir);
  r.read("sim_vegetation", d.sim_vegetation);
  r.read("radar_dir", d.radar_dir);
  if (!d.radar_dir.empty() && d.layout != SequenceLayout::kRelease)
    r.fail("radar_dir", "only the release layout has a folder of cartesian images");
  if (d.radar_source == RadarSource::kSimulated && (!d.sim_seed || !d.sim_params))
    r.fail("radar_source", "simulated data must carry sim_seed and sim_params");
  if (d.radar_source == RadarSource::kReal && (d.sim_seed || d.sim_params))
    r.fail("radar_source", "real data cannot carry sim_seed or sim_params");
  r.reject_unknown();
  return d;
}

SequenceDescription read_sequence_json(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    base::throw_input_error(path.string(), 0,
                            "cannot open (a sequence folder needs sequence.json)");
  return sequence_description_from_json(base::read_json_file(path), path.string());
}

namespace {

// An absolute path written relative to the sequence's folder, which the reader resolves it
// against: a tree copied or cloned whole keeps working, and the file names no machine's folders.
std::string relative_to(const std::filesystem::path& dir, const std::string& file) {
  if (file.empty() || !std::filesystem::path(file).is_absolute()) return file;
  std::error_code ec;
  const std::filesystem::path rel =
      std::filesystem::relative(file, std::filesystem::absolute(dir), ec);
  return ec || rel.empty() ? file : rel.generic_string();
}

}  // namespace

void write_sequence_json(const std::filesystem::path& path, const SequenceDescription& d) {
  SequenceDescription written = d;
  const std::filesystem::path dir = path.parent_path().empty() ? "." : path.parent_path();
  for (std::string* file : {&written.map, &written.data_dir, &written.sim_vegetation})
    *file = relative_to(dir, *file);
  base::write_text_atomically(path, to_json(written).dump(2) + "\n");
}

core::RadarSensor sensor_of(const SequenceDescription& d) {
  core::RadarSensor s =
      d.sensor == "cir204h" ? core::cir204h(d.range_res_m) : core::cts350x(d.range_res_m);
  s.azimuth_ccw = d.azimuth_ccw;
  return s;
}

}  // namespace rall::datasets
