// Pairing by timestamp: evo's nearest-stamp rule within t_max_diff and t_offset, one to one.
#include <gtest/gtest.h>

#include "rall/metrics/association.hpp"

namespace {

using namespace rall::metrics;

TEST(Association, PairsTheNearestStampWithinTheLimit) {
  // GT at 4 Hz; the estimate at 2 Hz, 20 ms late, plus one stamp far from any GT.
  const std::vector<double> gt = {0.0, 0.25, 0.5, 0.75, 1.0, 1.25};
  const std::vector<double> est = {0.02, 0.52, 1.02, 3.0};
  const Association a = associate_by_stamp(gt, est, {0.05, 0.0});
  EXPECT_EQ(a.gt_index, (std::vector<std::size_t>{0, 2, 4}));
  EXPECT_EQ(a.est_index, (std::vector<std::size_t>{0, 1, 2}));
  EXPECT_EQ(a.gt_unmatched, 3u);
  EXPECT_EQ(a.est_unmatched, 1u);
  EXPECT_NEAR(a.max_abs_diff_s, 0.02, 1e-12);
  // Too tight a limit keeps nothing; the offset removes the lag.
  EXPECT_TRUE(associate_by_stamp(gt, est, {0.01, 0.0}).gt_index.empty());
  const Association shifted = associate_by_stamp(gt, est, {0.001, -0.02});
  EXPECT_EQ(shifted.gt_index.size(), 3u);
  EXPECT_LT(shifted.max_abs_diff_s, 1e-9);
}

TEST(Association, IsOneToOneWithTheCloserStampKept) {
  // Two GT stamps whose nearest estimate is the same one: evo would pair both.
  const std::vector<double> gt = {0.9, 1.04, 5.0, 6.0};
  const std::vector<double> est = {1.0, 7.0, 8.0, 9.0, 10.0};
  const Association a = associate_by_stamp(gt, est, {0.2, 0.0});
  EXPECT_EQ(a.gt_index, (std::vector<std::size_t>{1}));
  EXPECT_EQ(a.est_index, (std::vector<std::size_t>{0}));
}

TEST(Association, RefusesStampsThatDecrease) {
  EXPECT_THROW(associate_by_stamp({0.0, 1.0}, {1.0, 0.5}), std::invalid_argument);
}

TEST(Association, SelectKeepsPosesAndStampsInPairOrder) {
  Trajectory t;
  for (int i = 0; i < 4; ++i) {
    t.poses.push_back(pose_from_xytheta(i, 0, 0));
    t.stamps_s.push_back(0.5 * i);
  }
  const Trajectory s = select_poses(t, {1, 3});
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.poses[1].translation().x(), 3.0);
  EXPECT_DOUBLE_EQ(s.stamps_s[0], 0.5);
}

}  // namespace
