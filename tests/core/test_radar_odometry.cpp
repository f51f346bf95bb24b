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

#include "polar_sweep.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/odometry/icp.hpp"
#include "rall/core/odometry/radar_features.hpp"
#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/robotcar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "shared_data.hpp"
#include "synthetic_sweeps.hpp"

namespace {

using namespace rall;
using namespace rall::test::sweeps;
using core::Pose2;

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
    const core::PolarScan view = test::polar_sweep(image, azimuths, c.sensor.res_m, c.ccw);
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
  std::vector<core::PolarScan> scans;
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
    core::PolarScan view = scan;
    view.azimuth_ccw = ccw;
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
  const core::PolarScan scan = datasets::read_mulran_ray_csv(ray);
  const int k = 4;
  cv::Mat turned(scan.intensities.size(), CV_8UC1);
  for (int i = 0; i < scan.intensities.rows; ++i)
    scan.intensities.row(i).copyTo(turned.row((i + k) % scan.intensities.rows));
  const double expected = k * 2.0 * kPi / scan.azimuth_count();
  core::RadarOdometryParams params;
  params.motion_compensation = false;  // the turn happened between the sweeps, not during
  for (bool ccw : {false, true}) {
    core::RadarOdometry odometry(params);
    const auto first =
        odometry.process(test::polar_sweep(scan.intensities, scan.azimuths_rad, 0.05952, ccw));
    EXPECT_GT(first.features, 300);
    const auto out = odometry.process(test::polar_sweep(turned, scan.azimuths_rad, 0.05952, ccw));
    ASSERT_EQ(out.status, core::OdometryStatus::kOk);
    EXPECT_NEAR(out.step.theta, ccw ? -expected : expected, 0.05 * kDeg) << "ccw " << ccw;
    EXPECT_NEAR(out.step.x, 0.0, 0.02);
    EXPECT_NEAR(out.step.y, 0.0, 0.02);
  }
}

TEST(RadarOdometry, AStandingSensorStaysPutWithoutNewKeyframes) {
  const auto world = synthetic_world();
  std::vector<double> azimuths;
  const cv::Mat image = render_sweep(world, kCts350x, {}, {}, false, azimuths, 5);
  const core::PolarScan view = test::polar_sweep(image, azimuths, kCts350x.res_m, false);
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

TEST(RadarOdometry, AnEmptySweepIsDegenerateWithThePredictionAndTheFallbackCovariance) {
  const auto world = synthetic_world();
  const Pose2 step{1.5, 0.0, 1.0 * kDeg};
  core::RadarOdometry odometry;
  Pose2 mid{};
  for (int k = 0; k < 3; ++k, mid = core::compose(mid, step)) {
    std::vector<double> azimuths;
    const cv::Mat image = render_sweep(world, kCir204h, mid, step, false, azimuths, 20 + k);
    odometry.process(test::polar_sweep(image, azimuths, kCir204h.res_m, false));
  }
  cv::Mat blank(kCir204h.azimuths, kCir204h.bins, CV_8UC1, cv::Scalar(0));
  std::vector<double> azimuths(kCir204h.azimuths, 0.0);
  for (int i = 0; i < kCir204h.azimuths; ++i) azimuths[i] = 2.0 * kPi * i / kCir204h.azimuths;
  const core::OdometryStep out =
      odometry.process(test::polar_sweep(blank, azimuths, kCir204h.res_m, false));
  EXPECT_EQ(out.status, core::OdometryStatus::kDegenerate);
  EXPECT_TRUE(core::is_rejected(out.status));
  EXPECT_FALSE(out.keyframe);
  EXPECT_EQ(out.features, 0);
  EXPECT_DOUBLE_EQ(out.near_return_fraction, 1.0);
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
    } catch (const base::InputError& e) {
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
