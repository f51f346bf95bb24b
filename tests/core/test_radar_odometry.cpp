// ICP radar odometry: a known motion recovered from synthetic polar sweeps of both sensors and
// both azimuth directions, the real RobotCar sample against its ground truth, and the
// parameters' JSON.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "rall/core/odometry/icp.hpp"
#include "rall/core/odometry/radar_features.hpp"
#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/robotcar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall;
using core::Pose2;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---------------------------------------------------------------------------------------------
// Synthetic sweeps: a world of walls and posts seen by a polar sensor.

struct Sensor {
  int azimuths;
  int bins;
  double res_m;
};
constexpr Sensor kCts350x{400, 3768, 0.0432};
constexpr Sensor kCir204h{400, 3360, 0.05952};

// Dense samples along walls at several orientations and isolated posts, within ~60 m.
std::vector<Eigen::Vector2d> synthetic_world() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector2d> pts;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const int n = int((b - a).norm() / 0.04);
    for (int i = 0; i <= n; ++i) pts.push_back(a + (b - a) * (double(i) / n));
  };
  wall({-40, 12}, {45, 14});    // left street side
  wall({-40, -11}, {10, -10});  // right street side, with a gap
  wall({18, -10.5}, {50, -12});
  wall({10, -10}, {10, -35});  // a side street
  wall({18, -10.5}, {19, -35});
  wall({30, 14}, {38, 40});  // oblique building
  wall({-20, 12.5}, {-22, 30});
  for (int i = 0; i < 60; ++i)  // posts and parked cars
    pts.push_back({50.0 * u(rng), (u(rng) > 0 ? 1 : -1) * (5.0 + 30.0 * std::abs(u(rng)))});
  return pts;
}

// One sweep rendered at `mid` (world from body at mid-sweep) while the sensor moves by `step`
// per sweep at constant velocity: row i sees the world from the pose at its own time. Returns
// the intensities and fills the uniform azimuths.
cv::Mat render_sweep(const std::vector<Eigen::Vector2d>& world, const Sensor& sensor,
                     const Pose2& mid, const Pose2& step, bool ccw, std::vector<double>& azimuths,
                     uint64_t seed) {
  cv::Mat image(sensor.azimuths, sensor.bins, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 46);  // the noise floor
  const int n = sensor.azimuths;
  const double spacing = 2.0 * kPi / n;
  azimuths.resize(n);
  std::vector<Pose2> inverse_at(n);  // body-from-world of each row's time
  for (int i = 0; i < n; ++i) {
    azimuths[i] = i * spacing;
    const double s = (i + 0.5) / n - 0.5;
    // Linear interpolation of the step is accurate to well below a bin for these motions.
    inverse_at[i] = core::inverse(core::compose(mid, {s * step.x, s * step.y, s * step.theta}));
  }
  for (const Eigen::Vector2d& w : world) {
    // The row whose beam sees the point at that row's own time: a fixed point, found by
    // iterating from the mid-sweep row.
    int row = n / 2;
    Pose2 b;
    for (int iteration = 0; iteration < 6; ++iteration) {
      b = core::compose(inverse_at[row], {w.x(), w.y(), 0.0});
      const double a = ccw ? std::atan2(b.y, b.x) : -std::atan2(b.y, b.x);
      const int next = (int(std::lround(a / spacing)) % n + n) % n;
      if (next == row) break;
      row = next;
    }
    const int bin = int(std::hypot(b.x, b.y) / sensor.res_m);
    for (int d = -2; d <= 2; ++d) {  // the range profile of a return
      const int j = bin + d;
      if (j < 0 || j >= sensor.bins) continue;
      uint8_t& v = image.at<uint8_t>(row, j);
      v = std::max(v, uint8_t(220 - 40 * std::abs(d)));
    }
  }
  return image;
}

struct SyntheticCase {
  Sensor sensor;
  bool ccw;
};

