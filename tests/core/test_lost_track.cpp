// Lost-track detection and recovery (pose_tracker.hpp) on the synthetic block map with the MAD
// measurement: the odometry's covariance as process noise, each trigger, the wait for an
// informative scan, the particle filter's recovery, and faults in the whole-sequence loop with
// its checkpoints.
#include <gtest/gtest.h>

#include <cmath>

#include "rall/core/tracking/pose_tracker.hpp"
#include "rall/core/tracking/track_sequence.hpp"
#include "tracking_fixtures.hpp"

using namespace rall::core;
using namespace rall::test::tracking;

namespace {

struct Fixture {
  BlockMap map;
  ModelConfig config = tracking_config();
  std::unique_ptr<MeasurementModel> mad = make_mad_measurement(config, 1);
  MapCropFn crop = [this](const Pose2& p) {
    return model_map_crop(map.image, map.info, p, config);
  };
  std::function<cv::Mat()> scan_at(int f) {
    return [this, f] { return crop(route(f)); };
  }
};

FrameInput step_into(int f, bool rejected = false) {
  FrameInput in;
  in.odometry = OdometryInput{between(route(f - 1), route(f)), std::nullopt, rejected};
  return in;
}

}  // namespace

TEST(LostTrack, TheOdometrysCovarianceIsTheProcessNoiseAboveTheFixedFloor) {
  Fixture fx;
  PoseTrackerParams params;
  params.filter = TrackingFilter::kOdometryOnly;
  PoseTracker tracker(params, nullptr, nullptr);
  tracker.initialize(route(0));
  FrameInput in = step_into(1);
  in.odometry->covariance = Eigen::Vector3d(1.0, 0.01, 1e-6).asDiagonal();
  TrackerStep s = tracker.process(in, nullptr);
  EXPECT_DOUBLE_EQ(s.process_sigma.x(), 1.0);              // the odometry's
  EXPECT_DOUBLE_EQ(s.process_sigma.y(), 0.2);              // the floor
  EXPECT_DOUBLE_EQ(s.process_sigma.z(), std::sqrt(3e-4));  // the floor
  EXPECT_NEAR(s.covariance(0, 0) - params.initial_covariance(0, 0), 1.0, 0.2);
  params.process_noise = ProcessNoise::kFixed;
  PoseTracker fixed(params, nullptr, nullptr);
  fixed.initialize(route(0));
  s = fixed.process(in, nullptr);
  EXPECT_DOUBLE_EQ(s.process_sigma.x(), 0.2);
}

TEST(LostTrack, ARunOfRejectedOdometryWaitsForAnInformativeScanAndSearches) {
  Fixture fx;
  PoseTrackerParams params;
  params.lost_std_fraction = 1.0;  // flat measurements never trip it here
  PoseTracker tracker(params, fx.mad.get(), fx.crop);
  tracker.initialize(route(0));
  for (int f = 1; f < 5; ++f) tracker.process(step_into(f), fx.scan_at(f));
  const int n = params.rejected_odometry_frames;
  int declared = -1, searched = -1;
  for (int f = 5; f < 5 + n + 3; ++f) {
    FrameInput in = step_into(f, true);
    in.scan_informative = f >= 5 + n + 1;  // blind until two frames after the trigger
    const TrackerStep s = tracker.process(in, fx.scan_at(f));
    if (s.declared_lost) {
      EXPECT_EQ(*s.declared_lost, LostTrigger::kRejectedOdometry);
      declared = f;
    }
    if (s.recovery) {
      searched = f;
      EXPECT_EQ(s.recovery->trigger, LostTrigger::kRejectedOdometry);
      EXPECT_EQ(s.recovery->frames_waited, searched - declared);
      EXPECT_LT(distance(s.recovery->after, route(f)), 1.0);
    }
  }
  EXPECT_EQ(declared, 5 + n - 1);
  EXPECT_EQ(searched, 5 + n + 1);
}

