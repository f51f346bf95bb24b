#include "rall/core/odometry/radar_odometry.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <optional>
#include <stdexcept>
#include <utility>

#include "rall/base/named_choices.hpp"
#include "rall/core/state_json.hpp"

namespace rall::core {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// SE(2) exponential of the twist (vx, vy, w) and its inverse: the motion at constant velocity.
Pose2 se2_exp(double vx, double vy, double w) {
  double a = 1.0, b = 0.5 * w;  // sin(w)/w and (1 - cos(w))/w, their series near 0
  if (std::abs(w) > 1e-6) {
    a = std::sin(w) / w;
    b = (1.0 - std::cos(w)) / w;
  }
  return {a * vx - b * vy, b * vx + a * vy, w};
}

Eigen::Vector3d se2_log(const Pose2& p) {
  const double w = p.theta;
  double a = 1.0, b = 0.5 * w;
  if (std::abs(w) > 1e-6) {
    a = std::sin(w) / w;
    b = (1.0 - std::cos(w)) / w;
  }
  const double det = a * a + b * b;  // inverse of [a -b; b a]
  return {(a * p.x + b * p.y) / det, (-b * p.x + a * p.y) / det, w};
}

// Each point moved to where it lies in the body frame at mid-sweep, the sensor moving by `step`
// per sweep at constant velocity. Rows are in time order, so the sweep fraction is the time.
std::vector<Eigen::Vector2d> deskew(const RadarFeatures& f, const Pose2& step, bool enabled) {
  if (!enabled) return f.points;
  const Eigen::Vector3d xi = se2_log(step);
  std::vector<Eigen::Vector2d> out(f.points.size());
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const double s = double(f.sweep_fraction[i]) - 0.5;
    const Pose2 at = se2_exp(s * xi.x(), s * xi.y(), s * xi.z());
    const Pose2 moved = compose(at, {f.points[i].x(), f.points[i].y(), 0.0});
    out[i] = {moved.x, moved.y};
  }
  return out;
}

std::vector<Eigen::Vector2d> to_frame(const std::vector<Eigen::Vector2d>& points,
                                      const Pose2& pose) {
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  std::vector<Eigen::Vector2d> out(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    out[i] = {c * points[i].x() - s * points[i].y() + pose.x,
              s * points[i].x() + c * points[i].y() + pose.y};
  return out;
}

// The covariance of between(a, b) from that of b (a held fixed): rotate x, y into a's frame.
Eigen::Matrix3d to_step_covariance(const Eigen::Matrix3d& cov_b, double theta_a) {
  Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
  j.topLeftCorner<2, 2>() << std::cos(theta_a), std::sin(theta_a), -std::sin(theta_a),
      std::cos(theta_a);
  return j * cov_b * j.transpose();
}

struct Keyframe {
  Pose2 pose;
  std::vector<Eigen::Vector2d> points;  // de-skewed, in the odometry frame
};

}  // namespace

struct RadarOdometry::State {
  int frames = 0;
  Pose2 pose;
  Pose2 velocity;          // the last step
  bool predicted = false;  // whether velocity is an estimate to start from
  // The last accepted step, the plausibility test's reference, and the steps rejected since.
  std::optional<Pose2> accepted;
  int rejected_run = 0;
  std::deque<Keyframe> keyframes;
  // The first sweep is stored before any motion is known; it is de-skewed with the first step.
  RadarFeatures first;
  bool first_pending = false;
  std::optional<IcpTarget> target;  // the keyframes' points; rebuilt when they change
  int target_points = 0;

  const IcpTarget& local_map(const IcpParams& params) {
    if (!target) {
      std::vector<Eigen::Vector2d> map;
      for (const Keyframe& k : keyframes) map.insert(map.end(), k.points.begin(), k.points.end());
      target_points = int(map.size());
      target.emplace(std::move(map), params);
    }
    return *target;
  }

  void add_keyframe(const std::vector<Eigen::Vector2d>& body_points, int max_keyframes) {
    keyframes.push_back({pose, to_frame(body_points, pose)});
    while (int(keyframes.size()) > max_keyframes) {
      keyframes.pop_front();
      first_pending = false;
    }
    target.reset();
  }
};

namespace {
const base::NamedChoices<OdometryStatus> kStatusNames = {
    {"first_frame", OdometryStatus::kFirstFrame},
    {"ok", OdometryStatus::kOk},
    {"not_converged", OdometryStatus::kNotConverged},
    {"failed", OdometryStatus::kFailed},
    {"degenerate", OdometryStatus::kDegenerate},
    {"implausible", OdometryStatus::kImplausible},
    {"no_scan", OdometryStatus::kNoScan}};
}  // namespace

const char* to_string(OdometryStatus status) {
  return base::name_in(kStatusNames, status).c_str();
}

OdometryStatus odometry_status_from_name(const std::string& name) {
  if (const OdometryStatus* s = base::value_in(kStatusNames, name)) return *s;
  throw std::invalid_argument("unknown odometry status '" + name + "'");
}

