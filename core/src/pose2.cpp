#include "rall/core/pose2.hpp"

#include <cmath>

namespace rall::core {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Rotates (x, y) by angle.
Eigen::Vector2d rotate(double angle, double x, double y) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * x - s * y, s * x + c * y};
}

}  // namespace

double wrap_angle(double rad) {
  // std::remainder is exact and lands in [-pi, pi]; only -pi needs moving.
  double r = std::remainder(rad, 2.0 * kPi);
  if (r <= -kPi) r += 2.0 * kPi;
  return r;
}

bool is_finite(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

Pose2 compose(const Pose2& a, const Pose2& b) {
  const Eigen::Vector2d t = rotate(a.theta, b.x, b.y);
  return {a.x + t.x(), a.y + t.y(), wrap_angle(a.theta + b.theta)};
}

Pose2 inverse(const Pose2& a) {
  const Eigen::Vector2d t = rotate(-a.theta, a.x, a.y);
  return {-t.x(), -t.y(), wrap_angle(-a.theta)};
}

Pose2 between(const Pose2& a, const Pose2& b) {
  const Eigen::Vector2d t = rotate(-a.theta, b.x - a.x, b.y - a.y);
  return {t.x(), t.y(), wrap_angle(b.theta - a.theta)};
}

Pose2 boxplus(const Pose2& x, const Pose2& d) {
  const double theta = x.theta + d.theta;
  const Eigen::Vector2d t = rotate(theta, d.x, d.y);
  return {x.x + t.x(), x.y + t.y(), wrap_angle(theta)};
}

Pose2 boxminus(const Pose2& z, const Pose2& x) {
  const double dtheta = wrap_angle(z.theta - x.theta);
  const Eigen::Vector2d t = rotate(-(x.theta + dtheta), z.x - x.x, z.y - x.y);
  return {t.x(), t.y(), dtheta};
}

Eigen::Isometry3d to_isometry3d(const Pose2& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.x, p.y, 0.0);
  return t;
}

Pose2 from_isometry3d(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return {t.translation().x(), t.translation().y(), wrap_angle(std::atan2(r(1, 0), r(0, 0)))};
}

Eigen::Matrix3d to_matrix3d(const Pose2& p) {
  const double c = std::cos(p.theta);
  const double s = std::sin(p.theta);
  Eigen::Matrix3d m;
  m << c, -s, p.x, s, c, p.y, 0.0, 0.0, 1.0;
  return m;
}

Pose2 from_matrix3d(const Eigen::Matrix3d& m) {
  return {m(0, 2), m(1, 2), wrap_angle(std::atan2(m(1, 0), m(0, 0)))};
}

}  // namespace rall::core
