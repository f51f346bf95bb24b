#include "rall/core/tracking/pose_tracker.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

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
  lost_streak_ = 0;
}

void PoseTracker::kidnap(const Pose2& pose) {
  kf_.initialize(pose, kf_.covariance());
  if (params_.filter == TrackingFilter::kParticle) pf_.initialize(pose, params_.initial_covariance);
}

bool PoseTracker::lost(double nis, const OffsetMeasurement& m) const {
  const ModelConfig& c = model_->config();
  const double uniform_std = std::sqrt(uniform_grid_variance(c.offset_range_m, c.offset_steps));
  const double measured_std = std::sqrt(0.5 * (m.variance.x() + m.variance.y()));
  const bool uninformative =
      params_.lost_std_fraction < 1.0 && measured_std > params_.lost_std_fraction * uniform_std;
  return nis > params_.nis_bound || uninformative;
}

TrackerStep PoseTracker::process(const std::optional<Pose2>& odometry_step,
                                 const std::function<cv::Mat()>& scan_image) {
  TrackerStep out;
  const bool mcl = params_.filter == TrackingFilter::kParticle;
  auto t0 = Clock::now();
  if (odometry_step) {
    if (mcl)
      pf_.predict(*odometry_step, params_.step_covariance);
    else
      kf_.predict(*odometry_step, params_.step_covariance);
  }
  out.filter_ms = ms_since(t0);
  if (params_.filter != TrackingFilter::kOdometryOnly) {
    t0 = Clock::now();
    const Pose2 prior = mcl ? pf_.reference_pose() : kf_.mean();
    const cv::Mat scan = scan_image();
    const cv::Mat map = crop_(prior);
    out.inputs_ms = ms_since(t0);
    t0 = Clock::now();
    const OffsetMeasurement m = model_->measure(scan, map, prior);
    out.measurement_ms = ms_since(t0);
    t0 = Clock::now();
    if (mcl) {
      pf_.update(m.volume);
    } else {
      kf_.update(m.mean, m.variance);
      out.nis = kf_.last_nis();
      lost_streak_ = lost(*out.nis, m) ? lost_streak_ + 1 : 0;
    }
    out.filter_ms += ms_since(t0);
    ++frames_since_recovery_;
    if (!mcl && params_.recover && lost_streak_ >= params_.recovery_frames &&
        frames_since_recovery_ > params_.recovery_cooldown_frames) {
      t0 = Clock::now();
      const OffsetSearchResult found =
          search_offset(*model_, scan, crop_, kf_.mean(), params_.search);
      Eigen::Matrix3d restart = found.variance.asDiagonal();
      restart += params_.step_covariance;
      kf_.initialize(found.pose, restart);
      lost_streak_ = 0;
      frames_since_recovery_ = 0;
      out.recovered = true;
      out.search_ms = ms_since(t0);
    }
  }
  out.estimate = mcl ? pf_.mean() : kf_.mean();
  out.covariance = mcl ? pf_.covariance() : kf_.covariance();
  return out;
}

nlohmann::json PoseTracker::state() const {
  nlohmann::json j = {{"filter", tracking_filter_name(params_.filter)},
                      {"kalman", kf_.state()},
                      {"lost_streak", lost_streak_},
                      {"frames_since_recovery", frames_since_recovery_}};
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
    lost_streak_ = j.at("lost_streak").get<int>();
    frames_since_recovery_ = j.at("frames_since_recovery").get<int>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("tracker state: ") + e.what());
  }
}

}  // namespace rall::core