std::string case_name(const SyntheticCase& c) {
  return std::string(c.sensor.bins == kCts350x.bins ? "cts350x" : "cir204h") +
         (c.ccw ? "_ccw" : "_cw");
}
void PrintTo(const SyntheticCase& c, std::ostream* os) {
  *os << case_name(c);
}

class SyntheticMotion : public ::testing::TestWithParam<SyntheticCase> {};

// Three sweeps at constant velocity: both steps recovered, with the sweeps distorted by the
// motion within them.
TEST_P(SyntheticMotion, ConstantVelocityStepsAreRecovered) {
  const SyntheticCase c = GetParam();
  const auto world = synthetic_world();
  const Pose2 step{2.2, 0.25, 3.0 * kDeg};
  core::RadarOdometry odometry;
  Pose2 mid{};
  for (int k = 0; k < 3; ++k) {
    std::vector<double> azimuths;
    const cv::Mat image = render_sweep(world, c.sensor, mid, step, c.ccw, azimuths, 11 + k);
    const core::RadarSweepView view{&image, &azimuths, c.sensor.res_m, c.ccw};
    const core::OdometryStep out = odometry.process(view);
    if (k == 0) {
      EXPECT_EQ(out.status, core::OdometryStatus::kFirstFrame);
    } else {
      EXPECT_EQ(out.status, core::OdometryStatus::kOk);
      EXPECT_NEAR(out.step.x, step.x, 0.03) << "step " << k;
      EXPECT_NEAR(out.step.y, step.y, 0.03) << "step " << k;
      EXPECT_NEAR(out.step.theta, step.theta, 0.2 * kDeg) << "step " << k;
      std::printf("synthetic %s step %d: %.4f %.4f %.4f deg, %d features\n", case_name(c).c_str(),
                  k, out.step.x, out.step.y, out.step.theta / kDeg, out.features);
    }
    mid = core::compose(mid, step);
  }
}

INSTANTIATE_TEST_SUITE_P(BothSensorsBothDirections, SyntheticMotion,
                         ::testing::Values(SyntheticCase{kCts350x, false},
                                           SyntheticCase{kCts350x, true},
                                           SyntheticCase{kCir204h, false},
                                           SyntheticCase{kCir204h, true}),
                         [](const auto& info) { return case_name(info.param); });

// ---------------------------------------------------------------------------------------------
// The real RobotCar sample.

struct RealSample {
  std::vector<datasets::PolarScan> scans;
  std::vector<Pose2> gt_steps;  // project frame
};

const RealSample& real_sample(const std::filesystem::path& root) {
  static const RealSample sample = [&] {
    RealSample s;
    std::vector<int64_t> stamps;
    for (const auto& f : datasets::list_robotcar_scans(root / "radar")) {
      s.scans.push_back(datasets::read_robotcar_scan(f.path));
      stamps.push_back(f.stamp_us);
    }
    const auto rows = datasets::read_robotcar_radar_odometry(root / "gt/radar_odometry.csv");
    const auto gt = datasets::integrate_robotcar_odometry(rows, stamps);
    for (std::size_t i = 0; i + 1 < gt.poses.size(); ++i)
      s.gt_steps.push_back(core::between(gt.poses[i], gt.poses[i + 1]));
    return s;
  }();
  return sample;
}

struct RunErrors {
  std::vector<double> translation_m, rotation_deg;
  double heading_deg = 0.0;  // the estimated steps' rotations summed
  double slowest_ms = 0.0;
};

