#include <gtest/gtest.h>

#include <cmath>

#include "rall/metrics/nees.hpp"
#include "rall/metrics/offset_error.hpp"
#include "rall/metrics/rpe.hpp"
#include "rall/metrics/stats.hpp"

using namespace rall::metrics;

TEST(Rpe, ConstantStepErrorHasZeroDeviation) {
  Trajectory gt, est;
  for (int i = 0; i < 50; ++i) {
    gt.poses.push_back(pose_from_xytheta(i, 0, 0));
    est.poses.push_back(pose_from_xytheta(1.1 * i, 0, 0));
  }
  const RpeResult r = compute_rpe(gt, est);
  EXPECT_EQ(r.pairs, 49u);
  EXPECT_NEAR(r.trans_mean_m, 0.1, 1e-12);
  EXPECT_NEAR(r.trans_std_m, 0.0, 1e-12);
  EXPECT_NEAR(r.trans_rmse_m, 0.1, 1e-12);
  EXPECT_NEAR(r.rot_mean_deg, 0.0, 1e-12);
}

TEST(Rpe, PureRotationAcrossTheWrap) {
  Trajectory gt, est;
  for (int i = 0; i < 40; ++i) {  // spins past +-180 several times
    gt.poses.push_back(pose_from_xytheta(0, 0, wrap_angle(i * 10.0 * M_PI / 180)));
    est.poses.push_back(pose_from_xytheta(0, 0, wrap_angle(i * 11.0 * M_PI / 180)));
  }
  const RpeResult r = compute_rpe(gt, est);
  EXPECT_NEAR(r.rot_mean_deg, 1.0, 1e-9);
  EXPECT_NEAR(r.rot_std_deg, 0.0, 1e-9);
  EXPECT_NEAR(r.trans_mean_m, 0.0, 1e-12);
}

TEST(Rpe, MeanStdRmseOfAlternatingErrors) {
  // Step errors alternate 0 and 0.2 m: mean 0.1, population std 0.1, RMSE sqrt(0.02).
  Trajectory gt, est;
  double x = 0;
  for (int i = 0; i < 11; ++i) {
    gt.poses.push_back(pose_from_xytheta(i, 0, 0));
    est.poses.push_back(pose_from_xytheta(x, 0, 0));
    x += (i % 2 == 0) ? 1.0 : 1.2;
  }
  const RpeResult r = compute_rpe(gt, est);
  EXPECT_NEAR(r.trans_mean_m, 0.1, 1e-12);
  EXPECT_NEAR(r.trans_std_m, 0.1, 1e-12);
  EXPECT_NEAR(r.trans_rmse_m, std::sqrt(0.02), 1e-12);
}

TEST(Nees, HandComputedValuesAndChiSquareFraction) {
  Trajectory gt, est;
  std::vector<Cov3> covs;
  // Errors (1, 0, 0), (0, 2, 0), (0, 0, 0.1) against sigma 1 m, 1 m, 0.1 rad: NEES 1, 4, 1.
  // A fourth frame errs 3 m in x: NEES 9, outside the 7.81 bound.
  const double ex[] = {1, 0, 0, 3}, ey[] = {0, 2, 0, 0}, eth[] = {0, 0, 0.1, 0};
  for (int i = 0; i < 4; ++i) {
    gt.poses.push_back(pose_from_xytheta(10 * i, 0, 3.1));
    est.poses.push_back(pose_from_xytheta(10 * i + ex[i], ey[i], 3.1 + eth[i]));
    covs.push_back(Eigen::Vector3d(1, 1, 0.01).asDiagonal());
  }
  const NeesResult r = compute_nees(gt, est, covs);
  EXPECT_NEAR(r.mean, (1 + 4 + 1 + 9) / 4.0, 1e-9);
  EXPECT_NEAR(r.frac_in_chi2_95, 0.75, 1e-12);
}

