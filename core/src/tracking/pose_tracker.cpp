#include "rall/core/tracking/pose_tracker.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "rall/core/state_json.hpp"

namespace rall::core {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Variance of a uniform distribution over `steps` evenly spaced values on [-range, range].
double uniform_grid_variance(double range, int steps) {
  if (steps < 2) return 0.0;
  const double step = 2.0 * range / (steps - 1);
  double sum = 0;
  for (int i = 0; i < steps; ++i) sum += std::pow(-range + i * step, 2);
  return sum / steps;
}

}  // namespace

TrackingFilter tracking_filter_from_name(const std::string& name) {
  if (name == "kf") return TrackingFilter::kKalman;
  if (name == "mcl") return TrackingFilter::kParticle;
  if (name == "ro") return TrackingFilter::kOdometryOnly;
  throw std::invalid_argument("tracker filter must be kf, mcl or ro, got '" + name + "'");
}

double default_lost_std_fraction(MeasurementKind kind) {
  return kind == MeasurementKind::kMad ? 1.0 : 0.85;
}

const base::NamedChoices<ProcessNoise>& process_noises() {
  static const base::NamedChoices<ProcessNoise> table = {{"odometry", ProcessNoise::kOdometry},
                                                         {"fixed", ProcessNoise::kFixed}};
  return table;
}

const char* process_noise_name(ProcessNoise noise) {
  return base::name_in(process_noises(), noise).c_str();
}

const base::NamedChoices<LostTrigger>& lost_triggers() {
  static const base::NamedChoices<LostTrigger> table = {
      {"nis", LostTrigger::kNis},
      {"flat_measurement", LostTrigger::kFlatMeasurement},
      {"rejected_odometry", LostTrigger::kRejectedOdometry},
      {"ess_collapse", LostTrigger::kEssCollapse}};
  return table;
}

const char* lost_trigger_name(LostTrigger trigger) {
  return base::name_in(lost_triggers(), trigger).c_str();
}

std::string tracking_filter_name(TrackingFilter filter) {
  switch (filter) {
    case TrackingFilter::kKalman:
      return "kf";
    case TrackingFilter::kParticle:
      return "mcl";
    case TrackingFilter::kOdometryOnly:
      return "ro";
  }
  throw std::invalid_argument("unknown tracking filter");
}

PoseTracker::PoseTracker(const PoseTrackerParams& params, MeasurementModel* model, MapCropFn crop)
    : params_(params), model_(model), crop_(std::move(crop)), pf_(params.particles) {
  if (params_.filter != TrackingFilter::kOdometryOnly && (!model_ || !crop_))
    throw std::invalid_argument("tracker: filter " + tracking_filter_name(params_.filter) +
                                " needs a measurement model and a map");
}

void PoseTracker::initialize(const Pose2& pose) {
  kf_.initialize(pose, params_.initial_covariance);
  if (params_.filter == TrackingFilter::kParticle) pf_.initialize(pose, params_.initial_covariance);
  nis_streak_ = flat_streak_ = rejected_streak_ = ess_streak_ = 0;
  pending_.reset();
  candidate_.reset();
}

void PoseTracker::kidnap(const Pose2& pose) {
  kf_.initialize(pose, kf_.covariance());
  if (params_.filter == TrackingFilter::kParticle) pf_.initialize(pose, params_.initial_covariance);
}

Eigen::Matrix3d PoseTracker::process_noise(const OdometryInput& odometry) const {
  if (params_.process_noise == ProcessNoise::kFixed || !odometry.covariance)
    return params_.step_covariance;
  Eigen::Matrix3d q = *odometry.covariance;
  for (int k = 0; k < 3; ++k) q(k, k) = std::max(q(k, k), params_.step_covariance(k, k));
  return q;
}

