#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "particle_fixtures.hpp"
#include "rall/core/filter/particle_filter.hpp"
#include "rall/core/pose2.hpp"

namespace rall::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

using namespace rall::core::test;

// Aggressive enough that a test's update never resamples.
ParticleFilterParams never_resample(int particles) {
  ParticleFilterParams p;
  p.particles = particles;
  p.resample_ess_fraction = 1e-9;
  return p;
}

TEST(ParticleFilter, InitializeMatchesMeanAndCovariance) {
  ParticleFilterParams params;
  params.particles = 20000;
  ParticleFilter pf(params);
  const Pose2 mean{3.0, -2.0, 0.5};
  Eigen::Matrix3d cov;
  cov << 0.5, 0.2, 0.01, 0.2, 0.3, -0.005, 0.01, -0.005, 0.004;
  pf.initialize(mean, cov);

  ASSERT_EQ(pf.particles().size(), 20000u);
  for (const double w : pf.weights()) ASSERT_DOUBLE_EQ(w, 1.0 / 20000);
  EXPECT_NEAR(pf.effective_sample_size(), 20000.0, 1e-6);
  const Pose2 m = pf.mean();
  // Standard error of the mean is sigma / sqrt(N): 0.005 m and 0.00045 rad here.
  EXPECT_NEAR(m.x, mean.x, 0.02);
  EXPECT_NEAR(m.y, mean.y, 0.02);
  EXPECT_NEAR(m.theta, mean.theta, 0.002);
  const Eigen::Matrix3d c = pf.covariance();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // Standard error of a sample covariance entry is about sigma_i sigma_j sqrt(2 / N).
      EXPECT_NEAR(c(i, j), cov(i, j), 0.05 * std::sqrt(cov(i, i) * cov(j, j))) << i << "," << j;
    }
  }
}

TEST(ParticleFilter, SameSeedSameParticlesOtherSeedOthers) {
  ParticleFilterParams params;
  params.particles = 50;
  ParticleFilter a(params), b(params);
  params.seed = 2;
  ParticleFilter c(params);
  for (ParticleFilter* pf : {&a, &b, &c}) pf->initialize({1, 2, 3}, diagonal(1, 1, 0.1));
  EXPECT_EQ(a.particles()[7].x, b.particles()[7].x);
  EXPECT_NE(a.particles()[7].x, c.particles()[7].x);
}

TEST(ParticleFilter, PredictWithoutNoiseComposesEveryParticleExactly) {
  ParticleFilter pf(never_resample(200));
  pf.initialize({5.0, 1.0, 2.5}, diagonal(3.0, 3.0, 1.0));
  const std::vector<Pose2> before = pf.particles();
  const Pose2 step{1.2, -0.4, 0.3};
  pf.predict(step, Eigen::Matrix3d::Zero());
  for (size_t i = 0; i < before.size(); ++i) {
    const Pose2 expected = compose(before[i], step);
    EXPECT_EQ(pf.particles()[i].x, expected.x);
    EXPECT_EQ(pf.particles()[i].y, expected.y);
    EXPECT_EQ(pf.particles()[i].theta, expected.theta);
  }
}

TEST(ParticleFilter, PredictWithNoiseMovesMeanByStepAndSpreadsInTheBodyFrame) {
  ParticleFilterParams params;
  params.particles = 20000;
  ParticleFilter pf(params);
  const Pose2 start{-4.0, 7.0, 1.0};
  const Eigen::Matrix3d prior = diagonal(0.1, 0.1, 0.01);
  pf.initialize(start, prior);
  const Pose2 step{2.0, 1.0, 0.1};
  const Eigen::Matrix3d noise = diagonal(0.3, 0.1, 0.02);  // anisotropic: the frame matters
  pf.predict(step, noise);

  const Pose2 expected = compose(start, step);
  const Pose2 m = pf.mean();
  EXPECT_NEAR(m.x, expected.x, 0.02);
  EXPECT_NEAR(m.y, expected.y, 0.02);
  EXPECT_NEAR(m.theta, expected.theta, 0.002);
  // First-order propagation: x' = x + R(theta) u_xy, theta' = theta + u_theta.
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(start.theta).toRotationMatrix();
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f.block<2, 1>(0, 2) = Eigen::Rotation2Dd(start.theta + kPi / 2).toRotationMatrix() *
                        Eigen::Vector2d(step.x, step.y);
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
  g.block<2, 2>(0, 0) = r;
  const Eigen::Matrix3d predicted = f * prior * f.transpose() + g * noise * g.transpose();
  const Eigen::Matrix3d c = pf.covariance();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(c(i, j), predicted(i, j), 0.05 * std::sqrt(predicted(i, i) * predicted(j, j)))
          << i << "," << j;
    }
  }
}

