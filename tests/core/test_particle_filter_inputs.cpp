// The particle filter's refusals: bad parameters, calls out of order, and malformed covariances,
// steps, volumes and particle sets.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "particle_fixtures.hpp"
#include "rall/core/filter/particle_filter.hpp"

namespace rall::core {
namespace {

using namespace rall::core::test;

TEST(ParticleFilter, BadInputsThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto with = [](auto change) {
    ParticleFilterParams p;
    change(p);
    return p;
  };
  EXPECT_THROW(ParticleFilter(with([](auto& p) { p.particles = 0; })), std::invalid_argument);
  EXPECT_THROW(ParticleFilter(with([](auto& p) { p.resample_ess_fraction = 0.0; })),
               std::invalid_argument);
  EXPECT_THROW(ParticleFilter(with([](auto& p) { p.resample_ess_fraction = 1.5; })),
               std::invalid_argument);
  EXPECT_THROW(ParticleFilter(with([](auto& p) { p.likelihood_floor = -1e-3; })),
               std::invalid_argument);

  ParticleFilter pf(ParticleFilterParams{});
  EXPECT_THROW(pf.update(uniform_volume({})), std::logic_error);
  EXPECT_THROW(pf.predict({}, Eigen::Matrix3d::Zero()), std::logic_error);
  const Eigen::Matrix3d good = diagonal(1, 1, 0.1);
  EXPECT_THROW(pf.initialize({nan, 0, 0}, good), std::invalid_argument);
  Eigen::Matrix3d indefinite = good;
  indefinite(0, 1) = indefinite(1, 0) = 2.0;
  EXPECT_THROW(pf.initialize({}, indefinite), std::invalid_argument);
  EXPECT_THROW(pf.initialize({}, Eigen::Matrix3d::Zero()), std::invalid_argument);
  Eigen::Matrix3d asymmetric = good;
  asymmetric(0, 1) = 0.5;
  EXPECT_THROW(pf.initialize({}, asymmetric), std::invalid_argument);
  Eigen::Matrix3d not_finite = good;
  not_finite(2, 2) = nan;
  EXPECT_THROW(pf.initialize({}, not_finite), std::invalid_argument);

  pf.initialize({}, good);
  EXPECT_THROW(pf.predict({0, nan, 0}, good), std::invalid_argument);
  EXPECT_THROW(pf.predict({}, indefinite), std::invalid_argument);
  EXPECT_THROW(pf.predict({}, -good), std::invalid_argument);

  OffsetVolume v = uniform_volume({});
  v.probability.pop_back();
  EXPECT_THROW(pf.update(v), std::invalid_argument);
  v = uniform_volume({});
  v.probability[3] = -0.1f;
  EXPECT_THROW(pf.update(v), std::invalid_argument);
  v.probability[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(pf.update(v), std::invalid_argument);
  v = uniform_volume({nan, 0, 0});
  EXPECT_THROW(pf.update(v), std::invalid_argument);
  v = uniform_volume({});
  v.range_m = 0.0;
  EXPECT_THROW(pf.update(v), std::invalid_argument);
  v = make_volume({}, 5, 1.0, 0.1, [](const Pose2&) { return 0.0; });
  EXPECT_THROW(pf.update(v), std::invalid_argument);
  v.steps = 1;
  v.probability = {1.0f};
  EXPECT_THROW(pf.update(v), std::invalid_argument);

  EXPECT_THROW(pf.set_particles({}, {}), std::invalid_argument);
  EXPECT_THROW(pf.set_particles({{}}, {1.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(pf.set_particles({{}}, {0.0}), std::invalid_argument);
  EXPECT_THROW(pf.set_particles({{}}, {-1.0}), std::invalid_argument);
  EXPECT_THROW(pf.set_particles({{nan, 0, 0}}, {1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace rall::core
