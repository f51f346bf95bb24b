// sequence.json in and out.
#include <fstream>
#include <set>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/datasets/sequence.hpp"

namespace rall::datasets {

namespace {

const std::set<std::string> kLayouts = {"robotcar", "mulran", "release"};
const std::set<std::string> kSensors = {"cts350x", "cir204h"};
const std::set<std::string> kGtFormats = {"rall", "robotcar-radar-odometry", "mulran-global-pose"};
const std::set<std::string> kOdomFormats = {"", "rall-rel"};
const std::set<std::string> kSources = {"real", "simulated"};

class Reader {
 public:
  Reader(const nlohmann::json& j, std::string source) : j_(j), source_(std::move(source)) {
    if (!j.is_object()) fail("", "expected a JSON object");
  }
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    base::throw_input_error(source_, 0, (key.empty() ? "" : "key '" + key + "': ") + what);
  }
  const nlohmann::json* find(const std::string& key, bool required) {
    seen_.insert(key);
    const auto it = j_.find(key);
    if (it == j_.end()) {
      if (required) fail(key, "missing");
      return nullptr;
    }
    return &*it;
  }
  void text(const std::string& key, std::string& out, bool required,
            const std::set<std::string>* allowed = nullptr) {
    const nlohmann::json* v = find(key, required);
    if (!v) return;
    if (!v->is_string()) fail(key, "must be a string");
    out = v->get<std::string>();
    if (allowed && !allowed->count(out)) {
      std::string list;
      for (const auto& a : *allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
      fail(key, "\"" + out + "\" is not one of " + list);
    }
  }
  void number(const std::string& key, double& out, bool required) {
    const nlohmann::json* v = find(key, required);
    if (!v) return;
    if (!v->is_number()) fail(key, "must be a number");
    out = v->get<double>();
  }
  void integer(const std::string& key, int& out, bool required) {
    const nlohmann::json* v = find(key, required);
    if (!v) return;
    if (!v->is_number_integer() || v->get<long long>() < 0) fail(key, "must be an integer >= 0");
    out = v->get<int>();
  }
  void flag(const std::string& key, bool& out, bool required) {
    const nlohmann::json* v = find(key, required);
    if (!v) return;
    if (!v->is_boolean()) fail(key, "must be true or false");
    out = v->get<bool>();
  }
  std::vector<double> numbers(const std::string& key, std::size_t n) {
    const nlohmann::json* v = find(key, false);
    if (!v) return {};
    if (!v->is_array() || v->size() != n)
      fail(key, "must be an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (const auto& x : *v) {
      if (!x.is_number()) fail(key, "must hold numbers only");
      out.push_back(x.get<double>());
    }
    return out;
  }
  void reject_unknown() const {
    for (const auto& [key, value] : j_.items())
      if (!seen_.count(key)) fail(key, "unknown key");
  }

 private:
  const nlohmann::json& j_;
  std::string source_;
  std::set<std::string> seen_;
};

}  // namespace

nlohmann::json to_json(const SequenceDescription& d) {
  nlohmann::json j = {{"name", d.name},
                      {"layout", d.layout},
                      {"sensor", d.sensor},
                      {"range_res_m", d.range_res_m},
                      {"azimuth_ccw", d.azimuth_ccw},
                      {"map", d.map},
                      {"gt_file", d.gt_file},
                      {"gt_format", d.gt_format},
                      {"odom_file", d.odom_file},
                      {"odom_format", d.odom_format},
                      {"first_frame", d.first_frame},
                      {"num_frames", d.num_frames},
                      {"radar_source", d.radar_source},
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
  Reader r(j, source);
  SequenceDescription d;
  r.text("name", d.name, true);
  r.text("layout", d.layout, true, &kLayouts);
  r.text("sensor", d.sensor, true, &kSensors);
  r.number("range_res_m", d.range_res_m, true);
  if (!(d.range_res_m > 0.0)) r.fail("range_res_m", "must be > 0");
  r.flag("azimuth_ccw", d.azimuth_ccw, true);
  r.text("map", d.map, true);
  r.text("gt_file", d.gt_file, true);
  r.text("gt_format", d.gt_format, true, &kGtFormats);
  r.text("odom_file", d.odom_file, false);
  r.text("odom_format", d.odom_format, false, &kOdomFormats);
  if (d.odom_file.empty() != d.odom_format.empty())
    r.fail("odom_format", "odom_file and odom_format go together");
  r.integer("first_frame", d.first_frame, true);
  r.integer("num_frames", d.num_frames, true);
  r.text("radar_source", d.radar_source, true, &kSources);
  if (const auto v = r.numbers("gt_to_map", 3); !v.empty()) d.gt_to_map = {v[0], v[1], v[2]};
  if (const auto v = r.numbers("utm_origin_m", 2); !v.empty())
    d.utm_origin_m = std::array<double, 2>{v[0], v[1]};
  if (const nlohmann::json* v = r.find("sim_seed", false)) {
    if (!v->is_number_integer() || v->get<long long>() < 0)
      r.fail("sim_seed", "must be an integer >= 0");
    d.sim_seed = v->get<uint64_t>();
  }
  if (const nlohmann::json* v = r.find("sim_params", false)) {
    if (!v->is_object()) r.fail("sim_params", "must be an object");
    d.sim_params = *v;
  }
  r.text("sim_route", d.sim_route, false);
  r.integer("sim_route_first", d.sim_route_first, false);
  r.text("data_dir", d.data_dir, false);
  r.text("sim_vegetation", d.sim_vegetation, false);
  r.text("radar_dir", d.radar_dir, false);
  if (!d.radar_dir.empty() && d.layout != "release")
    r.fail("radar_dir", "only the release layout has a folder of cartesian images");
  if (d.radar_source == "simulated" && (!d.sim_seed || !d.sim_params))
    r.fail("radar_source", "simulated data must carry sim_seed and sim_params");
  if (d.radar_source == "real" && (d.sim_seed || d.sim_params))
    r.fail("radar_source", "real data cannot carry sim_seed or sim_params");
  r.reject_unknown();
  return d;
}

SequenceDescription read_sequence_json(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    base::throw_input_error(path.string(), 0,
                            "cannot open (a sequence folder needs sequence.json)");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    base::throw_input_error(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
  return sequence_description_from_json(j, path.string());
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