TEST(ParticleFilter, UpdatesConvergeOnThePeakOfTheVolume) {
  const Pose2 at{10.0, -5.0, 0.7};
  const Pose2 truth = boxplus(at, {1.5, -2.0, 0.03});
  // The measurement model's volume at `reference`: a Gaussian bump at the truth's offset.
  const auto bump_at = [&](const Pose2& reference) {
    const Pose2 peak = boxminus(truth, reference);
    return make_volume(reference, 9, 4.0, 0.07, [&](const Pose2& d) {
      const double dx = (d.x - peak.x) / 0.7;
      const double dy = (d.y - peak.y) / 0.7;
      const double dt = wrap_angle(d.theta - peak.theta) / 0.015;
      return std::exp(-0.5 * (dx * dx + dy * dy + dt * dt));
    });
  };
  // Volumes always at `at`, and (as when tracking) at the filter's reference pose.
  for (const bool track : {false, true}) {
    ParticleFilter pf(ParticleFilterParams{});
    pf.initialize(at, diagonal(2.0, 2.0, 0.04));
    ASSERT_GT(std::hypot(pf.mean().x - truth.x, pf.mean().y - truth.y), 1.5);
    // The prediction noise keeps the particles exploring: with 500 particles and a 2 m prior,
    // only a handful start within the bump. (The error stays below 0.23 m for seeds 1-200.)
    for (int cycle = 0; cycle < 10; ++cycle) {
      pf.predict({0.0, 0.0, 0.0}, diagonal(0.2, 0.2, 0.005));
      pf.update(bump_at(track ? pf.reference_pose() : at));
    }
    const Pose2 m = pf.mean();
    EXPECT_LT(std::hypot(m.x - truth.x, m.y - truth.y), 0.3) << "track " << track;
    EXPECT_LT(std::abs(wrap_angle(m.theta - truth.theta)), 0.01) << "track " << track;
  }
}

TEST(Interpolate, EqualsGridValuesAtNodesAndIsLinearBetween) {
  const int steps = 5;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> value(0.0, 1.0);
  OffsetVolume random = make_volume({}, steps, 2.0, 0.08, [&](const Pose2&) { return value(rng); });
  for (int ix = 0; ix < steps; ++ix) {
    for (int iy = 0; iy < steps; ++iy) {
      for (int it = 0; it < steps; ++it) {
        const Pose2 d{node(ix, steps, 2.0), node(iy, steps, 2.0), node(it, steps, 0.08)};
        const auto v = interpolate(random, d);
        ASSERT_TRUE(v.has_value());
        EXPECT_NEAR(*v, random.probability[(ix * steps + iy) * steps + it], 1e-12);
      }
    }
  }
  // Linear along x (1 m between nodes), arbitrary along y and theta.
  const OffsetVolume linear = make_volume({}, steps, 2.0, 0.08, [](const Pose2& d) {
    return 3.0 + 2.0 * d.x + 10.0 * d.y * d.y + std::cos(40.0 * d.theta);
  });
  for (const double x : {-2.0, -1.75, -0.5, 0.3, 1.0, 1.9, 2.0}) {
    const Pose2 d{x, 1.0, -0.04};
    const auto v = interpolate(linear, d);
    ASSERT_TRUE(v.has_value()) << x;
    EXPECT_NEAR(*v, 3.0 + 2.0 * x + 10.0 + std::cos(-1.6), 1e-6) << x;
  }
  EXPECT_FALSE(interpolate(linear, {2.01, 0.0, 0.0}).has_value());
  EXPECT_FALSE(interpolate(linear, {0.0, -2.01, 0.0}).has_value());
  EXPECT_FALSE(interpolate(linear, {0.0, 0.0, 0.09}).has_value());
}