void PoseTracker::measure(const cv::Mat& scan, TrackerStep& out) {
  const bool mcl = params_.filter == TrackingFilter::kParticle;
  auto t0 = Clock::now();
  const Pose2 prior = mcl ? pf_.reference_pose() : kf_.mean();
  const cv::Mat map = crop_(prior);
  out.inputs_ms += ms_since(t0);
  t0 = Clock::now();
  const OffsetMeasurement m = model_->measure(scan, map, prior);
  out.measurement_ms = ms_since(t0);
  t0 = Clock::now();
  if (mcl) {
    pf_.update(m.volume);
    out.ess = pf_.ess_before_resampling();
    const bool collapsed = *out.ess < params_.ess_collapse_fraction * pf_.particles().size();
    ess_streak_ = collapsed ? ess_streak_ + 1 : 0;
  } else {
    kf_.update(m.mean, m.variance);
    out.nis = kf_.last_nis();
    nis_streak_ = *out.nis > params_.nis_bound ? nis_streak_ + 1 : 0;
  }
  out.filter_ms += ms_since(t0);
  const ModelConfig& c = model_->config();
  const double uniform_std = std::sqrt(uniform_grid_variance(c.offset_range_m, c.offset_steps));
  out.measured_std_m = std::sqrt(0.5 * (m.variance.x() + m.variance.y()));
  const bool flat = params_.lost_std_fraction < 1.0 &&
                    *out.measured_std_m > params_.lost_std_fraction * uniform_std;
  flat_streak_ = flat ? flat_streak_ + 1 : 0;
}

std::optional<LostTrigger> PoseTracker::lost_trigger() const {
  const bool mcl = params_.filter == TrackingFilter::kParticle;
  if (!mcl && nis_streak_ >= params_.recovery_frames) return LostTrigger::kNis;
  if (flat_streak_ >= params_.flat_frames) return LostTrigger::kFlatMeasurement;
  if (params_.rejected_odometry_frames > 0 && rejected_streak_ >= params_.rejected_odometry_frames)
    return LostTrigger::kRejectedOdometry;
  if (mcl && ess_streak_ >= params_.recovery_frames) return LostTrigger::kEssCollapse;
  return std::nullopt;
}

Pose2 PoseTracker::mean() const {
  return params_.filter == TrackingFilter::kParticle ? pf_.mean() : kf_.mean();
}

void PoseTracker::recover(const cv::Mat& scan, TrackerStep& out) {
  const auto t0 = Clock::now();
  const Pose2 estimate = mean();
  const OffsetSearchResult found = search_offset(*model_, scan, crop_, estimate, params_.search);
  out.search_ms = ms_since(t0);
  const bool beats_prediction = found.embedding_distance <=
                                (1.0 - params_.recovery_min_gain) * found.prior_embedding_distance;
  RecoveryOutcome r;
  r.trigger = *pending_;
  r.frames_waited = waited_;
  r.before = estimate;
  r.subvolumes = found.subvolumes;
  r.accepted = beats_prediction;
  r.embedding_distance = found.embedding_distance;
  r.prior_embedding_distance = found.prior_embedding_distance;
  if (candidate_) {
    const Pose2 carried = compose(candidate_->pose, between(candidate_->at, estimate));
    r.searches = 2;
    r.embedding_distance = candidate_->embedding_distance;
    r.prior_embedding_distance = candidate_->prior_embedding_distance;
    r.confirm_offset_m = std::hypot(found.pose.x - carried.x, found.pose.y - carried.y);
    r.confirm_offset_deg = std::abs(wrap_angle(found.pose.theta - carried.theta)) * 180.0 / M_PI;
    r.accepted = beats_prediction && r.confirm_offset_m <= params_.confirm_radius_m &&
                 r.confirm_offset_deg <= params_.confirm_deg;
  } else if (beats_prediction && params_.confirm_recovery) {
    candidate_ =
        Candidate{found.pose, estimate, found.embedding_distance, found.prior_embedding_distance};
    ++waited_;
    return;
  }
  if (r.accepted) {
    Eigen::Matrix3d restart = found.variance.asDiagonal();
    restart += params_.step_covariance;
    if (params_.filter == TrackingFilter::kParticle)
      pf_.initialize(found.pose, restart);
    else
      kf_.initialize(found.pose, restart);
  }
  r.after = mean();
  nis_streak_ = flat_streak_ = rejected_streak_ = ess_streak_ = 0;
  pending_.reset();
  candidate_.reset();
  waited_ = 0;
  frames_since_recovery_ = 0;
  out.recovery = r;
}

