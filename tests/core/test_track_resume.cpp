// Checkpoints of the tracking loop (rall track --resume): a run resumed from any checkpoint,
// kept as CBOR in between, ends with the record of a run that was never interrupted, bit for
// bit, for the Kalman filter with a recovery, the particle filter and odometry alone, in both
// pipelinings; and a checkpoint that does not fit the run is refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "rall/base/input_error.hpp"
#include "rall/core/tracking/track_checkpoint.hpp"
#include "tracking_fixtures.hpp"

using namespace rall::core;
using namespace rall::test::tracking;

namespace {

// Through the bytes a checkpoint file holds.
TrackCheckpoint through_cbor(const TrackCheckpoint& c) {
  return track_checkpoint_from_json(nlohmann::json::from_cbor(nlohmann::json::to_cbor(to_json(c))),
                                    "test checkpoint");
}

void expect_same_record(const TrackRecord& a, const TrackRecord& b, const std::string& what) {
  ASSERT_EQ(a.estimates.size(), b.estimates.size()) << what;
  for (std::size_t k = 0; k < a.estimates.size(); ++k) {
    EXPECT_EQ(a.estimates[k].x, b.estimates[k].x) << what << " frame " << k;
    EXPECT_EQ(a.estimates[k].y, b.estimates[k].y) << what << " frame " << k;
    EXPECT_EQ(a.estimates[k].theta, b.estimates[k].theta) << what << " frame " << k;
    EXPECT_EQ(a.covariances[k], b.covariances[k]) << what << " frame " << k;
    EXPECT_EQ(a.gt[k].x, b.gt[k].x) << what << " frame " << k;
  }
  EXPECT_EQ(a.nis, b.nis) << what;
  EXPECT_TRUE(a.recoveries == b.recoveries) << what;
  EXPECT_TRUE(a.diagnostics == b.diagnostics) << what;
  EXPECT_EQ(a.timings.size(), b.timings.size()) << what;
}

struct Variant {
  const char* name;
  TrackingFilter filter;
  FramePipelining pipelining;
};

}  // namespace

TEST(TrackResume, EveryCheckpointResumesToTheUninterruptedRecord) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  BlockMapSource source(m, c);
  for (const Variant v :
       {Variant{"kf", TrackingFilter::kKalman, FramePipelining::kSequential},
        Variant{"kf overlap", TrackingFilter::kKalman, FramePipelining::kOverlapped},
        Variant{"mcl", TrackingFilter::kParticle, FramePipelining::kSequential},
        Variant{"ro", TrackingFilter::kOdometryOnly, FramePipelining::kSequential}}) {
    TrackSequenceOptions options = kidnapped_run();
    options.tracker.filter = v.filter;
    options.tracker.particles.particles = 200;
    options.pipelining = v.pipelining;
    MeasurementModel* model = v.filter == TrackingFilter::kOdometryOnly ? nullptr : mad.get();
    std::vector<TrackCheckpoint> checkpoints;
    options.checkpoint_every = 5;
    options.on_checkpoint = [&](const TrackCheckpoint& k) {
      checkpoints.push_back(through_cbor(k));
    };
    const TrackRecord whole = track_sequence(options, source, model, nullptr);
    // Frames 2..25 every 5: after frames 6, 11, 16 and 21 (never after the last).
    ASSERT_EQ(checkpoints.size(), 4u) << v.name;
    if (v.filter == TrackingFilter::kKalman) {
      ASSERT_FALSE(whole.recoveries.empty());
    }
    options.on_checkpoint = nullptr;
    for (const TrackCheckpoint& k : checkpoints) {
      EXPECT_EQ(k.record.estimates.size(), static_cast<std::size_t>(k.next_frame - 2));
      options.resume = &k;
      const TrackRecord resumed = track_sequence(options, source, model, nullptr);
      expect_same_record(whole, resumed,
                         std::string(v.name) + " from frame " + std::to_string(k.next_frame));
    }
  }
}

