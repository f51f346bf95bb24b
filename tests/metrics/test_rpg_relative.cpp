#include <gtest/gtest.h>

#include <cmath>

#include "rall/metrics/rpg_relative.hpp"
#include "straight_track.hpp"

using namespace rall::metrics;

using test::straight_track;

TEST(RpgRelative, DefaultLengthsArePercentagesTruncated) {
  const auto lengths = rpg_default_lengths(1234.5678, {0.1, 0.2, 0.3, 0.4, 0.5});
  ASSERT_EQ(lengths.size(), 5u);
  EXPECT_DOUBLE_EQ(lengths[0], 123.45);
  EXPECT_DOUBLE_EQ(lengths[2], 370.37);
  EXPECT_DOUBLE_EQ(lengths[4], 617.28);
}

TEST(RpgRelative, Sim3ScaleCancelsAUniformScaleError) {
  Trajectory gt, est;
  straight_track(1001, 1.02, 0.0, gt, est);  // path of 1000 m
  const RpgResult r = compute_rpg_relative(gt, est);
  EXPECT_EQ(r.align, Alignment::kSim3);
  EXPECT_NEAR(r.scale, 1.0 / 1.02, 1e-9);
  EXPECT_NEAR(r.path_length_m, 1000.0, 1e-9);
  ASSERT_EQ(r.lengths_m.size(), 5u);
  EXPECT_DOUBLE_EQ(r.lengths_m[0], 100.0);
  EXPECT_NEAR(r.trans_pct_mean, 0.0, 1e-9);
}

TEST(RpgRelative, WithoutScaleTheErrorIsTheScaleAndNearEndSegmentsCount) {
  Trajectory gt, est;
  straight_track(1001, 1.02, 0.0, gt, est);
  RpgOptions options;
  options.align = Alignment::kNone;
  options.lengths_m = {100.0};
  const RpgResult r = compute_rpg_relative(gt, est, options);
  ASSERT_EQ(r.per_length.size(), 1u);
  // Ends within 0.2 L of the target are accepted, strictly: starts 0..919 (start 920 would need
  // index 1020; the last index 1000 is exactly 20 m short, which is not < 20).
  EXPECT_EQ(r.per_length[0].segments, 920u);
  // Full segments err by 2 %; the shortened ones near the end by 2 % of their own length.
  double expected = 0;
  for (int start = 0; start < 920; ++start) {
    const double actual = std::min(100, 1000 - start);
    expected += 0.02 * actual / 100.0 * 100.0;
  }
  EXPECT_NEAR(r.per_length[0].trans_pct_mean, expected / 920.0, 1e-9);
  EXPECT_NEAR(r.per_length[0].trans_pct_median, 2.0, 1e-9);
  EXPECT_NEAR(r.per_length[0].yaw_deg_mean, 0.0, 1e-12);
}

TEST(RpgRelative, YawErrorOfAConstantBias) {
  Trajectory gt, est;
  const double bias = 0.0005;
  straight_track(1001, 1.0, bias, gt, est);
  RpgOptions options;
  options.align = Alignment::kNone;
  options.lengths_m = {200.0};
  const RpgResult r = compute_rpg_relative(gt, est, options);
  // A full segment of 200 frames turns 200 * bias too much.
  EXPECT_NEAR(r.per_length[0].yaw_deg_median, 200 * bias * 180 / M_PI, 1e-9);
}

TEST(RpgRelative, StationaryRunsPickTheEarliestEnd) {
  // Drives 50 m, then stands for three more frames at 50 m. Every end is the first frame of the
  // stop (index 50), as the tool's strict "<" scan keeps the earliest of equal distances.
  Trajectory gt;
  for (int i = 0; i <= 50; ++i) gt.poses.push_back(pose_from_xytheta(i, 0, 0));
  for (int k = 0; k < 3; ++k) gt.poses.push_back(pose_from_xytheta(50, 0, 0));
  RpgOptions options;
  options.align = Alignment::kNone;
  options.lengths_m = {50.0};

  Trajectory late_wrong = gt;  // only the later stop frames are off
  for (std::size_t k = 51; k <= 53; ++k) late_wrong.poses[k].translation().y() = 5.0;
  const RpgResult r = compute_rpg_relative(gt, late_wrong, options);
  EXPECT_EQ(r.per_length[0].segments, 10u);  // starts 0..9 are within 0.2 L = 10 m of an end
  EXPECT_EQ(r.per_length[0].trans_pct_mean, 0.0);

  Trajectory first_wrong = gt;  // the frame that is used is off
  first_wrong.poses[50].translation().y() = 5.0;
  EXPECT_GT(compute_rpg_relative(gt, first_wrong, options).per_length[0].trans_pct_mean, 1.0);
}
