#pragma once
// Monte Carlo localization (the paper's MCL(F) baseline): a particle filter driven by odometry
// whose likelihood is the learned measurement model's probability volume over pose offsets.
//
// Per frame: predict(step) moves every particle by the odometry step plus its own noise;
// reference_pose() says where the measurement model should score its offset grid; update()
// weights each particle by that grid's probability at the particle's offset from the reference
// (Eq. 1: particle = reference ⊞ d) and resamples when the weights degenerate.
//
// Everything random comes from one seeded std::mt19937_64 through the filter's own uniform and
// Box-Muller normal, so a seed gives the same particles with any standard library.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "rall/core/pose2.hpp"
#include "rall/core/tracking/offset_volume.hpp"

namespace rall::core {

struct ParticleFilterParams {
  int particles = 500;
  double resample_ess_fraction = 0.5;  // systematic resampling when ESS < fraction * N
  // Likelihood floor relative to the volume's maximum: what a particle off the candidate grid
  // (or on a grid cell of negligible probability) scores, so it is not killed outright.
  double likelihood_floor = 1e-6;
  uint64_t seed = 1;
};

class ParticleFilter {
 public:
  // Throws std::invalid_argument on particles < 1, fraction outside (0, 1], floor < 0.
  explicit ParticleFilter(const ParticleFilterParams& params);

  // params.particles Gaussian samples of (x, y, theta), equal weights. The covariance must be
  // symmetric positive definite.
  void initialize(const Pose2& mean, const Eigen::Matrix3d& covariance);
  // Replaces the particle set (any non-empty size, kept from then on). Weights must be
  // finite, non-negative with a positive sum; they are normalised.
  void set_particles(std::vector<Pose2> particles, std::vector<double> weights);

  // Odometry step in the previous body frame (x' = x ⊕ u), each particle's u perturbed by its
  // own draw from N(0, step_covariance) on (dx, dy, dtheta). The covariance must be symmetric
  // positive semi-definite (zero gives exact composition).
  void predict(const Pose2& step, const Eigen::Matrix3d& step_covariance);

  // Where to compute the next volume: the weighted mean pose.
  Pose2 reference_pose() const { return mean(); }

  // Multiplies each weight by the volume's probability at d = boxminus(particle, volume.at)
  // (trilinear, at least likelihood_floor * max), normalises, and resamples systematically
  // when ESS < fraction * N. Weights that all vanish are reset to uniform. Returns whether it
  // resampled.
  bool update(const OffsetVolume& volume);

  Pose2 mean() const;                    // weighted; circular mean of theta
  Eigen::Matrix3d covariance() const;    // weighted, about mean(), theta residuals wrapped
  double effective_sample_size() const;  // 1 / sum w^2 over normalised weights
  // The last update's, after weighting and before any resampling (a collapse shows there).
  double ess_before_resampling() const { return ess_before_resampling_; }

  const std::vector<Pose2>& particles() const { return particles_; }
  const std::vector<double>& weights() const { return weights_; }

  // Particles, weights and the random stream's position, for checkpoints (bit-exact);
  // restore throws std::invalid_argument on a malformed state.
  nlohmann::json state() const;
  void restore(const nlohmann::json& state);

 private:
  double uniform();  // [0, 1), 53 random bits
  double normal();   // N(0, 1), Box-Muller
  Eigen::Vector3d gaussian(const Eigen::Matrix3d& factor);
  void require_particles(const char* caller) const;
  void normalize_weights();
  void resample_systematic();

  ParticleFilterParams params_;
  std::mt19937_64 rng_;
  std::optional<double> spare_normal_;
  std::vector<Pose2> particles_;
  std::vector<double> weights_;
  double ess_before_resampling_ = 0.0;
};

}  // namespace rall::core