TrackerStep PoseTracker::process(const FrameInput& in, const std::function<cv::Mat()>& scan_image) {
  TrackerStep out;
  const bool mcl = params_.filter == TrackingFilter::kParticle;
  auto t0 = Clock::now();
  if (in.odometry) {
    const Eigen::Matrix3d q = process_noise(*in.odometry);
    out.process_sigma = q.diagonal().cwiseSqrt();
    if (mcl)
      pf_.predict(in.odometry->step, q);
    else
      kf_.predict(in.odometry->step, q);
    rejected_streak_ = in.odometry->rejected ? rejected_streak_ + 1 : 0;
  }
  out.filter_ms = ms_since(t0);
  if (params_.filter != TrackingFilter::kOdometryOnly) {
    cv::Mat scan;
    if (in.scan_available && in.scan_measurable) {
      t0 = Clock::now();
      scan = scan_image();
      out.inputs_ms = ms_since(t0);
      measure(scan, out);
    }
    ++frames_since_recovery_;
    if (params_.recover && !pending_ && frames_since_recovery_ > params_.recovery_cooldown_frames) {
      pending_ = lost_trigger();
      waited_ = 0;
      out.declared_lost = pending_;
    }
    if (pending_ && in.scan_available && in.scan_informative)
      recover(scan, out);
    else if (pending_)
      ++waited_;
  }
  out.estimate = mean();
  out.covariance = mcl ? pf_.covariance() : kf_.covariance();
  return out;
}

TrackerStep PoseTracker::process(const std::optional<Pose2>& odometry_step,
                                 const std::function<cv::Mat()>& scan_image) {
  FrameInput in;
  if (odometry_step) in.odometry = OdometryInput{*odometry_step, std::nullopt, false};
  return process(in, scan_image);
}

nlohmann::json PoseTracker::state() const {
  nlohmann::json j = {
      {"filter", tracking_filter_name(params_.filter)},
      {"kalman", kf_.state()},
      {"streaks", {nis_streak_, flat_streak_, rejected_streak_, ess_streak_}},
      {"pending", pending_ ? nlohmann::json(static_cast<int>(*pending_)) : nlohmann::json(nullptr)},
      {"waited", waited_},
      {"frames_since_recovery", frames_since_recovery_},
      {"candidate", nullptr}};
  if (candidate_)
    j["candidate"] = {{"pose", pose_state(candidate_->pose)},
                      {"at", pose_state(candidate_->at)},
                      {"embedding_distance", candidate_->embedding_distance},
                      {"prior_embedding_distance", candidate_->prior_embedding_distance}};
  if (params_.filter == TrackingFilter::kParticle) j["particles"] = pf_.state();
  return j;
}

void PoseTracker::restore(const nlohmann::json& j) {
  try {
    if (j.at("filter").get<std::string>() != tracking_filter_name(params_.filter))
      throw std::invalid_argument("tracker state: saved for filter " +
                                  j.at("filter").get<std::string>() + ", this tracker runs " +
                                  tracking_filter_name(params_.filter));
    kf_.restore(j.at("kalman"));
    if (params_.filter == TrackingFilter::kParticle) pf_.restore(j.at("particles"));
    const std::vector<int> streaks = j.at("streaks").get<std::vector<int>>();
    if (streaks.size() != 4) throw std::invalid_argument("tracker state: streaks: expected 4");
    nis_streak_ = streaks[0];
    flat_streak_ = streaks[1];
    rejected_streak_ = streaks[2];
    ess_streak_ = streaks[3];
    pending_.reset();
    if (!j.at("pending").is_null()) {
      const int p = j.at("pending").get<int>();
      if (p < 0 || p > static_cast<int>(LostTrigger::kEssCollapse))
        throw std::invalid_argument("tracker state: pending: unknown trigger");
      pending_ = static_cast<LostTrigger>(p);
    }
    waited_ = j.at("waited").get<int>();
    frames_since_recovery_ = j.at("frames_since_recovery").get<int>();
    candidate_.reset();
    if (const nlohmann::json& c = j.at("candidate"); !c.is_null())
      candidate_ = Candidate{pose_from_state(c.at("pose"), "tracker state: candidate pose"),
                             pose_from_state(c.at("at"), "tracker state: candidate at"),
                             c.at("embedding_distance").get<double>(),
                             c.at("prior_embedding_distance").get<double>()};
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("tracker state: ") + e.what());
  }
}

}  // namespace rall::core
