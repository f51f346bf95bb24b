#include "rall/core/tracking/track_sequence.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <stdexcept>

#include "rall/core/odometry/radar_features.hpp"
#include "rall/core/odometry/radar_odometry.hpp"

namespace rall::core {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// What a frame needs before the filter: the sweep, the odometry step into it and the model's
// scan image. Frames must be prepared in order (the odometry keeps the previous sweep).
struct PreparedFrame {
  PolarScan polar;
  FrameInput input;
  FrameDiagnostics diagnostics;
  cv::Mat scan_image;
  nlohmann::json odometry_state;  // after this frame, on checkpoint frames (ICP only)
  double io_ms = 0, odometry_ms = 0, scan_ms = 0;
};

bool is_checkpoint_frame(const TrackSequenceOptions& o, int i) {
  return o.checkpoint_every > 0 && o.on_checkpoint && i + 1 < o.end_frame &&
         (i - o.first_frame + 1) % o.checkpoint_every == 0;
}

bool informative(OdometryStatus s) {
  return s == OdometryStatus::kOk || s == OdometryStatus::kNotConverged ||
         s == OdometryStatus::kFirstFrame;
}

class FramePreparer {
 public:
  FramePreparer(const TrackSequenceOptions& options, TrackingSource& source)
      : options_(options),
        source_(source),
        first_(options.first_frame),
        icp_(options.odometry == OdometrySource::kIcp),
        measuring_(options.tracker.filter != TrackingFilter::kOdometryOnly) {}

  PreparedFrame operator()(int i) {
    PreparedFrame f;
    const ScanFault* fault = fault_at(options_.faults, i);
    const bool dropped = fault && fault->kind == FaultKind::kDrop;
    auto t0 = Clock::now();
    if (!dropped && (icp_ || measuring_)) {
      f.polar = source_.scan(i);
      if (fault) apply_fault(fault->kind, f.polar, options_.fault_seed, i);
    }
    f.io_ms = ms_since(t0);
    t0 = Clock::now();
    f.input.scan_available = !dropped;
    FrameDiagnostics& d = f.diagnostics;
    if (icp_) {
      const OdometryStep o = dropped ? odometry_.bridge() : odometry_.process(f.polar);
      if (i > first_) f.input.odometry = OdometryInput{o.step, o.covariance, is_rejected(o.status)};
      d.status = o.status;
      d.features = o.features;
      d.inliers = o.inliers;
      d.near_return_fraction = o.near_return_fraction;
      const OdometryGuardParams& guards = odometry_.params().guards;
      d.scan_informative =
          !dropped && informative(o.status) && informative_scan(o.near_return_fraction, guards);
      // A blinded sweep whose match the odometry kept (far structure beyond) is measured.
      f.input.scan_measurable =
          informative(o.status) || !degenerate_scan(o.near_return_fraction, o.features, guards);
      if (is_checkpoint_frame(options_, i)) f.odometry_state = odometry_.state();
    } else {
      if (i > first_)
        f.input.odometry = OdometryInput{source_.recorded_step(i), std::nullopt, false};
      if (measuring_ && !dropped && !f.polar.intensities.empty()) {
        // The odometry's scan tests, on a sweep it does not match (a source without polar
        // sweeps, whose scan images come from elsewhere, is taken as informative).
        const OdometryGuardParams& guards = odometry_.params().guards;
        d.features = static_cast<int>(
            extract_radar_features(f.polar, odometry_.params().features).points.size());
        d.near_return_fraction = near_return_fraction(f.polar, guards.near_range_m);
        f.input.scan_measurable = !degenerate_scan(d.near_return_fraction, d.features, guards);
        d.scan_informative =
            f.input.scan_measurable && informative_scan(d.near_return_fraction, guards);
      } else {
        d.scan_informative = !dropped;
      }
    }
    f.input.scan_informative = d.scan_informative;
    f.odometry_ms = ms_since(t0);
    t0 = Clock::now();
    if (measuring_ && !dropped && f.input.scan_measurable)
      f.scan_image = source_.model_scan(f.polar);
    f.scan_ms = ms_since(t0);
    return f;
  }

  void restore(const nlohmann::json& odometry_state) {
    if (icp_) odometry_.restore(odometry_state);
  }

 private:
  const TrackSequenceOptions& options_;
  TrackingSource& source_;
  int first_;
  bool icp_, measuring_;
  RadarOdometry odometry_;
};

}  // namespace

FramePipelining frame_pipelining_from_name(const std::string& name) {
  if (name == "sequential") return FramePipelining::kSequential;
  if (name == "overlap") return FramePipelining::kOverlapped;
  throw std::invalid_argument("--pipeline must be sequential or overlap");
}