TEST(TrackResume, ACheckpointOutsideTheRunOrOfAnotherFilterIsRefused) {
  const BlockMap m;
  const ModelConfig c = tracking_config();
  const auto mad = make_mad_measurement(c, 1);
  BlockMapSource source(m, c);
  TrackSequenceOptions options = kidnapped_run();
  std::vector<TrackCheckpoint> checkpoints;
  options.checkpoint_every = 10;
  options.on_checkpoint = [&](const TrackCheckpoint& k) { checkpoints.push_back(k); };
  track_sequence(options, source, mad.get(), nullptr);
  ASSERT_FALSE(checkpoints.empty());
  options.on_checkpoint = nullptr;
  options.resume = &checkpoints.front();
  options.end_frame = checkpoints.front().next_frame - 1;  // the checkpoint lies past the end
  EXPECT_THROW(track_sequence(options, source, mad.get(), nullptr), std::invalid_argument);
  options.end_frame = kidnapped_run().end_frame;
  options.tracker.filter = TrackingFilter::kParticle;
  try {
    track_sequence(options, source, mad.get(), nullptr);
    ADD_FAILURE() << "a Kalman checkpoint resumed a particle filter";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("saved for filter kf"), std::string::npos) << e.what();
  }
}

TEST(TrackCheckpointFile, RoundTripsAndNamesTheFileItCannotRead) {
  const auto dir = std::filesystem::temp_directory_path() / "rall_test_track_checkpoint";
  std::filesystem::remove_all(dir);
  TrackCheckpoint c;
  c.next_frame = 3;
  c.record.estimates = {{1.0, 2.0, 0.1}, {1.5, 2.25, -0.1}};
  c.record.gt = c.record.estimates;
  c.record.covariances = {Eigen::Matrix3d::Identity() * 0.1 / 3.0, Eigen::Matrix3d::Identity()};
  c.record.timings.resize(2);
  c.record.diagnostics.resize(2);
  c.record.diagnostics[1].status = OdometryStatus::kImplausible;
  c.record.diagnostics[1].process_sigma = {1.0, 1.0, 0.0873};
  c.record.nis = {0.7};
  RecoveryEvent e;
  e.declared_frame = 1;
  e.frame = 2;
  e.trigger = static_cast<int>(LostTrigger::kFlatMeasurement);
  e.after = {1.5, 2.25, -0.1};
  c.record.recoveries = {e};
  c.tracker = {{"any", "state"}};
  c.run = {{"frames", {1, 9}}};
  write_track_checkpoint(dir / "c.cbor", c);
  const TrackCheckpoint back = read_track_checkpoint(dir / "c.cbor");
  EXPECT_EQ(back.next_frame, 3);
  EXPECT_EQ(back.record.covariances[0], c.record.covariances[0]);  // all 64 bits
  EXPECT_EQ(back.record.estimates[1].y, 2.25);
  EXPECT_EQ(back.run, c.run);
  EXPECT_TRUE(back.record.recoveries == c.record.recoveries);
  EXPECT_TRUE(back.record.diagnostics == c.record.diagnostics);
  EXPECT_TRUE(back.odometry.is_null());

  std::ofstream(dir / "bad.cbor") << "not cbor";
  try {
    read_track_checkpoint(dir / "bad.cbor");
    ADD_FAILURE() << "no exception";
  } catch (const rall::base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.cbor"), std::string::npos) << e.what();
  }
  // A declared array of 2^64 - 1 elements (a fuzzing finding: from_cbor throws even when asked
  // not to).
  std::ofstream(dir / "huge.cbor", std::ios::binary)
      << std::string("\x9b\xff\xff\xff\xff\xff\xff\xff\xff", 9);
  EXPECT_THROW(read_track_checkpoint(dir / "huge.cbor"), rall::base::InputError);
  nlohmann::json short_record = to_json(c);
  short_record["gt"].erase(0);
  EXPECT_THROW(track_checkpoint_from_json(short_record, "short"), std::invalid_argument);
  std::filesystem::remove_all(dir);
}
