#include "rall/tools/example_loop.hpp"

#include <cmath>
#include <random>

#include "rall/metrics/trajectory_io.hpp"

namespace rall::tools {

namespace {

// Heading along a rounded rectangle traversed counter-clockwise, as a function of arc length.
struct RoundedRectangle {
  double straight_x, straight_y, radius;
  double perimeter() const { return 2 * straight_x + 2 * straight_y + 2 * M_PI * radius; }
  // Curvature at arc length s (0 on straights, 1/r on the quarter circles).
  double curvature(double s) const {
    const double quarter = 0.5 * M_PI * radius;
    const double segments[8] = {straight_x, quarter, straight_y, quarter,
                                straight_x, quarter, straight_y, quarter};
    s = std::fmod(s, perimeter());
    for (int i = 0; i < 8; ++i) {
      if (s < segments[i]) return i % 2 == 1 ? 1.0 / radius : 0.0;
      s -= segments[i];
    }
    return 0.0;
  }
};

}  // namespace

ExampleLoop make_example_loop(const ExampleLoopConfig& c) {
  const RoundedRectangle shape{c.block_x_m - 2 * c.corner_radius_m,
                               c.block_y_m - 2 * c.corner_radius_m, c.corner_radius_m};
  const double step = c.speed_m_per_s / c.rate_hz;
  const int frames = static_cast<int>(c.laps * shape.perimeter() / step);
  const int substeps = 20;  // integrate the curve finely, sample at the radar rate

  std::vector<metrics::OdometryStep> true_steps;
  double x = 0, y = 0, theta = 0;
  ExampleLoop loop;
  loop.gt.poses.push_back(metrics::pose_from_xytheta(x, y, theta));
  double s = 0;
  for (int f = 1; f < frames; ++f) {
    for (int k = 0; k < substeps; ++k) {
      const double ds = step / substeps;
      const double dtheta = shape.curvature(s + 0.5 * ds) * ds;
      x += std::cos(theta + 0.5 * dtheta) * ds;
      y += std::sin(theta + 0.5 * dtheta) * ds;
      theta += dtheta;
      s += ds;
    }
    loop.gt.poses.push_back(metrics::pose_from_xytheta(x, y, metrics::wrap_angle(theta)));
  }

  std::mt19937 rng(c.seed);
  std::normal_distribution<double> noise_m(0.0, c.odom_sigma_m);
  std::normal_distribution<double> noise_rad(0.0, c.odom_sigma_deg * M_PI / 180.0);
  const double bias = c.odom_yaw_bias_deg_per_frame * M_PI / 180.0;
  const double sm2 = c.odom_sigma_m * c.odom_sigma_m;
  const double sr2 = std::pow(c.odom_sigma_deg * M_PI / 180.0, 2);

  double ex = x = 0, ey = y = 0, eth = 0;
  metrics::Cov3 cov = metrics::Cov3::Zero();
  loop.est.poses.push_back(loop.gt.poses.front());
  loop.covariances.push_back(cov);
  for (std::size_t i = 1; i < loop.gt.size(); ++i) {
    const metrics::Pose3 rel = loop.gt.poses[i - 1].inverse() * loop.gt.poses[i];
    const double dx = (1.0 + c.odom_scale_error) * rel.translation().x() + noise_m(rng);
    const double dy = (1.0 + c.odom_scale_error) * rel.translation().y() + noise_m(rng);
    const double dth = metrics::yaw_of(rel) + bias + noise_rad(rng);
    // Covariance propagation of x' = x + R(th) d, th' = th + dth.
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
    F(0, 2) = -std::sin(eth) * dx - std::cos(eth) * dy;
    F(1, 2) = std::cos(eth) * dx - std::sin(eth) * dy;
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    G << std::cos(eth), -std::sin(eth), 0, std::sin(eth), std::cos(eth), 0, 0, 0, 1;
    const Eigen::Matrix3d Q = Eigen::Vector3d(sm2, sm2, sr2).asDiagonal();
    cov = F * cov * F.transpose() + G * Q * G.transpose();
    ex += std::cos(eth) * dx - std::sin(eth) * dy;
    ey += std::sin(eth) * dx + std::cos(eth) * dy;
    eth = metrics::wrap_angle(eth + dth);
    loop.est.poses.push_back(metrics::pose_from_xytheta(ex, ey, eth));
    loop.covariances.push_back(cov);
  }
  // The first pose is exact; a tiny floor keeps its covariance invertible for NEES.
  loop.covariances.front() = Eigen::Vector3d(1e-6, 1e-6, 1e-8).asDiagonal();
  return loop;
}

}  // namespace rall::tools