RunErrors run_sample(const RealSample& sample, bool ccw) {
  core::RadarOdometry odometry;
  RunErrors e;
  for (std::size_t i = 0; i < sample.scans.size(); ++i) {
    const auto& scan = sample.scans[i];
    const core::RadarSweepView view{&scan.intensities, &scan.azimuths_rad, scan.range_res_m, ccw};
    const core::OdometryStep out = odometry.process(view);
    if (i == 0) continue;
    EXPECT_EQ(out.status, core::OdometryStatus::kOk) << "step " << i - 1;
    const Pose2& gt = sample.gt_steps[i - 1];
    e.translation_m.push_back(std::hypot(out.step.x - gt.x, out.step.y - gt.y));
    e.rotation_deg.push_back(std::abs(core::wrap_angle(out.step.theta - gt.theta)) / kDeg);
    e.heading_deg += out.step.theta / kDeg;
    e.slowest_ms = std::max(e.slowest_ms, out.total_ms);
    std::printf(
        "  step %zu: est %.3f %.3f %.3f deg, gt %.3f %.3f %.3f deg, error %.3f m %.3f deg\n", i - 1,
        out.step.x, out.step.y, out.step.theta / kDeg, gt.x, gt.y, gt.theta / kDeg,
        e.translation_m.back(), e.rotation_deg.back());
  }
  return e;
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}
double max_of(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

double gt_heading_deg(const RealSample& sample) {
  double h = 0.0;
  for (const auto& s : sample.gt_steps) h += s.theta / kDeg;
  return h;
}

// Measured with the defaults: translation mean 0.091 m, max 0.146 m; rotation mean 0.12 deg,
// max 0.35 deg; summed heading 2.3 deg against the ground truth's 2.0 deg.
TEST(RealRobotCar, EveryStepMatchesGroundTruth) {
  RALL_REQUIRE_SHARED_DATA(root, "robotcar-sample");
  RALL_REQUIRE_SHARED_DATA(radar, "robotcar-sample/radar");
  const RealSample& sample = real_sample(root);
  ASSERT_EQ(sample.scans.size(), 11u);
  ASSERT_EQ(sample.gt_steps.size(), 10u);
  const RunErrors e = run_sample(sample, false);
  std::printf(
      "clockwise: translation mean %.3f max %.3f m, rotation mean %.3f max %.3f deg, "
      "heading %.2f deg (gt %.2f), slowest step %.1f ms\n",
      mean(e.translation_m), max_of(e.translation_m), mean(e.rotation_deg), max_of(e.rotation_deg),
      e.heading_deg, gt_heading_deg(sample), e.slowest_ms);
  for (std::size_t i = 0; i < e.translation_m.size(); ++i) {
    EXPECT_LT(e.translation_m[i], 0.2) << "step " << i;
    EXPECT_LT(e.rotation_deg[i], 0.5) << "step " << i;
  }
  EXPECT_LT(mean(e.translation_m), 0.12);
  EXPECT_LT(mean(e.rotation_deg), 0.2);
  EXPECT_NEAR(e.heading_deg, gt_heading_deg(sample), 0.75);
}

// The scans turn left by 2 deg over the sample. Read counter-clockwise they are mirror images:
// the estimated turn flips sign (measured: -2.3 deg, rotation errors mean 0.82 deg, max 1.28).
TEST(RealRobotCar, FlippedAzimuthIsClearlyWorse) {
  RALL_REQUIRE_SHARED_DATA(root, "robotcar-sample");
  RALL_REQUIRE_SHARED_DATA(radar, "robotcar-sample/radar");
  const RealSample& sample = real_sample(root);
  ASSERT_GT(gt_heading_deg(sample), 1.5);
  const RunErrors e = run_sample(sample, true);
  std::printf(
      "counter-clockwise (wrong): translation mean %.3f max %.3f m, rotation mean %.3f "
      "max %.3f deg, heading %.2f deg\n",
      mean(e.translation_m), max_of(e.translation_m), mean(e.rotation_deg), max_of(e.rotation_deg),
      e.heading_deg);
  EXPECT_LT(e.heading_deg, -1.0);
  EXPECT_GT(mean(e.rotation_deg), 0.5);
  EXPECT_GT(max_of(e.rotation_deg), 1.0);
}

// The real MulRan (CIR204-H) frame against itself with its rows moved k azimuths later: the
// same scene seen after the sensor turned k azimuth steps. Read clockwise (the preset), the
// scene turned clockwise, so the sensor turned counter-clockwise: a positive step theta.
TEST(RealMulRan, RowsMovedLaterAreACounterClockwiseTurn) {
  RALL_REQUIRE_SHARED_DATA(ray, "mulran-sample/ray/1564718976161407002.csv");
  const datasets::PolarScan scan = datasets::read_mulran_ray_csv(ray);
  const int k = 4;
  cv::Mat turned(scan.intensities.size(), CV_8UC1);
  for (int i = 0; i < scan.intensities.rows; ++i)
    scan.intensities.row(i).copyTo(turned.row((i + k) % scan.intensities.rows));
  const double expected = k * 2.0 * kPi / scan.azimuth_count();
  core::RadarOdometryParams params;
  params.motion_compensation = false;  // the turn happened between the sweeps, not during
  for (bool ccw : {false, true}) {
    core::RadarOdometry odometry(params);
    const auto first = odometry.process({&scan.intensities, &scan.azimuths_rad, 0.05952, ccw});
    EXPECT_GT(first.features, 300);
    const auto out = odometry.process({&turned, &scan.azimuths_rad, 0.05952, ccw});
    ASSERT_EQ(out.status, core::OdometryStatus::kOk);
    EXPECT_NEAR(out.step.theta, ccw ? -expected : expected, 0.05 * kDeg) << "ccw " << ccw;
    EXPECT_NEAR(out.step.x, 0.0, 0.02);
    EXPECT_NEAR(out.step.y, 0.0, 0.02);
  }
}

// ---------------------------------------------------------------------------------------------
// The parts on their own.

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
    const core::RadarSweepView view{&image, &azimuths, res, ccw};
    const core::RadarFeatures f = core::extract_radar_features(view, params);
    ASSERT_EQ(f.points.size(), 2u);
    const double side = ccw ? 1.0 : -1.0;  // clockwise: azimuth 90 deg is body right (y < 0)
    EXPECT_NEAR(f.points[0].x(), 0.0, 1e-9);
    EXPECT_NEAR(f.points[0].y(), side * 400.5 * res, 1e-9);
    EXPECT_NEAR(f.points[1].y(), side * 700.5 * res, 1e-9);
    EXPECT_NEAR(f.sweep_fraction[0], 100.5 / rows, 1e-6);
  }
  params.max_points_per_azimuth = 1;
  const core::RadarSweepView view{&image, &azimuths, res, false};
  EXPECT_EQ(core::extract_radar_features(view, params).points.size(), 1u);
  params.min_intensity = 201;
  EXPECT_TRUE(core::extract_radar_features(view, params).points.empty());
}

