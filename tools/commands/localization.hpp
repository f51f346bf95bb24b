#pragma once
// Arguments of the localization subcommands: train, track, search.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "rall/core/tracking/track_sequence.hpp"
#include "rall/core/training/trainer.hpp"

namespace rall::tools {

struct TrainArgs {
  std::string preset = "quick", train, train_frames = "0:7580", val_frames;
  std::string init, out;
  bool init_full_model = false;
  core::training::TrainingOptions options;  // the CLI's options bind straight to its fields
  bool l3_detach_covariance = false;        // sets options.l3_covariance_gradient to false
  bool resume = false;
  bool quiet = false;
};
int run_train(const TrainArgs& args);

struct TrackArgs {
  std::string sequence, weights, preset, frames, out;
  core::TrackingFilter filter = core::TrackingFilter::kKalman;
  core::MeasurementKind measurement = core::MeasurementKind::kNetwork;
  core::OdometrySource odometry = core::OdometrySource::kIcp;
  std::string label;  // training label for the report: l12 | l12_l3 | "" (from weights)
  int threads = 2, particles = 500;
  std::string precision = "auto";    // of the network measurement: fp32 | bf16 | auto
  std::string conv_kernel = "auto";  // of its U-Nets: libtorch | onednn | auto
  core::FramePipelining pipeline = core::FramePipelining::kSequential;
  unsigned long long seed = 1;
  double odom_sigma_m = 0.2, odom_sigma_deg = 1.0;  // Σ_m per step for tracking
  double diverge_frames = 20;  // consecutive frames beyond the offset range that mean divergence
  bool quiet = false;
  bool no_recovery = false;
  // < 0: the measurement kind's (core::default_lost_std_fraction); see pose_tracker.hpp
  double lost_std_fraction = -1.0;
  // < 0: the tracker's default (core::PoseTrackerParams::recovery_min_gain)
  double recovery_min_gain = -1.0;
  bool no_recovery_confirmation = false;  // the first search decides alone
  core::ProcessNoise process_noise = core::ProcessNoise::kOdometry;
  std::vector<std::string> faults;  // KIND:A:B (core/tracking/scan_fault.hpp)
  int kidnap_frame = -1;  // at this frame the state jumps by `kidnap` (m, m, deg, body frame)
  std::vector<double> kidnap = {15.0, 0.0, 10.0};
  int checkpoint_every = 50;  // frames between OUT/track_checkpoint.cbor writes (0: none)
  bool resume = false;        // continue from OUT/track_checkpoint.cbor
};
int run_track(const TrackArgs& args);
// run_track's work: tracks, writes every output under args.out and returns report.json's content.
nlohmann::json track_and_report(const TrackArgs& args);

struct SearchArgs {
  std::string sequence, weights, preset, frames, out;
  core::MeasurementKind measurement = core::MeasurementKind::kNetwork;
  int samples = 50, threads = 2;
  std::string precision = "auto";
  std::string conv_kernel = "auto";
  double range_m = 18.0, range_deg = 18.0;
  // The sampled offsets' range; < 0: the search's (small offsets probe a search around a prior
  // near the truth, as a recovery declared while still on track)
  double offset_range_m = -1.0, offset_range_deg = -1.0;
  unsigned long long seed = 1;
  bool quiet = false;
};
// Large-offset matching: `samples` frames with offsets drawn uniformly over ±offset range, each
// found by the subspace-division search; report.json with the mean absolute error per axis.
int run_search(const SearchArgs& args);

}  // namespace rall::tools
