#include <gtest/gtest.h>

#include <cmath>

#include "rall/metrics/kitti_drift.hpp"
#include "straight_track.hpp"

using namespace rall::metrics;

using test::straight_track;

TEST(KittiDrift, ScaleErrorOnAStraightLine) {
  Trajectory gt, est;
  straight_track(1000, 1.01, 0.0, gt, est);
  const KittiResult r = compute_kitti_drift(gt, est);
  // A segment of length L ends at the first frame beyond L, i.e. L + 1 m away: error 0.01 (L+1).
  const KittiLengthStats& s100 = r.per_length.at(100);
  EXPECT_NEAR(s100.trans_pct, 1.0 * 101.0 / 100.0, 1e-9);
  EXPECT_EQ(s100.segments, 90u);  // starts 0, 10, ..., 890 (end index 999 at most)
  EXPECT_NEAR(r.per_length.at(800).trans_pct, 801.0 / 800.0, 1e-9);
  EXPECT_EQ(r.per_length.at(800).segments, 20u);  // starts 0..190
  EXPECT_NEAR(r.rot_deg_per_m, 0.0, 1e-12);
  std::size_t total = 0;
  for (const auto& [length, stats] : r.per_length) total += stats.segments;
  EXPECT_EQ(total, r.segments);
}

TEST(KittiDrift, ConstantYawRateBias) {
  Trajectory gt, est;
  const double bias = 0.001;  // rad per frame
  straight_track(1000, 1.0, bias, gt, est);
  const KittiResult r = compute_kitti_drift(gt, est, {100});
  // Over a 101-frame segment the heading error is 101 * bias.
  EXPECT_NEAR(r.rot_deg_per_m, 101.0 * bias / 100.0 * 180.0 / M_PI, 1e-9);
  EXPECT_NEAR(r.rot_deg_per_100m, 100.0 * r.rot_deg_per_m, 1e-12);
  EXPECT_GT(r.trans_pct, 0.0);
}

TEST(KittiDrift, CircleIsExactWhenTheEstimateIsTheGroundTruth) {
  Trajectory gt;
  for (int i = 0; i < 4000; ++i) {
    const double a = i * 0.005;
    gt.poses.push_back(pose_from_xytheta(200 * std::cos(a), 200 * std::sin(a), a + M_PI / 2));
  }
  const KittiResult r = compute_kitti_drift(gt, gt);
  EXPECT_GT(r.segments, 0u);
  EXPECT_NEAR(r.trans_pct, 0.0, 1e-9);
  EXPECT_NEAR(r.rot_deg_per_m, 0.0, 1e-7);
}

TEST(KittiDrift, PureRotationHasNoSegments) {
  Trajectory gt, est;
  for (int i = 0; i < 100; ++i) {
    gt.poses.push_back(pose_from_xytheta(0, 0, 0.1 * i));
    est.poses.push_back(pose_from_xytheta(0, 0, 0.11 * i));
  }
  const KittiResult r = compute_kitti_drift(gt, est);
  EXPECT_EQ(r.segments, 0u);
  EXPECT_EQ(r.trans_pct, 0.0);
}

TEST(KittiDrift, UsesTheFullSe3Motion) {
  // Same planar track, but the estimate climbs 1 cm per metre: only z differs.
  Trajectory gt, est;
  for (int i = 0; i < 300; ++i) {
    gt.poses.push_back(pose_from_xytheta(i, 0, 0));
    Pose3 p = pose_from_xytheta(i, 0, 0);
    p.translation().z() = 0.01 * i;
    est.poses.push_back(p);
  }
  const KittiResult r = compute_kitti_drift(gt, est, {100});
  EXPECT_NEAR(r.trans_pct, 1.01, 1e-9);
}