TEST(ParticleFilter, UpdateWeighsEachParticleByTheVolumeAtItsOffset) {
  const Pose2 at{20.0, 30.0, 0.7};
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> value(0.1, 1.0);
  const OffsetVolume v = make_volume(at, 5, 2.0, 0.12, [&](const Pose2&) { return value(rng); });
  // Particles at grid offsets (Eq. 1 from `at`), one between two nodes and one off the grid.
  const std::vector<Pose2> offsets = {
      {-2.0, 1.0, 0.12}, {2.0, 2.0, -0.12}, {0.0, -1.0, 0.06}, {0.5, -1.0, 0.06}, {3.0, 0.0, 0.0}};
  std::vector<Pose2> particles;
  for (const Pose2& d : offsets) particles.push_back(boxplus(at, d));
  ParticleFilterParams params = never_resample(1);
  params.likelihood_floor = 0.01;
  ParticleFilter pf(params);
  pf.set_particles(particles, std::vector<double>(particles.size(), 1.0));
  EXPECT_FALSE(pf.update(v));

  const auto at_node = [&](int ix, int iy, int it) {
    return static_cast<double>(v.probability[(ix * 5 + iy) * 5 + it]);
  };
  float max = 0.0f;
  for (const float p : v.probability) max = std::max(max, p);
  const std::vector<double> expected = {at_node(0, 3, 4), at_node(4, 4, 0), at_node(2, 1, 3),
                                        0.5 * (at_node(2, 1, 3) + at_node(3, 1, 3)), 0.01 * max};
  double sum = 0.0;
  for (const double e : expected) sum += e;
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(pf.weights()[i], expected[i] / sum, 1e-9) << i;
  }
}

TEST(ParticleFilter, FloorAppliesInsideTheGridToo) {
  const Pose2 at{1.0, 2.0, 3.0};
  const OffsetVolume v = make_volume(at, 3, 1.0, 0.1, [](const Pose2& d) {
    return d.x == 0.0 && d.y == 0.0 && d.theta == 0.0 ? 2.0 : 0.0;
  });
  ParticleFilterParams params = never_resample(1);
  params.likelihood_floor = 0.001;
  ParticleFilter pf(params);
  // At the peak, on a node of zero probability, and off the grid.
  pf.set_particles({at, boxplus(at, {1.0, -1.0, 0.1}), boxplus(at, {0.0, 1.5, 0.0})},
                   {1.0, 1.0, 1.0});
  pf.update(v);
  EXPECT_NEAR(pf.weights()[0], 1.0 / 1.002, 1e-12);
  EXPECT_NEAR(pf.weights()[1], 0.001 / 1.002, 1e-12);
  EXPECT_NEAR(pf.weights()[2], 0.001 / 1.002, 1e-12);
}

TEST(ParticleFilter, WeightsThatAllVanishAreResetToUniform) {
  ParticleFilterParams params = never_resample(1);
  params.likelihood_floor = 0.0;
  ParticleFilter pf(params);
  pf.set_particles({{10, 0, 0}, {0, 10, 0}, {0, 0, 1}}, {0.7, 0.2, 0.1});
  pf.update(uniform_volume({}));  // every particle is off the grid
  for (const double w : pf.weights()) EXPECT_DOUBLE_EQ(w, 1.0 / 3.0);
}

