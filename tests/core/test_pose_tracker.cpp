// Pose tracking end to end on a synthetic map with the MAD measurement: the sub-volume lattice
// of the large-offset search, the search itself, tracking, and recovery from a kidnapping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "block_map.hpp"
#include "rall/core/model_inputs.hpp"
#include "rall/core/tracking/offset_search.hpp"
#include "rall/core/tracking/pose_tracker.hpp"

using namespace rall::core;

namespace {

constexpr double kDeg = M_PI / 180.0;

// 600 m square: random blocks, so every place looks different.
struct BlockMap : rall::test::BlockMap {
  BlockMap() : rall::test::BlockMap(1200, 1800, 14, 24, 21) {}
};

ModelConfig tracking_config() {
  ModelConfig c = preset_config("quick");  // 5^3 over ±4 m / ±4°
  c.image_px = 128;
  c.patch_grid = 4;
  c.threads = 1;
  return c;
}

Pose2 route(int frame) {
  return {-100.0 + 2.5 * frame, 20.0 * std::sin(0.02 * frame), 0.3 + 0.01 * frame};
}

double distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

TEST(OffsetSearch, SubvolumesContinueTheCandidateLattice) {
  const ModelConfig c = tracking_config();
  const auto centres = subvolume_centres(c, {18.0, 18.0});
  // Grid step 2 m, span 10 m: centres at 0, ±10, ±20 on each axis cover ±24 m.
  ASSERT_EQ(centres.size(), 125u);
  EXPECT_DOUBLE_EQ(centres.front().x, -20.0);
  EXPECT_DOUBLE_EQ(centres.back().theta, 20.0 * kDeg);
  EXPECT_EQ(subvolume_centres(c, {4.0, 4.0}).size(), 1u);
  EXPECT_THROW(subvolume_centres(c, {0.0, 4.0}), std::invalid_argument);
}

TEST(OffsetSearch, FindsALargeOffsetWithTheMadMeasurement) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  const Pose2 truth = route(10);
  const cv::Mat scan = model_map_crop(m.image, m.info, truth, c);
  const Pose2 d{-9.0, 11.0, -12.0 * kDeg};  // far outside one ±4 m / ±4° volume
  const Pose2 prior = prior_for_offset(truth, d);
  const auto crop = [&](const Pose2& p) { return model_map_crop(m.image, m.info, p, c); };
  const OffsetSearchResult r = search_offset(*mad, scan, crop, prior, {14.0, 14.0});
  EXPECT_LT(distance(r.pose, truth), 1.5);
  EXPECT_LT(std::abs(wrap_angle(r.pose.theta - truth.theta)), 2.0 * kDeg);
  EXPECT_EQ(r.subvolumes, 27);
}

TEST(PoseTracker, RecoversFromAKidnapping) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  PoseTrackerParams params;
  params.filter = "kf";
  params.lost_std_fraction = 0.8;  // the kidnapped MAD volume goes flat; NIS alone misses it
  PoseTracker tracker(params, mad.get(),
                      [&](const Pose2& p) { return model_map_crop(m.image, m.info, p, c); });
  tracker.initialize(route(0));
  const int kidnap_at = 8, allowed_frames = 6;  // re-converged within 6 frames of the jump
  int recovered_at = -1;
  for (int f = 0; f < 24; ++f) {
    if (f == kidnap_at) tracker.kidnap(compose(route(f), {15.0, 0.0, 10.0 * kDeg}));
    const auto step = f > 0 ? std::optional<Pose2>(between(route(f - 1), route(f))) : std::nullopt;
    const TrackerStep s =
        tracker.process(step, [&] { return model_map_crop(m.image, m.info, route(f), c); });
    const double err = distance(s.estimate, route(f));
    if (f < kidnap_at) {
      EXPECT_LT(err, 1.0) << "frame " << f;
    }
    if (f > kidnap_at && recovered_at < 0 && err < 1.0) recovered_at = f;
    if (recovered_at >= 0) {
      EXPECT_LT(err, 1.0) << "frame " << f << " after re-converging";
    }
  }
  ASSERT_GE(recovered_at, 0) << "never re-converged";
  std::printf("re-converged %d frames after the kidnapping\n", recovered_at - kidnap_at);
  EXPECT_LE(recovered_at - kidnap_at, allowed_frames);
}

TEST(PoseTracker, WithoutRecoveryAKidnappedFilterStaysLost) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  PoseTrackerParams params;
  params.recover = false;
  PoseTracker tracker(params, mad.get(),
                      [&](const Pose2& p) { return model_map_crop(m.image, m.info, p, c); });
  tracker.initialize(route(0));
  tracker.kidnap(compose(route(0), {15.0, 0.0, 10.0 * kDeg}));
  double err = 0;
  for (int f = 1; f < 10; ++f) {
    const TrackerStep s = tracker.process(between(route(f - 1), route(f)), [&] {
      return model_map_crop(m.image, m.info, route(f), c);
    });
    err = distance(s.estimate, route(f));
  }
  EXPECT_GT(err, 5.0);
}

TEST(PoseTracker, RejectsAnUnknownFilterOrAMissingModel) {
  PoseTrackerParams unknown;
  unknown.filter = "ukf";
  EXPECT_THROW(PoseTracker(unknown, nullptr, nullptr), std::invalid_argument);
  PoseTrackerParams kf;
  EXPECT_THROW(PoseTracker(kf, nullptr, nullptr), std::invalid_argument);
  PoseTrackerParams ro;
  ro.filter = "ro";
  EXPECT_NO_THROW(PoseTracker(ro, nullptr, nullptr));
}