TEST(Nees, HeadingErrorIsWrapped) {
  Trajectory gt, est;
  gt.poses.push_back(pose_from_xytheta(0, 0, M_PI - 0.05));
  est.poses.push_back(pose_from_xytheta(0, 0, -M_PI + 0.05));  // 0.1 rad apart, not 2 pi - 0.1
  const NeesResult r = compute_nees(gt, est, {Eigen::Vector3d(1, 1, 0.01).asDiagonal()});
  EXPECT_NEAR(r.mean, 1.0, 1e-9);
}

TEST(Nees, NonPositiveCovarianceIsRejected) {
  Trajectory gt, est;
  gt.poses.push_back(pose_from_xytheta(0, 0, 0));
  est.poses.push_back(pose_from_xytheta(1, 0, 0));
  EXPECT_THROW(compute_nees(gt, est, {Eigen::Vector3d(1, -1, 1).asDiagonal()}),
               std::invalid_argument);
}

TEST(OffsetError, MeanAbsolutePerAxisWithWrappedHeading) {
  const std::vector<Offset> est = {{1.0, -0.5, 0.0}, {-2.0, 0.5, M_PI - 0.01}};
  const std::vector<Offset> truth = {{0.0, 0.0, 0.02}, {-1.0, 0.0, -M_PI + 0.01}};
  const OffsetErrorResult r = compute_offset_error(est, truth);
  EXPECT_NEAR(r.x_mean_abs_m, 1.0, 1e-12);
  EXPECT_NEAR(r.y_mean_abs_m, 0.5, 1e-12);
  EXPECT_NEAR(r.theta_mean_abs_deg, 0.02 * 180 / M_PI, 1e-9);  // (0.02 + 0.02) / 2
  EXPECT_THROW(compute_offset_error(est, {truth[0]}), std::invalid_argument);
}

TEST(Stats, NumpyConventions) {
  EXPECT_DOUBLE_EQ(median_of({3, 1, 2, 10}), 2.5);
  EXPECT_DOUBLE_EQ(median_of({5, 1, 3}), 3.0);
  EXPECT_DOUBLE_EQ(std_of({1, 3}), 1.0);
  EXPECT_DOUBLE_EQ(rmse_of({3, 4}), std::sqrt(12.5));
  EXPECT_TRUE(std::isnan(mean_of({})));
}

// evo's pair rules: consecutive pairs step by delta, --all_pairs starts at every pose; in metres
// the GT path decides (here 1 m per pose), and an estimate 10 % long errs 10 % of delta.
TEST(Rpe, DeltaInFramesAndMetresWithAndWithoutAllPairs) {
  Trajectory gt, est;
  for (int i = 0; i < 7; ++i) {
    gt.poses.push_back(pose_from_xytheta(i, 0, 0));
    est.poses.push_back(pose_from_xytheta(1.1 * i, 0, 0));
  }
  using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;
  EXPECT_EQ(rpe_pairs(gt, 7, {2, RpeUnit::kFrames, false}), (Pairs{{0, 2}, {2, 4}, {4, 6}}));
  EXPECT_EQ(rpe_pairs(gt, 7, {2, RpeUnit::kFrames, true}).size(), 5u);
  EXPECT_EQ(rpe_pairs(gt, 7, {2, RpeUnit::kMetres, false}), (Pairs{{2, 4}, {4, 6}}));
  EXPECT_EQ(rpe_pairs(gt, 7, {2, RpeUnit::kMetres, true}),
            (Pairs{{0, 2}, {1, 3}, {2, 4}, {3, 5}, {4, 6}}));
  // 2.5 m: no pose lies within the 10 % tolerance of any start.
  EXPECT_TRUE(rpe_pairs(gt, 7, {2.5, RpeUnit::kMetres, true}).empty());
  const RpeResult r = compute_rpe(gt, est, {3, RpeUnit::kMetres, true});
  EXPECT_EQ(r.pairs, 4u);
  EXPECT_NEAR(r.trans_mean_m, 0.3, 1e-12);
  EXPECT_THROW(rpe_pairs(gt, 7, {0, RpeUnit::kFrames, false}), std::invalid_argument);
  EXPECT_EQ(parse_rpe_unit("m"), RpeUnit::kMetres);
  EXPECT_THROW(parse_rpe_unit("deg"), std::invalid_argument);
}