TEST(RadarFeatures, RejectsMismatchedInput) {
  cv::Mat image(4, 10, CV_8UC1, cv::Scalar(0));
  std::vector<double> azimuths(3, 0.0);
  const core::RadarSweepView view{&image, &azimuths, 0.05, false};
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

TEST(RadarOdometry, AStandingSensorStaysPutWithoutNewKeyframes) {
  const auto world = synthetic_world();
  std::vector<double> azimuths;
  const cv::Mat image = render_sweep(world, kCts350x, {}, {}, false, azimuths, 5);
  const core::RadarSweepView view{&image, &azimuths, kCts350x.res_m, false};
  core::RadarOdometry odometry;
  EXPECT_TRUE(odometry.process(view).keyframe);
  for (int k = 0; k < 4; ++k) {
    const core::OdometryStep out = odometry.process(view);
    EXPECT_EQ(out.status, core::OdometryStatus::kOk);
    EXPECT_NEAR(out.step.x, 0.0, 1e-3);
    EXPECT_NEAR(out.step.y, 0.0, 1e-3);
    EXPECT_NEAR(out.step.theta, 0.0, 1e-4);
    EXPECT_FALSE(out.keyframe);
    EXPECT_GT(out.covariance(0, 0), 0.0);
  }
  EXPECT_EQ(odometry.frames(), 5);
}

TEST(RadarOdometry, AnEmptySweepFailsWithThePredictionAndTheFallbackCovariance) {
  const auto world = synthetic_world();
  const Pose2 step{1.5, 0.0, 1.0 * kDeg};
  core::RadarOdometry odometry;
  Pose2 mid{};
  for (int k = 0; k < 3; ++k, mid = core::compose(mid, step)) {
    std::vector<double> azimuths;
    const cv::Mat image = render_sweep(world, kCir204h, mid, step, false, azimuths, 20 + k);
    odometry.process({&image, &azimuths, kCir204h.res_m, false});
  }
  cv::Mat blank(kCir204h.azimuths, kCir204h.bins, CV_8UC1, cv::Scalar(0));
  std::vector<double> azimuths(kCir204h.azimuths, 0.0);
  for (int i = 0; i < kCir204h.azimuths; ++i) azimuths[i] = 2.0 * kPi * i / kCir204h.azimuths;
  const core::OdometryStep out = odometry.process({&blank, &azimuths, kCir204h.res_m, false});
  EXPECT_EQ(out.status, core::OdometryStatus::kFailed);
  EXPECT_EQ(out.features, 0);
  EXPECT_NEAR(out.step.x, step.x, 0.03);  // the constant-velocity prediction
  const core::RadarOdometryParams defaults;
  EXPECT_DOUBLE_EQ(out.covariance(0, 0), std::pow(defaults.fallback_sigma_xy_m, 2));
  EXPECT_DOUBLE_EQ(out.covariance(2, 2), std::pow(defaults.fallback_sigma_theta_rad, 2));
}

TEST(RadarOdometryParams, JsonRoundTripsAndRejectsUnknownKeysByName) {
  core::RadarOdometryParams p;
  p.features.max_points_per_azimuth = 7;
  p.icp.kernel = core::RobustKernel::kCauchy;
  p.icp.metric = core::IcpMetric::kPointToPoint;
  p.icp.max_correspondence_m = {3.0, 1.0};
  p.keyframe_rotation_rad = 2.0 * kDeg;
  p.local_map_keyframes = 1;
  const nlohmann::json j = core::to_json(p);
  EXPECT_DOUBLE_EQ(j.at("keyframe_rotation_deg").get<double>(), 2.0);
  const core::RadarOdometryParams q = core::radar_odometry_params_from_json(j);
  EXPECT_EQ(core::to_json(q), j);
  EXPECT_EQ(q.icp.kernel, core::RobustKernel::kCauchy);
  EXPECT_EQ(q.icp.metric, core::IcpMetric::kPointToPoint);
  EXPECT_NEAR(q.keyframe_rotation_rad, p.keyframe_rotation_rad, 1e-15);

  auto message = [](const nlohmann::json& bad) {
    try {
      core::radar_odometry_params_from_json(bad, "odo.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"keyframes", 3}}), "odo.json: unknown key 'keyframes'");
  EXPECT_EQ(message({{"icp", {{"kernel_scale_m", 0.3}}}}),
            "odo.json: unknown key 'icp.kernel_scale_m'");
  EXPECT_NE(message({{"icp", {{"kernel", "tukey"}}}}).find("icp.kernel"), std::string::npos);
  EXPECT_NE(message({{"features", {{"min_range_m", "near"}}}}).find("features.min_range_m"),
            std::string::npos);
  EXPECT_NE(message({{"local_map_keyframes", 0}}).find("local_map_keyframes"), std::string::npos);
  EXPECT_EQ(core::to_json(core::radar_odometry_params_from_json(nlohmann::json::object())),
            core::to_json(core::RadarOdometryParams{}));
}

}  // namespace
