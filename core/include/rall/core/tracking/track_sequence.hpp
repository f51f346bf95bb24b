#pragma once
// A sequence tracked frame by frame: what `rall track` and `rall demo` run. Per frame the radar
// sweep is read, the odometry step is made (ICP on the sweep, or the sequence's recorded step),
// and the tracker takes its step (pose_tracker.hpp: predict; scan → BEV image → embeddings →
// cost volume → offset distribution → filter update; recovery when lost). The record it returns
// is what the reports are made from (tools/commands/track_outputs.hpp).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "rall/core/pose2.hpp"
#include "rall/core/progress.hpp"
#include "rall/core/radar/polar_scan.hpp"
#include "rall/core/tracking/measurement_model.hpp"
#include "rall/core/tracking/pose_tracker.hpp"
#include "rall/core/tracking/scan_fault.hpp"
#include "rall/core/tracking/track_checkpoint.hpp"
#include "rall/core/tracking/track_record.hpp"

namespace rall::core {

// What the loop reads from a sequence. datasets' sequences implement it through
// tools/commands/sequence_inputs.hpp; tests implement it on synthetic maps.
class TrackingSource {
 public:
  virtual ~TrackingSource() = default;
  virtual PolarScan scan(int frame) = 0;  // read from its file, or rendered
  virtual Pose2 ground_truth(int frame) const = 0;
  // The sequence's recorded odometry from frame - 1 to frame, in frame - 1's body frame.
  virtual Pose2 recorded_step(int frame) const = 0;
  virtual cv::Mat model_scan(const PolarScan& scan) = 0;  // the network's scan image
  virtual cv::Mat map_crop(const Pose2& pose) const = 0;  // the network's map image
};

enum class OdometrySource {
  kIcp,       // "icp": our radar odometry on the sweeps
  kRecorded,  // "file": the sequence's odometry
};
// Throws std::invalid_argument naming the expected names.
OdometrySource odometry_source_from_name(const std::string& name);
const char* odometry_source_name(OdometrySource source);

// The odometry and the scan side of the inputs do not depend on the filter, so frame k + 1's can
// be made while frame k is measured; the map crop waits for frame k's estimate. Both give the
// same record, bit for bit.
enum class FramePipelining {
  kSequential,  // "sequential": read, odometry, scan image, then the measurement, frame by frame
  kOverlapped,  // "overlap": the next frame's read, odometry and scan image on a second thread
};
// On the 2-core VM overlapping hid nothing, at 1 or 2 torch threads: the second thread slows the
// map crop and the network by as much as it hides (results/bench/track_pipeline.md).
FramePipelining frame_pipelining_from_name(const std::string& name);
const char* frame_pipelining_name(FramePipelining pipelining);

struct TrackSequenceOptions {
  int first_frame = 0, end_frame = 0;  // frames [first, end); the filter starts at first's GT
  OdometrySource odometry = OdometrySource::kIcp;
  FramePipelining pipelining = FramePipelining::kSequential;
  PoseTrackerParams tracker;
  // At this frame the state jumps by `kidnap` in the last estimate's body frame (-1: never).
  int kidnap_frame = -1;
  Pose2 kidnap;
  // Sensor faults over frames of the run (scan_fault.hpp); noise draws from fault_seed.
  std::vector<ScanFault> faults;
  uint64_t fault_seed = 1;
  // Every `checkpoint_every` frames (0: never) the loop hands its whole state to
  // `on_checkpoint`; given `resume`, it continues from such a state instead of first_frame and
  // returns the record of a run that was never interrupted, bit for bit (timings aside).
  int checkpoint_every = 0;
  std::function<void(const TrackCheckpoint&)> on_checkpoint;
  const TrackCheckpoint* resume = nullptr;
};

// `model` may be null for the odometry-only filter; `progress` may be null. Throws
// std::invalid_argument on faults outside the run (check_faults). With kOverlapped,
// source.scan, recorded_step and model_scan run on a second thread, one call at a time, while
// ground_truth and map_crop run on the caller's; an exception from either thread is rethrown.
TrackRecord track_sequence(const TrackSequenceOptions& options, TrackingSource& source,
                           MeasurementModel* model, Progress* progress);

}  // namespace rall::core
