#include "rall/core/tracking/track_checkpoint.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/state_json.hpp"

namespace rall::core {

namespace {

nlohmann::json timing_state(const FrameTiming& t) {
  return {t.io_ms,     t.odometry_ms, t.inputs_ms, t.measurement_ms,
          t.filter_ms, t.search_ms,   t.wall_ms};
}

FrameTiming timing_from_state(const nlohmann::json& j, const std::string& what) {
  const std::vector<double> v = numbers_from_state<double>(j, what);
  if (v.size() != 7) throw std::invalid_argument(what + ": expected 7 numbers");
  FrameTiming t;
  t.io_ms = v[0];
  t.odometry_ms = v[1];
  t.inputs_ms = v[2];
  t.measurement_ms = v[3];
  t.filter_ms = v[4];
  t.search_ms = v[5];
  t.wall_ms = v[6];
  return t;
}

nlohmann::json diagnostics_state(const FrameDiagnostics& d) {
  return {d.status ? static_cast<int>(*d.status) : -1,
          d.features,
          d.inliers,
          d.near_return_fraction,
          d.scan_informative ? 1 : 0,
          d.process_sigma.x(),
          d.process_sigma.y(),
          d.process_sigma.z(),
          d.measured_std_m,
          d.ess};
}

FrameDiagnostics diagnostics_from_state(const nlohmann::json& j, const std::string& what) {
  const std::vector<double> v = numbers_from_state<double>(j, what);
  if (v.size() != 10) throw std::invalid_argument(what + ": expected 10 numbers");
  FrameDiagnostics d;
  const int status = static_cast<int>(v[0]);
  if (status < -1 || status >= kOdometryStatusCount)
    throw std::invalid_argument(what + ": unknown odometry status");
  if (status >= 0) d.status = static_cast<OdometryStatus>(status);
  d.features = static_cast<int>(v[1]);
  d.inliers = static_cast<int>(v[2]);
  d.near_return_fraction = v[3];
  d.scan_informative = v[4] != 0.0;
  d.process_sigma = {v[5], v[6], v[7]};
  d.measured_std_m = v[8];
  d.ess = v[9];
  return d;
}

nlohmann::json recovery_state(const RecoveryEvent& r) {
  return {{"declared_frame", r.declared_frame},
          {"frame", r.frame},
          {"trigger", r.trigger},
          {"before", pose_state(r.before)},
          {"after", pose_state(r.after)},
          {"subvolumes", r.subvolumes},
          {"accepted", r.accepted},
          {"embedding_distance", r.embedding_distance},
          {"prior_embedding_distance", r.prior_embedding_distance},
          {"searches", r.searches},
          {"confirm_offset_m", r.confirm_offset_m},
          {"confirm_offset_deg", r.confirm_offset_deg}};
}

RecoveryEvent recovery_from_state(const nlohmann::json& j, const std::string& what) {
  RecoveryEvent r;
  r.declared_frame = j.at("declared_frame").get<int>();
  r.frame = j.at("frame").get<int>();
  r.trigger = j.at("trigger").get<int>();
  r.before = pose_from_state(j.at("before"), what + " before");
  r.after = pose_from_state(j.at("after"), what + " after");
  r.subvolumes = j.at("subvolumes").get<int>();
  r.accepted = j.at("accepted").get<bool>();
  r.embedding_distance = j.at("embedding_distance").get<double>();
  r.prior_embedding_distance = j.at("prior_embedding_distance").get<double>();
  r.searches = j.at("searches").get<int>();
  r.confirm_offset_m = j.at("confirm_offset_m").get<double>();
  r.confirm_offset_deg = j.at("confirm_offset_deg").get<double>();
  return r;
}

template <typename T, typename F>
nlohmann::json array_of(const std::vector<T>& values, F state) {
  nlohmann::json j = nlohmann::json::array();
  for (const T& v : values) j.push_back(state(v));
  return j;
}

template <typename F>
auto vector_of(const nlohmann::json& j, const std::string& what, F from_state) {
  if (!j.is_array()) throw std::invalid_argument(what + ": expected an array");
  std::vector<decltype(from_state(j, what))> out;
  for (const nlohmann::json& v : j) out.push_back(from_state(v, what));
  return out;
}

}  // namespace

nlohmann::json to_json(const TrackCheckpoint& c) {
  const TrackRecord& r = c.record;
  return {{"next_frame", c.next_frame},
          {"estimates", array_of(r.estimates, pose_state)},
          {"gt", array_of(r.gt, pose_state)},
          {"covariances", array_of(r.covariances, matrix_state)},
          {"nis", r.nis},
          {"recoveries", array_of(r.recoveries, recovery_state)},
          {"timings", array_of(r.timings, timing_state)},
          {"diagnostics", array_of(r.diagnostics, diagnostics_state)},
          {"tracker", c.tracker},
          {"odometry", c.odometry},
          {"run", c.run}};
}

TrackCheckpoint track_checkpoint_from_json(const nlohmann::json& j, const std::string& source) {
  TrackCheckpoint c;
  try {
    c.next_frame = j.at("next_frame").get<int>();
    TrackRecord& r = c.record;
    r.estimates = vector_of(j.at("estimates"), source + " estimates", pose_from_state);
    r.gt = vector_of(j.at("gt"), source + " gt", pose_from_state);
    r.covariances = vector_of(j.at("covariances"), source + " covariances", matrix_from_state);
    r.nis = numbers_from_state<double>(j.at("nis"), source + " nis");
    r.recoveries = vector_of(j.at("recoveries"), source + " recoveries", recovery_from_state);
    r.timings = vector_of(j.at("timings"), source + " timings", timing_from_state);
    r.diagnostics = vector_of(j.at("diagnostics"), source + " diagnostics", diagnostics_from_state);
    c.tracker = j.at("tracker");
    c.odometry = j.at("odometry");
    c.run = j.at("run");
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  const std::size_t n = c.record.estimates.size();
  if (c.record.gt.size() != n || c.record.covariances.size() != n || c.record.timings.size() != n ||
      c.record.diagnostics.size() != n)
    throw std::invalid_argument(
        source + ": estimates, gt, covariances, timings and diagnostics differ in length");
  return c;
}

void write_track_checkpoint(const std::filesystem::path& path, const TrackCheckpoint& checkpoint) {
  const std::vector<std::uint8_t> bytes = nlohmann::json::to_cbor(to_json(checkpoint));
  base::write_text_atomically(path, std::string(bytes.begin(), bytes.end()));
}

TrackCheckpoint read_track_checkpoint(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) base::throw_input_error(path.string(), 0, "cannot be opened");
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                        std::istreambuf_iterator<char>());
  nlohmann::json j;
  try {  // without exceptions from_cbor still throws on a declared size beyond any memory
    j = nlohmann::json::from_cbor(bytes, true, false);
  } catch (const nlohmann::json::exception&) {
    j = nlohmann::json(nlohmann::json::value_t::discarded);
  }
  if (j.is_discarded()) base::throw_input_error(path.string(), 0, "is not a CBOR track checkpoint");
  try {
    return track_checkpoint_from_json(j, path.string());
  } catch (const std::invalid_argument& e) {
    base::throw_input_error(path.string(), 0, e.what());
  }
}

}  // namespace rall::core
