// The parts of ICP radar odometry on their own: peak extraction from a polar sweep, and ICP
// against known transforms, corridors and degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>

#include "polar_sweep.hpp"
#include "rall/core/odometry/icp.hpp"
#include "rall/core/odometry/radar_features.hpp"

namespace {

using namespace rall;
using core::Pose2;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

TEST(RadarFeatures, PeaksLandAtBinCentresOnTheConfiguredSide) {
  const int rows = 400, bins = 2000;
  const double res = 0.05;
  cv::Mat image(rows, bins, CV_8UC1, cv::Scalar(10));
  std::vector<double> azimuths(rows);
  for (int i = 0; i < rows; ++i) azimuths[i] = 2.0 * kPi * i / rows;
  image.at<uint8_t>(100, 400) = 200;  // azimuth 90 deg, 20.025 m
  image.at<uint8_t>(100, 405) = 150;  // within the NMS radius of the stronger one
  image.at<uint8_t>(100, 700) = 120;  // 35.025 m, a second peak on the same azimuth
  image.at<uint8_t>(50, 30) = 250;    // 1.525 m: inside min_range_m
  image.at<uint8_t>(60, 1500) = 250;  // 75 m: beyond max_range_m
  core::RadarFeatureParams params;
  params.grid_size_m = 0.0;
  for (bool ccw : {false, true}) {
    const core::PolarScan view = test::polar_sweep(image, azimuths, res, ccw);
    const core::RadarFeatures f = core::extract_radar_features(view, params);
    ASSERT_EQ(f.points.size(), 2u);
    const double side = ccw ? 1.0 : -1.0;  // clockwise: azimuth 90 deg is body right (y < 0)
    EXPECT_NEAR(f.points[0].x(), 0.0, 1e-9);
    EXPECT_NEAR(f.points[0].y(), side * 400.5 * res, 1e-9);
    EXPECT_NEAR(f.points[1].y(), side * 700.5 * res, 1e-9);
    EXPECT_NEAR(f.sweep_fraction[0], 100.5 / rows, 1e-6);
  }
  params.max_points_per_azimuth = 1;
  const core::PolarScan view = test::polar_sweep(image, azimuths, res, false);
  EXPECT_EQ(core::extract_radar_features(view, params).points.size(), 1u);
  params.min_intensity = 201;
  EXPECT_TRUE(core::extract_radar_features(view, params).points.empty());
}

TEST(RadarFeatures, RejectsMismatchedInput) {
  cv::Mat image(4, 10, CV_8UC1, cv::Scalar(0));
  std::vector<double> azimuths(3, 0.0);
  const core::PolarScan view = test::polar_sweep(image, azimuths, 0.05, false);
  EXPECT_THROW(core::extract_radar_features(view), std::invalid_argument);
  core::RadarFeatureParams bad;
  bad.max_range_m = bad.min_range_m;
  EXPECT_THROW(core::validate(bad), std::invalid_argument);
}

// Walls of a box-shaped courtyard with some posts, in the target frame. The walls are sampled at
// random: a regular spacing would give point-to-point ICP exact but wrong lattice matches.
std::vector<Eigen::Vector2d> courtyard() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i < 150; ++i) {
    pts.push_back({u(rng), 15.0});
    pts.push_back({u(rng), -12.0});
    pts.push_back({25.0, 0.6 * u(rng)});
    pts.push_back({-18.0, 0.5 * u(rng) + 2.0});
  }
  for (int i = 0; i < 10; ++i) pts.push_back({-10.0 + 2.3 * i, 4.0 - 0.7 * i});
  return pts;
}

std::vector<Eigen::Vector2d> moved(const std::vector<Eigen::Vector2d>& pts, const Pose2& p) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& q : pts) {
    const Pose2 m = core::compose(p, {q.x(), q.y(), 0.0});
    out.push_back({m.x, m.y});
  }
  return out;
}

