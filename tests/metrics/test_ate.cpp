#include <gtest/gtest.h>

#include <cmath>

#include "rall/metrics/ate.hpp"

using namespace rall::metrics;

namespace {

Trajectory line(int n, double step, double scale = 1.0) {
  Trajectory t;
  for (int i = 0; i < n; ++i) t.poses.push_back(pose_from_xytheta(scale * step * i, 0, 0));
  return t;
}

}  // namespace

TEST(Ate, StraightLineWithScaleErrorNoAlignment) {
  const Trajectory gt = line(11, 1.0), est = line(11, 1.0, 1.1);
  // errors 0.1 i for i = 0..10: RMSE = 0.1 sqrt(mean(i^2)) = 0.1 sqrt(35); median = 0.5.
  const AteResult r = compute_ate(gt, est, Alignment::kNone);
  EXPECT_NEAR(r.trans_rmse_m, 0.1 * std::sqrt(35.0), 1e-12);
  EXPECT_NEAR(r.trans_median_m, 0.5, 1e-12);
  EXPECT_NEAR(r.rot_rmse_deg, 0.0, 1e-12);
  EXPECT_EQ(r.frames, 11u);
}

TEST(Ate, Sim3RemovesScaleSe3DoesNot) {
  const Trajectory gt = line(11, 1.0), est = line(11, 1.0, 1.1);
  EXPECT_NEAR(compute_ate(gt, est, Alignment::kSim3).trans_rmse_m, 0.0, 1e-9);
  const AlignmentResult fit = fit_alignment(gt, est, Alignment::kSim3);
  EXPECT_NEAR(fit.scale, 1.0 / 1.1, 1e-9);
  // SE(3) can only centre the line: errors 0.1 |i - 5|, RMSE = 0.1 sqrt(10).
  EXPECT_NEAR(compute_ate(gt, est, Alignment::kSe3).trans_rmse_m, 0.1 * std::sqrt(10.0), 1e-9);
}

TEST(Ate, FirstAndSe2UndoARigidMotion) {
  Trajectory gt, est;
  const Pose3 offset = pose_from_xytheta(50, -20, 0.7);
  for (int i = 0; i < 30; ++i) {
    gt.poses.push_back(pose_from_xytheta(i * 1.0, std::sin(i * 0.3) * 5, i * 0.05));
    est.poses.push_back(offset * gt.poses.back());
  }
  EXPECT_GT(compute_ate(gt, est, Alignment::kNone).trans_rmse_m, 10.0);
  EXPECT_NEAR(compute_ate(gt, est, Alignment::kFirst).trans_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(compute_ate(gt, est, Alignment::kFirst).rot_rmse_deg, 0.0, 1e-6);
  EXPECT_NEAR(compute_ate(gt, est, Alignment::kSe2).trans_rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(compute_ate(gt, est, Alignment::kSe2).rot_rmse_deg, 0.0, 1e-6);
}

TEST(Ate, RotationDifferencesWrapAtPlusMinus180) {
  Trajectory gt, est;
  for (int i = 0; i < 20; ++i) {
    const double heading = (170.0 + i) * M_PI / 180.0;  // crosses +-180 at i = 10
    gt.poses.push_back(pose_from_xytheta(i, 0, heading));
    est.poses.push_back(pose_from_xytheta(i, 0, heading + 2.0 * M_PI / 180.0));
  }
  const AteResult r = compute_ate(gt, est, Alignment::kNone);
  EXPECT_NEAR(r.rot_rmse_deg, 2.0, 1e-9);
  EXPECT_NEAR(r.rot_median_deg, 2.0, 1e-9);
}

TEST(Ate, EvaluatesTheCommonPrefix) {
  const Trajectory gt = line(10, 1.0), est = line(7, 1.0, 2.0);
  const AteResult r = compute_ate(gt, est, Alignment::kNone);
  EXPECT_EQ(r.frames, 7u);
  EXPECT_NEAR(r.trans_median_m, 3.0, 1e-12);  // errors 0..6
}