const char* frame_pipelining_name(FramePipelining pipelining) {
  return pipelining == FramePipelining::kOverlapped ? "overlap" : "sequential";
}

const char* odometry_source_name(OdometrySource source) {
  return source == OdometrySource::kRecorded ? "file" : "icp";
}

OdometrySource odometry_source_from_name(const std::string& name) {
  if (name == "icp") return OdometrySource::kIcp;
  if (name == "file") return OdometrySource::kRecorded;
  throw std::invalid_argument("--odometry must be icp or file");
}

TrackRecord track_sequence(const TrackSequenceOptions& options, TrackingSource& source,
                           MeasurementModel* model, Progress* progress) {
  const int first = options.first_frame, end = options.end_frame;
  const bool overlapped = options.pipelining == FramePipelining::kOverlapped;
  check_faults(options.faults, first, end);
  FramePreparer prepare(options, source);
  PoseTracker tracker(options.tracker, model,
                      [&source](const Pose2& p) { return source.map_crop(p); });
  tracker.initialize(source.ground_truth(first));
  TrackRecord record;
  int start = first;
  if (options.resume) {
    const TrackCheckpoint& c = *options.resume;
    if (c.next_frame <= first || c.next_frame > end ||
        c.record.estimates.size() != static_cast<std::size_t>(c.next_frame - first))
      throw std::invalid_argument("track_sequence: the checkpoint's frames do not lie in [" +
                                  std::to_string(first) + ", " + std::to_string(end) + ")");
    tracker.restore(c.tracker);
    prepare.restore(c.odometry);
    record = c.record;
    start = c.next_frame;
  }
  auto prepare_on_second_thread = [&prepare](int i) {
    return std::async(std::launch::async, [&prepare, i] { return prepare(i); });
  };

  std::future<PreparedFrame> next;
  if (overlapped && start < end) next = prepare_on_second_thread(start);
  auto frame_start = Clock::now();
  for (int i = start; i < end; ++i) {
    PreparedFrame frame = overlapped ? next.get() : prepare(i);
    if (overlapped && i + 1 < end) next = prepare_on_second_thread(i + 1);
    FrameTiming timing;
    timing.io_ms = frame.io_ms;
    timing.odometry_ms = frame.odometry_ms;

    if (options.kidnap_frame == i) {
      const Pose2 from =
          record.estimates.empty() ? source.ground_truth(i) : record.estimates.back();
      tracker.kidnap(compose(from, options.kidnap));
    }
    const TrackerStep r = tracker.process(frame.input, [&frame] { return frame.scan_image; });
    timing.inputs_ms = frame.scan_ms + r.inputs_ms;
    timing.measurement_ms = r.measurement_ms;
    timing.filter_ms = r.filter_ms;
    timing.search_ms = r.search_ms;
    timing.wall_ms = ms_since(frame_start);
    frame_start = Clock::now();
    if (r.nis) record.nis.push_back(*r.nis);
    if (r.recovery) {
      RecoveryEvent e;
      e.declared_frame = i - r.recovery->frames_waited;
      e.frame = i;
      e.trigger = static_cast<int>(r.recovery->trigger);
      e.before = r.recovery->before;
      e.after = r.recovery->after;
      e.subvolumes = r.recovery->subvolumes;
      e.accepted = r.recovery->accepted;
      e.embedding_distance = r.recovery->embedding_distance;
      e.prior_embedding_distance = r.recovery->prior_embedding_distance;
      e.searches = r.recovery->searches;
      e.confirm_offset_m = r.recovery->confirm_offset_m;
      e.confirm_offset_deg = r.recovery->confirm_offset_deg;
      record.recoveries.push_back(e);
    }
    FrameDiagnostics diagnostics = frame.diagnostics;
    diagnostics.process_sigma = r.process_sigma;
    if (r.measured_std_m) diagnostics.measured_std_m = *r.measured_std_m;
    if (r.ess) diagnostics.ess = *r.ess;
    record.diagnostics.push_back(diagnostics);
    record.estimates.push_back(r.estimate);
    record.covariances.push_back(r.covariance);
    record.gt.push_back(source.ground_truth(i));
    record.timings.push_back(timing);
    if (is_checkpoint_frame(options, i))
      options.on_checkpoint({i + 1, record, tracker.state(), frame.odometry_state, nullptr});
    if (progress) {
      const double err =
          std::hypot(r.estimate.x - record.gt.back().x, r.estimate.y - record.gt.back().y);
      char state[64];
      std::snprintf(state, sizeof state, "error %.2f m  recoveries %zu", err,
                    record.recoveries.size());
      progress->update(i - first + 1, end - first, state);
    }
  }
  if (progress) progress->finish();
  return record;
}

}  // namespace rall::core
