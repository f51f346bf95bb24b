// Pose tracking end to end on a synthetic map with the MAD measurement: the sub-volume lattice
// of the large-offset search, the search itself, tracking, recovery from a kidnapping, and the
// whole-sequence loop (track_sequence).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "rall/core/model_inputs.hpp"
#include "rall/core/tracking/offset_search.hpp"
#include "rall/core/tracking/pose_tracker.hpp"
#include "rall/core/tracking/track_sequence.hpp"
#include "tracking_fixtures.hpp"

using namespace rall::core;
using namespace rall::test::tracking;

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
  params.filter = TrackingFilter::kKalman;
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
  EXPECT_THROW(tracking_filter_from_name("ukf"), std::invalid_argument);
  for (const char* name : {"kf", "mcl", "ro"})
    EXPECT_EQ(tracking_filter_name(tracking_filter_from_name(name)), name);
  PoseTrackerParams kf;
  EXPECT_THROW(PoseTracker(kf, nullptr, nullptr), std::invalid_argument);
  PoseTrackerParams ro;
  ro.filter = TrackingFilter::kOdometryOnly;
  EXPECT_NO_THROW(PoseTracker(ro, nullptr, nullptr));
}

namespace {

// Throws when asked for frame 6.
class FailingSource : public BlockMapSource {
 public:
  using BlockMapSource::BlockMapSource;
  PolarScan scan(int frame) override {
    if (frame == 6) throw std::runtime_error("frame 6 is unreadable");
    return BlockMapSource::scan(frame);
  }
};

}  // namespace

TEST(TrackSequence, RecordsEveryFrameAndRecoversFromTheKidnappingItIsAskedFor) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  BlockMapSource source(m, c);
  const TrackRecord r = track_sequence(kidnapped_run(), source, mad.get(), nullptr);
  ASSERT_EQ(r.estimates.size(), 24u);
  ASSERT_EQ(r.covariances.size(), 24u);
  ASSERT_EQ(r.timings.size(), 24u);
  EXPECT_EQ(r.nis.size(), 24u);
  for (int k = 0; k < 24; ++k) EXPECT_EQ(r.gt[k].x, route(k + 2).x);
  for (int f = 2; f < 10; ++f) EXPECT_LT(distance(r.estimates[f - 2], route(f)), 1.0) << f;
  ASSERT_FALSE(r.recoveries.empty());
  EXPECT_GE(r.recoveries.front().frame, 10);
  EXPECT_LT(distance(r.estimates.back(), route(25)), 1.0);
}

TEST(TrackSequence, OdometryAloneIsTheRecordedStepsComposed) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  BlockMapSource source(m, c);
  TrackSequenceOptions options;
  options.first_frame = 0;
  options.end_frame = 12;
  options.odometry = OdometrySource::kRecorded;
  options.tracker.filter = TrackingFilter::kOdometryOnly;
  const TrackRecord r = track_sequence(options, source, nullptr, nullptr);
  ASSERT_EQ(r.estimates.size(), 12u);
  EXPECT_TRUE(r.nis.empty());
  Pose2 dead_reckoned = route(0);
  for (int f = 0; f < 12; ++f) {
    if (f > 0) dead_reckoned = compose(dead_reckoned, source.recorded_step(f));
    EXPECT_NEAR(r.estimates[f].x, dead_reckoned.x, 1e-9) << f;
    EXPECT_NEAR(r.estimates[f].theta, dead_reckoned.theta, 1e-12) << f;
  }
  EXPECT_THROW(odometry_source_from_name("gps"), std::invalid_argument);
}

TEST(TrackSequence, OverlappedFramesGiveTheSequentialRecordBitForBit) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  BlockMapSource source(m, c);
  TrackSequenceOptions options = kidnapped_run();
  options.pipelining = FramePipelining::kSequential;
  const TrackRecord a = track_sequence(options, source, mad.get(), nullptr);
  options.pipelining = FramePipelining::kOverlapped;
  const TrackRecord b = track_sequence(options, source, mad.get(), nullptr);
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (std::size_t k = 0; k < a.estimates.size(); ++k) {
    EXPECT_EQ(a.estimates[k].x, b.estimates[k].x) << k;
    EXPECT_EQ(a.estimates[k].y, b.estimates[k].y) << k;
    EXPECT_EQ(a.estimates[k].theta, b.estimates[k].theta) << k;
    EXPECT_EQ(a.covariances[k], b.covariances[k]) << k;
    EXPECT_GT(b.timings[k].wall_ms, 0.0) << k;
  }
  EXPECT_EQ(a.nis, b.nis);
  EXPECT_TRUE(a.recoveries == b.recoveries);
  EXPECT_FALSE(b.recoveries.empty());
  EXPECT_EQ(frame_pipelining_from_name("overlap"), FramePipelining::kOverlapped);
  EXPECT_EQ(frame_pipelining_from_name("sequential"), FramePipelining::kSequential);
  EXPECT_THROW(frame_pipelining_from_name("parallel"), std::invalid_argument);
}

TEST(TrackSequence, AFrameThatFailsOnTheSecondThreadFailsTheRun) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  FailingSource source(m, c);
  for (FramePipelining p : {FramePipelining::kSequential, FramePipelining::kOverlapped}) {
    TrackSequenceOptions options = kidnapped_run();
    options.pipelining = p;
    try {
      track_sequence(options, source, mad.get(), nullptr);
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "frame 6 is unreadable");
    }
  }
}