TEST(Icp, RecoversAKnownTransformWithEveryMetricAndKernel) {
  const auto target_points = courtyard();
  const Pose2 truth{1.3, -0.6, 4.0 * kDeg};  // target_from_source
  const auto source = moved(target_points, core::inverse(truth));
  for (auto metric : {core::IcpMetric::kPointToLine, core::IcpMetric::kPointToPoint}) {
    for (auto kernel :
         {core::RobustKernel::kNone, core::RobustKernel::kHuber, core::RobustKernel::kCauchy}) {
      core::IcpParams params;
      params.metric = metric;
      params.kernel = kernel;
      params.max_iterations_per_stage = 30;
      const core::IcpTarget target(target_points, params);
      const core::IcpResult r = core::align(target, source, {}, params);
      EXPECT_TRUE(r.converged);
      EXPECT_FALSE(r.degenerate);
      EXPECT_NEAR(r.transform.x, truth.x, 0.01);
      EXPECT_NEAR(r.transform.y, truth.y, 0.01);
      EXPECT_NEAR(r.transform.theta, truth.theta, 0.05 * kDeg);
      EXPECT_EQ(r.inliers, int(source.size()));
      // Exact data: nothing but the floor is left of the covariance.
      EXPECT_NEAR(r.covariance(0, 0), std::pow(params.covariance_floor_xy_m, 2), 1e-6);
      EXPECT_NEAR(r.covariance(2, 2), std::pow(params.covariance_floor_theta_rad, 2), 1e-6);
    }
  }
}

TEST(Icp, NormalsFollowLinesAndTheCovarianceWidensAlongACorridor) {
  std::vector<Eigen::Vector2d> corridor;
  for (double x = -30.0; x <= 30.0; x += 0.25) {
    corridor.push_back({x, 6.0});
    corridor.push_back({x, -6.0});
  }
  const std::vector<Eigen::Vector2d> posts{{-12.0, 3.0}, {4.0, -2.5}, {15.0, 1.0}};
  corridor.insert(corridor.end(), posts.begin(), posts.end());
  core::IcpParams params;
  params.covariance_floor_xy_m = 0.0;
  params.covariance_floor_theta_rad = 0.0;
  const core::IcpTarget target(corridor, params);
  for (std::size_t i = 0; i + posts.size() < corridor.size(); ++i)
    EXPECT_NEAR(std::abs(target.normals()[i].y()), 1.0, 1e-9) << i;
  for (std::size_t i = corridor.size() - posts.size(); i < corridor.size(); ++i)
    EXPECT_EQ(target.normals()[i].norm(), 0.0);  // isolated: point-to-point

  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<Eigen::Vector2d> source;
  for (double x = -20.0; x <= 20.0; x += 0.4)
    for (double y : {6.0, -6.0}) source.push_back({x + 0.1, y + noise(rng)});
  for (const auto& p : posts) source.push_back({p.x() + 0.3, p.y()});
  const core::IcpResult r = core::align(target, source, {}, params);
  ASSERT_FALSE(r.degenerate);
  EXPECT_NEAR(r.transform.x, -0.3, 0.02);  // only the posts see the corridor's length
  // ...so that direction is by far the least certain.
  EXPECT_GT(r.covariance(0, 0), 20.0 * r.covariance(1, 1));

  // Without the posts the length is unobservable: refused as degenerate.
  source.resize(source.size() - posts.size());
  const core::IcpTarget walls({corridor.begin(), corridor.end() - posts.size()}, params);
  EXPECT_TRUE(core::align(walls, source, {}, params).degenerate);
}

TEST(Icp, TooFewPairsIsDegenerate) {
  const core::IcpTarget target(courtyard());
  const std::vector<Eigen::Vector2d> far{{500.0, 500.0}, {501.0, 500.0}};
  const core::IcpResult r = core::align(target, far, {});
  EXPECT_TRUE(r.degenerate);
  EXPECT_GT(r.covariance(0, 0), 1.0);
}

}  // namespace