TEST(ParticleFilter, ResamplesExactlyWhenEssFallsBelowTheThreshold) {
  const int n = 20;
  ParticleFilterParams params;
  params.resample_ess_fraction = 0.5;
  ParticleFilter pf(params);
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  int resamples = 0, keeps = 0;
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<Pose2> particles;
    std::vector<double> weights;
    const double concentration = 0.05 * trial;
    for (int i = 0; i < n; ++i) {
      particles.push_back({0.05 * i, -0.03 * i, 0.001 * i});  // distinct, all on the grid
      weights.push_back(std::exp(concentration * g(rng)));
    }
    pf.set_particles(particles, weights);
    const std::vector<double> prior = pf.weights();
    const double ess = pf.effective_sample_size();
    if (std::abs(ess - 0.5 * n) < 1e-6) continue;
    const bool resampled = pf.update(uniform_volume({}));  // leaves the weights as they are
    ASSERT_EQ(resampled, ess < 0.5 * n) << "ess " << ess;
    ASSERT_EQ(pf.particles().size(), static_cast<size_t>(n));
    if (!resampled) {
      ++keeps;
      for (int i = 0; i < n; ++i) EXPECT_NEAR(pf.weights()[i], prior[i], 1e-12);
      continue;
    }
    ++resamples;
    for (const double w : pf.weights()) EXPECT_EQ(w, 1.0 / n);
    // Systematic resampling gives particle i floor(N w_i) or ceil(N w_i) copies.
    for (int i = 0; i < n; ++i) {
      int copies = 0;
      for (const Pose2& p : pf.particles()) copies += p.x == particles[i].x;
      EXPECT_GE(copies, std::floor(n * prior[i] - 1e-9)) << trial << " " << i;
      EXPECT_LE(copies, std::ceil(n * prior[i] + 1e-9)) << trial << " " << i;
    }
  }
  EXPECT_GT(resamples, 10);
  EXPECT_GT(keeps, 10);
}

TEST(ParticleFilter, ResamplingDuplicatesTheParticleThatHoldsTheMass) {
  const Pose2 at{-3.0, 4.0, -2.0};
  // All probability at the grid node d = (1, -1, 0.05).
  const OffsetVolume v = make_volume(at, 5, 2.0, 0.1, [](const Pose2& d) {
    return std::abs(d.x - 1.0) + std::abs(d.y + 1.0) + std::abs(d.theta - 0.05) < 1e-9 ? 1.0 : 0.0;
  });
  std::vector<Pose2> particles;
  // Ten distinct grid nodes, one of them (index 3) the heavy one.
  for (int i = 0; i < 10; ++i) {
    particles.push_back(boxplus(at, {-2.0 + i % 5, i < 5 ? -1.0 : 1.0, 0.05}));
  }
  ParticleFilter pf(ParticleFilterParams{});
  pf.set_particles(particles, std::vector<double>(10, 1.0));
  ASSERT_TRUE(pf.update(v));
  ASSERT_EQ(pf.particles().size(), 10u);
  int copies = 0;
  for (const Pose2& p : pf.particles()) copies += p.x == particles[3].x && p.y == particles[3].y;
  EXPECT_GE(copies, 9);  // its weight is 1 / (1 + 9e-6) of the total
  for (const double w : pf.weights()) EXPECT_EQ(w, 0.1);
}

TEST(ParticleFilter, MeanOfHeadingsAcrossPiIsNearPi) {
  ParticleFilter pf(never_resample(1));
  pf.set_particles({{0, 0, kPi - 0.1}, {0, 0, -kPi + 0.1}}, {1.0, 1.0});
  EXPECT_NEAR(wrap_angle(pf.mean().theta - kPi), 0.0, 1e-12);
  EXPECT_NEAR(pf.covariance()(2, 2), 0.01, 1e-12);

  ParticleFilterParams params;
  params.particles = 5000;
  ParticleFilter gaussian(params);
  gaussian.initialize({1.0, 2.0, kPi}, diagonal(0.1, 0.1, 0.2));
  int negative = 0;
  for (const Pose2& p : gaussian.particles()) {
    ASSERT_GT(p.theta, -kPi);
    ASSERT_LE(p.theta, kPi);
    negative += p.theta < 0.0;
  }
  EXPECT_GT(negative, 1000);  // wrapped, not left above pi
  EXPECT_NEAR(wrap_angle(gaussian.mean().theta - kPi), 0.0, 0.01);
  EXPECT_NEAR(gaussian.covariance()(2, 2), 0.04, 0.004);
}

}  // namespace
}  // namespace rall::core
