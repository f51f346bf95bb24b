#include "rall/core/tracking/track_sequence.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "rall/core/odometry/radar_odometry.hpp"

namespace rall::core {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

OdometrySource odometry_source_from_name(const std::string& name) {
  if (name == "icp") return OdometrySource::kIcp;
  if (name == "file") return OdometrySource::kRecorded;
  throw std::invalid_argument("--odometry must be icp or file");
}

TrackRecord track_sequence(const TrackSequenceOptions& options, TrackingSource& source,
                           MeasurementModel* model, Progress* progress) {
  const int first = options.first_frame, end = options.end_frame;
  const bool icp = options.odometry == OdometrySource::kIcp;
  const bool measuring = options.tracker.filter != TrackingFilter::kOdometryOnly;
  RadarOdometry odometry;
  PoseTracker tracker(options.tracker, model,
                      [&source](const Pose2& p) { return source.map_crop(p); });
  tracker.initialize(source.ground_truth(first));

  TrackRecord record;
  for (int i = first; i < end; ++i) {
    FrameTiming timing;
    auto t0 = Clock::now();
    const PolarScan polar = icp || measuring ? source.scan(i) : PolarScan{};
    timing.io_ms = ms_since(t0);

    t0 = Clock::now();
    std::optional<Pose2> step;
    if (icp) {
      const OdometryStep o = odometry.process(polar);
      if (i > first) step = o.step;
    } else if (i > first) {
      step = source.recorded_step(i);
    }
    timing.odometry_ms = ms_since(t0);

    if (options.kidnap_frame == i) {
      const Pose2 from =
          record.estimates.empty() ? source.ground_truth(i) : record.estimates.back();
      tracker.kidnap(compose(from, options.kidnap));
    }
    const TrackerStep r = tracker.process(step, [&] { return source.model_scan(polar); });
    timing.inputs_ms = r.inputs_ms;
    timing.measurement_ms = r.measurement_ms;
    timing.filter_ms = r.filter_ms;
    timing.search_ms = r.search_ms;
    if (r.nis) record.nis.push_back(*r.nis);
    if (r.recovered) record.recoveries.push_back(i);
    record.estimates.push_back(r.estimate);
    record.covariances.push_back(r.covariance);
    record.gt.push_back(source.ground_truth(i));
    record.timings.push_back(timing);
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