// Declared lost while on track (a run of rejected steps that were in fact right): the search's
// best sub-volume is the prediction's own, so with a margin it is declined at once and the
// filter goes on untouched. From 15 m away the search beats the prediction's sub-volume, a
// second search on the next scan confirms it, and the filter moves. If the filter itself jumps
// 8 m between the two searches (the first answer, carried along with it, then lies 8 m from the
// second's), the recovery is declined as unconfirmed.
TEST(LostTrack, ARecoveryMovesTheFilterOnlyWithAMarginAndASecondSearchThatAgrees) {
  Fixture fx;
  PoseTrackerParams params;
  params.lost_std_fraction = 1.0;
  params.recovery_min_gain = 0.05;
  enum class Case { kOnTrack, kKidnapped, kJumpBetweenSearches };
  for (const Case c : {Case::kOnTrack, Case::kKidnapped, Case::kJumpBetweenSearches}) {
    PoseTracker tracker(params, fx.mad.get(), fx.crop);
    tracker.initialize(route(0));
    for (int f = 1; f < 5; ++f) tracker.process(step_into(f), fx.scan_at(f));
    if (c != Case::kOnTrack) tracker.kidnap(compose(route(4), {15.0, 0.0, 0.0}));
    std::optional<RecoveryOutcome> concluded;
    TrackerStep s;
    int f = 5;
    const int trips_at = 5 + params.rejected_odometry_frames - 1;
    for (; f <= trips_at + 1 && !concluded; ++f) {
      if (c == Case::kJumpBetweenSearches && f == trips_at + 1)
        tracker.kidnap(compose(s.estimate, {0.0, 8.0, 0.0}));
      s = tracker.process(step_into(f, true), fx.scan_at(f));
      concluded = s.recovery;
    }
    const int at = static_cast<int>(c);
    ASSERT_TRUE(concluded.has_value()) << at;
    EXPECT_GT(concluded->prior_embedding_distance, 0.0) << at;
    if (c == Case::kOnTrack) {
      EXPECT_FALSE(concluded->accepted);
      EXPECT_EQ(concluded->searches, 1);
      EXPECT_EQ(f - 1, trips_at);
      EXPECT_GT(concluded->embedding_distance, 0.95 * concluded->prior_embedding_distance);
      EXPECT_EQ(s.estimate.x, concluded->before.x);
      continue;
    }
    EXPECT_LT(concluded->embedding_distance, 0.95 * concluded->prior_embedding_distance) << at;
    EXPECT_EQ(concluded->searches, 2) << at;
    EXPECT_EQ(f - 1, trips_at + 1) << at;
    if (c == Case::kJumpBetweenSearches) {
      EXPECT_FALSE(concluded->accepted);
      EXPECT_NEAR(concluded->confirm_offset_m, 8.0, 2.0);
      EXPECT_EQ(s.estimate.x, concluded->before.x);
      continue;
    }
    EXPECT_TRUE(concluded->accepted);
    EXPECT_LT(concluded->confirm_offset_m, params.confirm_radius_m);
    for (const int end = f + 5; f < end; ++f) s = tracker.process(step_into(f), fx.scan_at(f));
    EXPECT_LT(distance(s.estimate, route(f - 1)), 1.0);
  }
}

TEST(LostTrack, ASweepThatCannotCarryAMatchIsNotMeasured) {
  Fixture fx;
  PoseTrackerParams params;
  PoseTracker tracker(params, fx.mad.get(), fx.crop), measured(params, fx.mad.get(), fx.crop);
  tracker.initialize(route(0));
  measured.initialize(route(0));
  // A rejected step's wide process noise and a scan from 3 m to the side: measured, the update
  // pulls the estimate towards the wrong place; unmeasurable, the scan is never even read.
  FrameInput in = step_into(1, true);
  in.odometry->covariance = Eigen::Vector3d(1.0, 1.0, 1e-3).asDiagonal();
  const auto wrong_scan = [&fx] { return fx.crop(compose(route(1), {0.0, 3.0, 0.0})); };
  const TrackerStep with = measured.process(in, wrong_scan);
  in.scan_measurable = false;
  bool read = false;
  const TrackerStep without = tracker.process(in, [&] {
    read = true;
    return wrong_scan();
  });
  EXPECT_FALSE(read);
  EXPECT_FALSE(without.measured_std_m.has_value());
  ASSERT_TRUE(with.measured_std_m.has_value());
  EXPECT_LT(distance(without.estimate, route(1)), 1e-9);
  EXPECT_GT(distance(with.estimate, route(1)), 0.3);
}

