#include "rall/core/filter/particle_filter.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "rall/base/random.hpp"
#include "rall/core/state_json.hpp"

namespace rall::core {
namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

void check_symmetric_finite(const Eigen::Matrix3d& c, const std::string& where) {
  if (!c.allFinite()) fail(where, "covariance is not finite");
  const double scale = std::max(1.0, c.cwiseAbs().maxCoeff());
  if ((c - c.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    fail(where, "covariance is not symmetric");
  }
}

// L with L Lᵀ = c; c must be positive definite.
Eigen::Matrix3d cholesky_factor(const Eigen::Matrix3d& c, const std::string& where) {
  check_symmetric_finite(c, where);
  const Eigen::LLT<Eigen::Matrix3d> llt(c);
  if (llt.info() != Eigen::Success) fail(where, "covariance is not positive definite");
  return llt.matrixL();
}

// S with S Sᵀ = c; c may be singular (an axis without noise), not indefinite.
Eigen::Matrix3d semidefinite_factor(const Eigen::Matrix3d& c, const std::string& where) {
  check_symmetric_finite(c, where);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c);
  const Eigen::Vector3d lambda = eig.eigenvalues();
  const double tolerance = 1e-12 * std::max(1.0, lambda.cwiseAbs().maxCoeff());
  if (eig.info() != Eigen::Success || lambda.minCoeff() < -tolerance) {
    fail(where, "covariance is not positive semi-definite");
  }
  return eig.eigenvectors() * lambda.cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

}  // namespace

ParticleFilter::ParticleFilter(const ParticleFilterParams& params)
    : params_(params), rng_(params.seed) {
  const std::string where = "ParticleFilterParams";
  if (params.particles < 1) fail(where, "particles must be at least 1");
  if (!(params.resample_ess_fraction > 0.0 && params.resample_ess_fraction <= 1.0)) {
    fail(where, "resample_ess_fraction must lie in (0, 1]");
  }
  if (!(std::isfinite(params.likelihood_floor) && params.likelihood_floor >= 0.0)) {
    fail(where, "likelihood_floor must be finite and >= 0");
  }
}

double ParticleFilter::uniform() {
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

double ParticleFilter::normal() {
  if (spare_normal_) {
    const double z = *spare_normal_;
    spare_normal_.reset();
    return z;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]: the log stays finite
  const auto [first, second] = base::box_muller(u1, uniform());
  spare_normal_ = second;
  return first;
}

Eigen::Vector3d ParticleFilter::gaussian(const Eigen::Matrix3d& factor) {
  Eigen::Vector3d z;
  for (int i = 0; i < 3; ++i) z[i] = normal();
  return factor * z;
}

void ParticleFilter::require_particles(const char* caller) const {
  if (particles_.empty()) {
    throw std::logic_error(std::string("ParticleFilter::") + caller +
                           ": call initialize or set_particles first");
  }
}

void ParticleFilter::initialize(const Pose2& mean, const Eigen::Matrix3d& covariance) {
  const std::string where = "ParticleFilter::initialize";
  if (!is_finite(mean)) fail(where, "mean is not finite");
  const Eigen::Matrix3d factor = cholesky_factor(covariance, where);
  const size_t n = static_cast<size_t>(params_.particles);
  particles_.resize(n);
  for (Pose2& p : particles_) {
    const Eigen::Vector3d e = gaussian(factor);
    p = {mean.x + e.x(), mean.y + e.y(), wrap_angle(mean.theta + e.z())};
  }
  weights_.assign(n, 1.0 / static_cast<double>(n));
}

void ParticleFilter::set_particles(std::vector<Pose2> particles, std::vector<double> weights) {
  const std::string where = "ParticleFilter::set_particles";
  if (particles.empty()) fail(where, "no particles");
  if (particles.size() != weights.size()) fail(where, "particles and weights differ in size");
  double sum = 0.0;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (!is_finite(particles[i])) fail(where, "particle " + std::to_string(i) + " not finite");
    if (!(std::isfinite(weights[i]) && weights[i] >= 0.0)) {
      fail(where, "weight " + std::to_string(i) + " is negative or not finite");
    }
    particles[i].theta = wrap_angle(particles[i].theta);
    sum += weights[i];
  }
  if (!(sum > 0.0 && std::isfinite(sum))) fail(where, "weights must have a finite positive sum");
  particles_ = std::move(particles);
  weights_ = std::move(weights);
  normalize_weights();
}

void ParticleFilter::predict(const Pose2& step, const Eigen::Matrix3d& step_covariance) {
  const std::string where = "ParticleFilter::predict";
  require_particles("predict");
  if (!is_finite(step)) fail(where, "step is not finite");
  const Eigen::Matrix3d factor = semidefinite_factor(step_covariance, where);
  for (Pose2& p : particles_) {
    const Eigen::Vector3d e = gaussian(factor);
    p = compose(p, {step.x + e.x(), step.y + e.y(), step.theta + e.z()});
  }
}

bool ParticleFilter::update(const OffsetVolume& volume) {
  require_particles("update");
  validate(volume);
  const double max = *std::max_element(volume.probability.begin(), volume.probability.end());
  if (!(max > 0.0)) fail("ParticleFilter::update", "volume has no positive probability");
  // The floor also applies inside the grid: a particle just inside must never score below one
  // just outside.
  const double floor = params_.likelihood_floor * max;
  for (size_t i = 0; i < particles_.size(); ++i) {
    const Pose2 d = boxminus(particles_[i], volume.at);
    weights_[i] *= std::max(interpolate(volume, d).value_or(0.0), floor);
  }
  normalize_weights();
  const double threshold = params_.resample_ess_fraction * static_cast<double>(particles_.size());
  ess_before_resampling_ = effective_sample_size();
  if (ess_before_resampling_ >= threshold) return false;
  resample_systematic();
  return true;
}

void ParticleFilter::normalize_weights() {
  double sum = 0.0;
  for (const double w : weights_) sum += w;
  const double n = static_cast<double>(weights_.size());
  if (!(sum > 0.0 && std::isfinite(sum))) {
    std::fill(weights_.begin(), weights_.end(), 1.0 / n);
    return;
  }
  for (double& w : weights_) w /= sum;
}

void ParticleFilter::resample_systematic() {
  const size_t n = particles_.size();
  double total = 0.0;
  for (const double w : weights_) total += w;
  // Positions (u + i) / n scaled by the exact total, so rounding never runs past the last one.
  const double spacing = total / static_cast<double>(n);
  double position = uniform() * spacing;
  double cumulative = weights_[0];
  size_t j = 0;
  std::vector<Pose2> resampled(n);
  for (size_t i = 0; i < n; ++i) {
    while (position >= cumulative && j + 1 < n) cumulative += weights_[++j];
    resampled[i] = particles_[j];
    position += spacing;
  }
  particles_ = std::move(resampled);
  weights_.assign(n, 1.0 / static_cast<double>(n));
}

Pose2 ParticleFilter::mean() const {
  require_particles("mean");
  double x = 0.0, y = 0.0, s = 0.0, c = 0.0;
  for (size_t i = 0; i < particles_.size(); ++i) {
    const double w = weights_[i];
    x += w * particles_[i].x;
    y += w * particles_[i].y;
    s += w * std::sin(particles_[i].theta);
    c += w * std::cos(particles_[i].theta);
  }
  return {x, y, wrap_angle(std::atan2(s, c))};
}

Eigen::Matrix3d ParticleFilter::covariance() const {
  const Pose2 m = mean();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < particles_.size(); ++i) {
    const Pose2& p = particles_[i];
    const Eigen::Vector3d r(p.x - m.x, p.y - m.y, wrap_angle(p.theta - m.theta));
    cov += weights_[i] * r * r.transpose();
  }
  return cov;
}

