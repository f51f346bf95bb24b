// `rall track`: pose tracking over a sequence with the Kalman filter, the particle filter or
// odometry alone, the learned measurement model or the MAD baseline.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands/localization.hpp"
#include "commands/sequence_inputs.hpp"
#include "commands/simulate.hpp"
#include "commands/track_outputs.hpp"
#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/core/progress.hpp"
#include "rall/core/tracking/measurement_model.hpp"
#include "rall/core/tracking/pose_tracker.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

core::ModelConfig tracking_config(const TrackArgs& args) {
  if (args.measurement == "net" && args.filter != "ro") {
    if (args.weights.empty()) throw std::invalid_argument("--measurement net needs --weights");
    return args.preset.empty() ? core::model_file_config(args.weights)
                               : core::load_config(args.preset);
  }
  return core::load_config(args.preset.empty() ? "quick" : args.preset);
}

std::string training_label(const TrackArgs& args) {
  if (!args.label.empty() || args.measurement != "net") return args.label;
  const fs::path training = fs::path(args.weights).parent_path() / "training.json";
  if (!fs::exists(training)) return "";
  std::ifstream in(training);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("options")) return "";
  return j["options"].value("stage", "") == "l3" ? "l12_l3" : "l12";
}

std::string method_label(const std::string& filter, const std::string& measurement,
                         const std::string& training) {
  if (filter == "ro") return "Our RO";
  if (measurement == "mad") return filter == "kf" ? "MAD-KF" : "MAD-MCL";
  if (filter == "mcl") return "MCL(F_L1+L2)";
  return training == "l12_l3" ? "RaLL(F_L1+L2,L3)" : "RaLL(F_L1+L2)";
}

Eigen::Matrix3d step_covariance(const TrackArgs& args) {
  const double s = args.odom_sigma_m, t = args.odom_sigma_deg * M_PI / 180.0;
  return Eigen::Vector3d(s * s, s * s, t * t).asDiagonal();
}

}  // namespace

int run_track(const TrackArgs& args) {
  const core::Precision precision = core::precision_from_name(args.precision);
  if (args.filter != "kf" && args.filter != "mcl" && args.filter != "ro")
    throw std::invalid_argument("--filter must be kf, mcl or ro");
  if (args.measurement != "net" && args.measurement != "mad")
    throw std::invalid_argument("--measurement must be net or mad");
  const bool measuring = args.filter != "ro";
  const core::ModelConfig config = tracking_config(args);
  std::unique_ptr<core::MeasurementModel> model;
  if (measuring)
    model = args.measurement == "net"
                ? core::make_network_measurement(args.weights, config, args.threads, {precision})
                : core::make_mad_measurement(config, args.threads);
  SequenceInputs inputs(args.sequence, config);
  const datasets::Sequence& sequence = inputs.sequence();
  const auto [first, end] = parse_frame_span(args.frames, static_cast<int>(sequence.size()));
  if (args.odometry == "file" && sequence.odometry().empty())
    throw std::invalid_argument(args.sequence + ": --odometry file, but the sequence has none");
  if (args.odometry != "file" && args.odometry != "icp")
    throw std::invalid_argument("--odometry must be icp or file");

  core::RadarOdometry odometry;
  core::PoseTrackerParams params;
  params.filter = args.filter;
  params.step_covariance = step_covariance(args);
  params.particles.particles = args.particles;
  params.particles.seed = args.seed;
  params.recover = !args.no_recovery;
  params.lost_std_fraction = args.lost_std_fraction;
  core::PoseTracker tracker(params, model.get(),
                            [&inputs](const core::Pose2& p) { return inputs.map_crop(p); });
  tracker.initialize(inputs.gt().at(first));

  TrackRecord record;
  record.config = config;
  core::Progress progress(
      "track " + args.filter + "/" + (measuring ? args.measurement : "-") + ": frame",
      core::progress_mode(args.quiet));
  for (int i = first; i < end; ++i) {
    FrameTiming timing;
    auto t0 = Clock::now();
    const bool needs_polar = args.odometry == "icp" || measuring;
    const datasets::PolarScan polar =
        needs_polar ? sequence.scan(static_cast<std::size_t>(i)) : datasets::PolarScan{};
    timing.io_ms = ms_since(t0);
    std::optional<core::Pose2> step;
    t0 = Clock::now();
    if (args.odometry == "icp") {
      const core::RadarSweepView view{&polar.intensities, &polar.azimuths_rad, polar.range_res_m,
                                      polar.azimuth_ccw};
      const core::OdometryStep o = odometry.process(view);
      if (i > first) step = o.step;
    } else if (i > first) {
      step = sequence.odometry().at(i - 1);
    }
    timing.odometry_ms = ms_since(t0);
    if (args.kidnap_frame == i) {
      const core::Pose2 jump{args.kidnap[0], args.kidnap[1], args.kidnap[2] * M_PI / 180.0};
      tracker.kidnap(core::compose(
          record.estimates.empty() ? inputs.gt().at(i) : record.estimates.back(), jump));
    }
    const core::TrackerStep r = tracker.process(step, [&] { return inputs.scan(polar); });
    timing.inputs_ms = r.inputs_ms;
    timing.measurement_ms = r.measurement_ms;
    timing.filter_ms = r.filter_ms;
    timing.search_ms = r.search_ms;
    if (r.nis) record.nis.push_back(*r.nis);
    if (r.recovered) record.recoveries.push_back(i);
    record.estimates.push_back(r.estimate);
    record.covariances.push_back(r.covariance);
    record.gt.push_back(inputs.gt().at(i));
    record.timings.push_back(timing);
    const double err = std::hypot(record.estimates.back().x - record.gt.back().x,
                                  record.estimates.back().y - record.gt.back().y);
    char state[64];
    std::snprintf(state, sizeof state, "error %.2f m  recoveries %zu", err,
                  record.recoveries.size());
    progress.update(i - first + 1, end - first, state);
  }
  progress.finish();

  TrackMethod method;
  method.filter = args.filter;
  method.measurement = measuring ? args.measurement : "none";
  method.training = measuring && args.measurement == "net" ? training_label(args) : "";
  method.label = method_label(args.filter, args.measurement, method.training);
  method.odometry = args.odometry;
  method.particles = args.filter == "mcl" ? args.particles : 0;
  method.threads = args.threads;
  method.precision = measuring && args.measurement == "net" ? core::precision_name(precision) : "";
  method.odom_sigma_m = args.odom_sigma_m;
  method.odom_sigma_deg = args.odom_sigma_deg;
  method.weights = measuring && args.measurement == "net" ? args.weights : "";
  method.recovery = params.recover && args.filter == "kf";
  write_track_outputs(args.out, inputs, method, record, first, end, args.diverge_frames);
  return 0;
}

}  // namespace rall::tools