RadarOdometry::RadarOdometry(RadarOdometryParams params)
    : params_(std::move(params)), state_(std::make_unique<State>()) {
  validate(params_);
}

RadarOdometry::~RadarOdometry() = default;
RadarOdometry::RadarOdometry(RadarOdometry&&) noexcept = default;
RadarOdometry& RadarOdometry::operator=(RadarOdometry&&) noexcept = default;

Pose2 RadarOdometry::pose() const {
  return state_->pose;
}
int RadarOdometry::frames() const {
  return state_->frames;
}
void RadarOdometry::reset() {
  state_ = std::make_unique<State>();
}

nlohmann::json RadarOdometry::state() const {
  const State& st = *state_;
  nlohmann::json keyframes = nlohmann::json::array();
  for (const Keyframe& k : st.keyframes)
    keyframes.push_back({{"pose", pose_state(k.pose)}, {"points", points_state(k.points)}});
  return {{"frames", st.frames},
          {"pose", pose_state(st.pose)},
          {"velocity", pose_state(st.velocity)},
          {"predicted", st.predicted},
          {"keyframes", keyframes},
          {"first_points", points_state(st.first.points)},
          {"first_sweep_fraction", st.first.sweep_fraction},
          {"first_peaks", st.first.peaks},
          {"first_pending", st.first_pending},
          {"accepted", st.accepted ? pose_state(*st.accepted) : nlohmann::json(nullptr)},
          {"rejected_run", st.rejected_run}};
}

void RadarOdometry::restore(const nlohmann::json& j) {
  const std::string what = "odometry state";
  auto st = std::make_unique<State>();
  try {
    st->frames = j.at("frames").get<int>();
    st->pose = pose_from_state(j.at("pose"), what + " pose");
    st->velocity = pose_from_state(j.at("velocity"), what + " velocity");
    st->predicted = j.at("predicted").get<bool>();
    for (const nlohmann::json& k : j.at("keyframes"))
      st->keyframes.push_back({pose_from_state(k.at("pose"), what + " keyframe pose"),
                               points_from_state(k.at("points"), what + " keyframe points")});
    st->first.points = points_from_state(j.at("first_points"), what + " first_points");
    st->first.sweep_fraction =
        numbers_from_state<float>(j.at("first_sweep_fraction"), what + " first_sweep_fraction");
    st->first.peaks = j.at("first_peaks").get<int>();
    st->first_pending = j.at("first_pending").get<bool>();
    if (!j.at("accepted").is_null())
      st->accepted = pose_from_state(j.at("accepted"), what + " accepted");
    st->rejected_run = j.at("rejected_run").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(what + ": " + e.what());
  }
  if (st->frames > 0 && st->keyframes.empty())
    throw std::invalid_argument(what + ": frames without keyframes");
  state_ = std::move(st);
}

// ICP from each start (the prediction first), each with the points de-skewed by its own step;
// the non-degenerate result with the most inliers wins.
IcpResult RadarOdometry::best_start(const RadarFeatures& features, const std::vector<Pose2>& starts,
                                    std::vector<Eigen::Vector2d>& source) {
  State& st = *state_;
  const IcpTarget& target = st.local_map(params_.icp);
  IcpResult best;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    std::vector<Eigen::Vector2d> points = deskew(features, starts[i], params_.motion_compensation);
    IcpResult r = align(target, points, compose(st.pose, starts[i]), params_.icp);
    if (i == 0 || (!r.degenerate && (best.degenerate || r.inliers > best.inliers))) {
      best = r;
      source = std::move(points);
    }
  }
  return best;
}

void RadarOdometry::reject(OdometryStep& out, OdometryStatus status, const Pose2& prediction) {
  State& st = *state_;
  out.status = status;
  out.step = prediction;
  out.covariance = Eigen::Matrix3d::Zero();
  out.covariance.diagonal() << std::pow(params_.fallback_sigma_xy_m, 2),
      std::pow(params_.fallback_sigma_xy_m, 2), std::pow(params_.fallback_sigma_theta_rad, 2);
  st.pose = compose(st.pose, out.step);
  st.velocity = out.step;
  st.predicted = false;
  ++st.rejected_run;
}

void RadarOdometry::restart_if_left_behind(OdometryStep& out, const RadarFeatures& features,
                                           const Pose2& prediction) {
  State& st = *state_;
  const OdometryGuardParams& g = params_.guards;
  if (!g.enabled || g.restart_after_rejections == 0 ||
      st.rejected_run < g.restart_after_rejections ||
      !informative_scan(out.near_return_fraction, g))
    return;
  st.keyframes.clear();
  st.first_pending = false;
  st.add_keyframe(deskew(features, prediction, params_.motion_compensation),
                  params_.local_map_keyframes);
  out.keyframe = true;
  out.restarted = true;
}

