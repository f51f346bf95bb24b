#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "rall/core/pose2.hpp"

namespace rall::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-12;

void expect_pose_near(const Pose2& actual, const Pose2& expected, double tol = kTol) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(wrap_angle(actual.theta - expected.theta), 0.0, tol);
}

Pose2 random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> xy(-500.0, 500.0);
  std::uniform_real_distribution<double> th(-kPi, kPi);
  return {xy(rng), xy(rng), th(rng)};
}

TEST(WrapAngle, BoundariesMapIntoHalfOpenInterval) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(3.0 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-3.0 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(5.0 * kPi), kPi);
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_NEAR(wrap_angle(2.0 * kPi), 0.0, kTol);
  EXPECT_NEAR(wrap_angle(kPi / 2.0), kPi / 2.0, kTol);
  EXPECT_NEAR(wrap_angle(-kPi / 2.0), -kPi / 2.0, kTol);
  EXPECT_NEAR(wrap_angle(kPi + 0.1), -kPi + 0.1, kTol);
  EXPECT_NEAR(wrap_angle(-kPi - 0.1), kPi - 0.1, kTol);
}

TEST(WrapAngle, RandomValuesStayInRangeAndDifferByWholeTurns) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = any(rng);
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    const double turns = (a - w) / (2.0 * kPi);
    EXPECT_NEAR(turns, std::round(turns), 1e-9);
  }
}

TEST(Pose2, ComposeHandComputed) {
  // b = (3, 4) rotated by pi/2 is (-4, 3).
  expect_pose_near(compose({1, 2, kPi / 2}, {3, 4, kPi / 4}), {-3, 5, 3 * kPi / 4});
  expect_pose_near(compose({1, 2, 0}, {3, 4, 0.5}), {4, 6, 0.5});
  // Angles wrap: pi/2 + 3pi/4 = 5pi/4 -> -3pi/4.
  expect_pose_near(compose({0, 0, kPi / 2}, {0, 0, 3 * kPi / 4}), {0, 0, -3 * kPi / 4});
  EXPECT_NEAR(compose({0, 0, kPi / 2}, {0, 0, 3 * kPi / 4}).theta, -3 * kPi / 4, kTol);
}

TEST(Pose2, InverseHandComputed) {
  expect_pose_near(inverse({1, 2, kPi / 2}), {-2, 1, -kPi / 2});
  expect_pose_near(inverse({3, -1, 0}), {-3, 1, 0});
  expect_pose_near(compose({1, 2, kPi / 2}, inverse({1, 2, kPi / 2})), {0, 0, 0});
}

TEST(Pose2, BetweenHandComputed) {
  expect_pose_near(between({1, 2, kPi / 2}, {-3, 5, 3 * kPi / 4}), {3, 4, kPi / 4});
  expect_pose_near(between({1, 1, 0}, {1, 1, 0}), {0, 0, 0});
}

TEST(Pose2, BoxplusUsesTheRotatedFrame) {
  // Eq. 1 rotates (3, 4) by theta + dtheta = pi/2, giving (-4, 3).
  const Pose2 x{1, 2, kPi / 4};
  const Pose2 d{3, 4, kPi / 4};
  expect_pose_near(boxplus(x, d), {-3, 5, kPi / 2});
  // compose rotates by pi/4 only, so the two must differ.
  const Pose2 composed = compose(x, d);
  EXPECT_GT(std::hypot(composed.x - boxplus(x, d).x, composed.y - boxplus(x, d).y), 1.0);
  // With no rotation in the offset they agree.
  expect_pose_near(boxplus(x, {3, 4, 0}), compose(x, {3, 4, 0}));
  expect_pose_near(boxplus(x, {0, 0, 0}), x);
}

TEST(Pose2, BoxminusHandComputed) {
  expect_pose_near(boxminus({-3, 5, kPi / 2}, {1, 2, kPi / 4}), {3, 4, kPi / 4});
  expect_pose_near(boxminus({1, 2, kPi / 4}, {1, 2, kPi / 4}), {0, 0, 0});
}

TEST(Pose2, RandomRoundTrips) {
  std::mt19937 rng(11);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = random_pose(rng);
    const Pose2 b = random_pose(rng);
    expect_pose_near(compose(a, between(a, b)), b, 1e-9);
    expect_pose_near(compose(inverse(a), a), {0, 0, 0}, 1e-9);
    expect_pose_near(boxplus(a, boxminus(b, a)), b, 1e-9);
    const Pose2 d = boxminus(b, a);
    EXPECT_GT(d.theta, -kPi);
    EXPECT_LE(d.theta, kPi);
    expect_pose_near(boxminus(boxplus(a, {1.5, -2.0, 0.3}), a), {1.5, -2.0, 0.3}, 1e-9);
  }
}

TEST(Pose2, IsometryRoundTripAndComposition) {
  std::mt19937 rng(13);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = random_pose(rng);
    const Pose2 b = random_pose(rng);
    const Eigen::Isometry3d ta = to_isometry3d(a);
    EXPECT_NEAR(ta.translation().z(), 0.0, 0.0);
    EXPECT_TRUE(ta.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));
    expect_pose_near(from_isometry3d(ta), a, 1e-9);
    expect_pose_near(from_isometry3d(ta * to_isometry3d(b)), compose(a, b), 1e-9);
    expect_pose_near(from_isometry3d(ta.inverse()), inverse(a), 1e-9);
  }
  // Body +x at theta = pi/2 points along world +y.
  const Eigen::Vector3d p = to_isometry3d({0, 0, kPi / 2}) * Eigen::Vector3d(1, 0, 0);
  EXPECT_NEAR(p.x(), 0.0, kTol);
  EXPECT_NEAR(p.y(), 1.0, kTol);
}

TEST(Pose2, Matrix3dRoundTripAndComposition) {
  std::mt19937 rng(17);
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = random_pose(rng);
    const Pose2 b = random_pose(rng);
    const Eigen::Matrix3d ma = to_matrix3d(a);
    EXPECT_EQ(ma(2, 0), 0.0);
    EXPECT_EQ(ma(2, 1), 0.0);
    EXPECT_EQ(ma(2, 2), 1.0);
    expect_pose_near(from_matrix3d(ma), a, 1e-9);
    expect_pose_near(from_matrix3d(ma * to_matrix3d(b)), compose(a, b), 1e-9);
    expect_pose_near(from_matrix3d(ma.inverse()), inverse(a), 1e-9);
    expect_pose_near(a * b, compose(a, b), 0.0);
  }
}

TEST(Pose2, IsFinite) {
  EXPECT_TRUE(is_finite({1, 2, 3}));
  EXPECT_FALSE(is_finite({std::numeric_limits<double>::quiet_NaN(), 0, 0}));
  EXPECT_FALSE(is_finite({0, std::numeric_limits<double>::infinity(), 0}));
  EXPECT_FALSE(is_finite({0, 0, -std::numeric_limits<double>::infinity()}));
}

}  // namespace
}  // namespace rall::core