double ParticleFilter::effective_sample_size() const {
  require_particles("effective_sample_size");
  double sum_sq = 0.0;
  for (const double w : weights_) sum_sq += w * w;
  return 1.0 / sum_sq;
}

nlohmann::json ParticleFilter::state() const {
  std::ostringstream rng;
  rng << rng_;
  nlohmann::json particles = nlohmann::json::array();
  for (const Pose2& p : particles_) particles.push_back(pose_state(p));
  return {{"rng", rng.str()},
          {"spare_normal", spare_normal_ ? nlohmann::json(*spare_normal_) : nlohmann::json()},
          {"particles", particles},
          {"weights", weights_}};
}

void ParticleFilter::restore(const nlohmann::json& j) {
  const std::string what = "particle filter state";
  try {
    std::istringstream rng(j.at("rng").get<std::string>());
    std::mt19937_64 restored;
    if (!(rng >> restored)) fail(what, "the random stream cannot be read");
    std::vector<Pose2> particles;
    for (const nlohmann::json& p : j.at("particles"))
      particles.push_back(pose_from_state(p, what + " particle"));
    std::vector<double> weights = numbers_from_state<double>(j.at("weights"), what + " weights");
    if (weights.size() != particles.size()) fail(what, "as many weights as particles expected");
    rng_ = restored;
    spare_normal_.reset();
    if (!j.at("spare_normal").is_null()) spare_normal_ = j.at("spare_normal").get<double>();
    particles_ = std::move(particles);
    weights_ = std::move(weights);
  } catch (const nlohmann::json::exception& e) {
    fail(what, e.what());
  }
}

}  // namespace rall::core