TEST(LostTrack, AFlatMeasurementTripsTheParticleFilterWhichIsReseeded) {
  Fixture fx;
  PoseTrackerParams params;
  params.filter = TrackingFilter::kParticle;
  params.particles.particles = 200;
  params.lost_std_fraction = 0.8;
  PoseTracker tracker(params, fx.mad.get(), fx.crop);
  tracker.initialize(route(0));
  bool recovered = false;
  double err = 0;
  for (int f = 1; f < 26; ++f) {
    if (f == 8) tracker.kidnap(compose(route(f), {15.0, 0.0, 10.0 * kDeg}));
    const TrackerStep s = tracker.process(step_into(f), fx.scan_at(f));
    if (s.recovery) {
      recovered = true;
      EXPECT_EQ(s.recovery->trigger, LostTrigger::kFlatMeasurement);
    }
    err = distance(s.estimate, route(f));
  }
  EXPECT_TRUE(recovered);
  EXPECT_LT(err, 1.0);
}

TEST(LostTrack, ACollapsedSampleTripsTheParticleFilter) {
  Fixture fx;
  PoseTrackerParams params;
  params.filter = TrackingFilter::kParticle;
  params.particles.particles = 100;
  params.ess_collapse_fraction = 1.01;  // every update counts as collapsed
  PoseTracker tracker(params, fx.mad.get(), fx.crop);
  tracker.initialize(route(0));
  std::optional<LostTrigger> declared;
  int frame = -1;
  for (int f = 1; f < 6 && !declared; ++f) {
    const TrackerStep s = tracker.process(step_into(f), fx.scan_at(f));
    ASSERT_TRUE(s.ess.has_value());
    declared = s.declared_lost;
    frame = f;
  }
  ASSERT_TRUE(declared.has_value());
  EXPECT_EQ(*declared, LostTrigger::kEssCollapse);
  EXPECT_EQ(frame, params.recovery_frames);
}

TEST(LostTrack, FaultsAndRecoveriesResumeBitForBitAndADropMeansNoMeasurement) {
  Fixture fx;
  BlockMapSource source(fx.map, fx.config);
  TrackSequenceOptions options = kidnapped_run();
  options.faults = {parse_scan_fault("drop:4:7"), parse_scan_fault("blank:14:16")};
  std::vector<TrackCheckpoint> checkpoints;
  options.checkpoint_every = 4;
  options.on_checkpoint = [&](const TrackCheckpoint& k) { checkpoints.push_back(k); };
  const TrackRecord whole = track_sequence(options, source, fx.mad.get(), nullptr);
  EXPECT_EQ(whole.nis.size(), 24u - 3u);  // no update on the three dropped frames
  ASSERT_FALSE(whole.recoveries.empty());
  for (int f = 4; f < 7; ++f) EXPECT_FALSE(whole.diagnostics[f - 2].scan_informative) << f;
  options.on_checkpoint = nullptr;
  for (const TrackCheckpoint& k : checkpoints) {
    options.resume = &k;
    const TrackRecord resumed = track_sequence(options, source, fx.mad.get(), nullptr);
    ASSERT_EQ(resumed.estimates.size(), whole.estimates.size());
    for (std::size_t i = 0; i < whole.estimates.size(); ++i) {
      EXPECT_EQ(resumed.estimates[i].x, whole.estimates[i].x) << i;
      EXPECT_EQ(resumed.covariances[i], whole.covariances[i]) << i;
    }
    EXPECT_TRUE(resumed.recoveries == whole.recoveries);
    EXPECT_TRUE(resumed.diagnostics == whole.diagnostics);
  }
  options.resume = nullptr;
  options.faults = {parse_scan_fault("drop:2:4")};  // the run's first frame
  EXPECT_THROW(track_sequence(options, source, fx.mad.get(), nullptr), std::invalid_argument);
}