OdometryStep RadarOdometry::bridge() {
  State& st = *state_;
  if (st.frames == 0) throw std::logic_error("RadarOdometry::bridge: no sweep yet");
  ++st.frames;
  OdometryStep out;
  reject(out, OdometryStatus::kNoScan, params_.constant_velocity ? st.velocity : Pose2{});
  return out;
}

OdometryStep RadarOdometry::process(const PolarScan& sweep) {
  const auto start = Clock::now();
  State& st = *state_;
  OdometryStep out;
  RadarFeatures features = extract_radar_features(sweep, params_.features);
  out.features = int(features.points.size());
  out.features_ms = ms_since(start);
  const auto icp_start = Clock::now();
  auto finish = [&] {
    out.icp_ms = ms_since(icp_start);
    out.total_ms = ms_since(start);
    return out;
  };

  out.near_return_fraction = near_return_fraction(sweep, params_.guards.near_range_m);
  if (++st.frames == 1) {
    st.add_keyframe(features.points, params_.local_map_keyframes);
    st.first = std::move(features);
    st.first_pending = params_.motion_compensation;
    out.keyframe = true;
    return finish();
  }

  const Pose2 prediction = params_.constant_velocity ? st.velocity : Pose2{};
  // Too few features cannot carry a match; a sweep blinded at the sensor is matched, and kept
  // only when the match is strong.
  if (params_.guards.enabled && out.features < params_.guards.min_features) {
    reject(out, OdometryStatus::kDegenerate, prediction);
    return finish();
  }
  std::vector<Pose2> starts{prediction};
  if (!st.predicted || !params_.constant_velocity) {
    const int n = int(std::floor(params_.search_range_m / params_.search_spacing_m + 1e-9));
    for (int k = 1; k <= n; ++k)
      for (double sign : {1.0, -1.0})
        starts.push_back(
            {prediction.x + sign * k * params_.search_spacing_m, prediction.y, prediction.theta});
  }
  std::vector<Eigen::Vector2d> source;
  IcpResult icp = best_start(features, starts, source);
  out.target_points = st.target_points;
  Pose2 step = between(st.pose, icp.transform);
  if (params_.motion_compensation && !icp.degenerate) {
    if (st.first_pending) {  // the first sweep moved as this one did
      Keyframe& first = st.keyframes.front();
      first.points = to_frame(deskew(st.first, step, true), first.pose);
      st.first_pending = false;
      st.target.reset();
    }
    // Once more with the points de-skewed by the estimate instead of the start.
    source = deskew(features, step, true);
    icp = align(st.local_map(params_.icp), source, icp.transform, params_.icp);
    step = between(st.pose, icp.transform);
  }
  out.icp_iterations = icp.iterations;
  out.correspondences = icp.correspondences;
  out.inliers = icp.inliers;

  const OdometryGuardParams& guards = params_.guards;
  const Eigen::Matrix3d step_covariance = to_step_covariance(icp.covariance, st.pose.theta);
  // The larger eigenvalue of the symmetric translation block.
  const double a = step_covariance(0, 0), b = step_covariance(0, 1), c = step_covariance(1, 1);
  const double step_sigma_m = std::sqrt(0.5 * (a + c) + std::hypot(0.5 * (a - c), b));
  const bool blinded = near_blinded(out.near_return_fraction, guards);
  if (guards.enabled &&
      (step_sigma_m > guards.max_step_sigma_m ||
       (blinded && icp.inliers < guards.near_blind_inlier_fraction * out.features))) {
    reject(out, OdometryStatus::kDegenerate, prediction);
    // A clear sweep whose match has no support (no pairs: the local map lies elsewhere) must
    // restart the map too, or every later match fails the same way (riverside-sim-01: 2066
    // frames degenerate after frame 140).
    restart_if_left_behind(out, features, prediction);
    return finish();
  }
  if (icp.degenerate || (guards.enabled && poor_match(icp.inliers, out.features, guards))) {
    reject(out, OdometryStatus::kFailed, prediction);
    restart_if_left_behind(out, features, prediction);
    return finish();
  }
  if (guards.enabled && st.accepted &&
      implausible_step(step, *st.accepted, st.rejected_run + 1, guards)) {
    reject(out, OdometryStatus::kImplausible, prediction);
    restart_if_left_behind(out, features, prediction);
    return finish();
  }
  out.status = icp.converged ? OdometryStatus::kOk : OdometryStatus::kNotConverged;
  out.step = step;
  out.covariance = step_covariance;
  st.pose = compose(st.pose, out.step);
  st.velocity = out.step;
  st.predicted = true;
  st.accepted = out.step;
  st.rejected_run = 0;

  const Pose2 from_key = between(st.keyframes.back().pose, st.pose);
  if (std::hypot(from_key.x, from_key.y) >= params_.keyframe_translation_m ||
      std::abs(from_key.theta) >= params_.keyframe_rotation_rad) {
    st.add_keyframe(source, params_.local_map_keyframes);
    out.keyframe = true;
  }
  return finish();
}

}  // namespace rall::core
