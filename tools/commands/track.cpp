// `rall track`: pose tracking over a sequence with the Kalman filter, the particle filter or
// odometry alone, the learned measurement model or the MAD baseline. The loop is the library's
// (rall/core/tracking/track_sequence.hpp); this file parses the choices, builds the measurement
// model and writes the outputs.
#include <cmath>
#include <fstream>
#include <memory>

#include "commands/frame_span.hpp"
#include "commands/localization.hpp"
#include "commands/sequence_inputs.hpp"
#include "commands/track_outputs.hpp"
#include "commands/track_resume.hpp"
#include "rall/core/progress.hpp"
#include "rall/core/tracking/measurement_model.hpp"
#include "rall/core/tracking/pose_tracker.hpp"
#include "rall/core/tracking/track_sequence.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/tracking_table.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

core::ModelConfig tracking_config(const TrackArgs& args) {
  if (args.measurement == core::MeasurementKind::kNetwork &&
      args.filter != core::TrackingFilter::kOdometryOnly) {
    if (args.weights.empty()) throw std::invalid_argument("--measurement net needs --weights");
    return args.preset.empty() ? core::model_file_config(args.weights)
                               : core::load_config(args.preset);
  }
  return core::load_config(args.preset.empty() ? "quick" : args.preset);
}

std::string training_label(const TrackArgs& args) {
  if (!args.label.empty() || args.measurement != core::MeasurementKind::kNetwork) return args.label;
  const fs::path training = fs::path(args.weights).parent_path() / "training.json";
  if (!fs::exists(training)) return "";
  std::ifstream in(training);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("options")) return "";
  return j["options"].value("stage", "") == "l3" ? "l12_l3" : "l12";
}

Eigen::Matrix3d step_covariance(const TrackArgs& args) {
  const double s = args.odom_sigma_m, t = args.odom_sigma_deg * M_PI / 180.0;
  return Eigen::Vector3d(s * s, s * s, t * t).asDiagonal();
}

// A sequence as the tracking loop reads it.
class SequenceTrackingSource : public core::TrackingSource {
 public:
  explicit SequenceTrackingSource(SequenceInputs& inputs) : inputs_(inputs) {}
  core::PolarScan scan(int frame) override {
    return inputs_.sequence().scan(static_cast<std::size_t>(frame));
  }
  core::Pose2 ground_truth(int frame) const override { return inputs_.gt().at(frame); }
  core::Pose2 recorded_step(int frame) const override {
    return inputs_.sequence().odometry().at(frame - 1);
  }
  cv::Mat model_scan(const core::PolarScan& scan) override { return inputs_.scan(scan); }
  cv::Mat map_crop(const core::Pose2& pose) const override { return inputs_.map_crop(pose); }

 private:
  SequenceInputs& inputs_;
};

// Everything the record depends on: a checkpoint made under another fingerprint is refused.
// Not in it: --pipeline (the same record either way), --label and --diverge-frames (the report
// only), --quiet, --checkpoint-every and --resume.
nlohmann::json run_fingerprint(const TrackArgs& args, const SequenceInputs& inputs, int first,
                               int end, const core::TrackSequenceOptions& options) {
  nlohmann::json faults = nlohmann::json::array();
  for (const core::ScanFault& f : options.faults) faults.push_back(core::to_string(f));
  return {{"sequence_json_sha256", sha256_file(inputs.sequence().dir() / "sequence.json")},
          {"map_json_sha256", sha256_file(inputs.sequence().map_json())},
          {"weights_sha256", args.weights.empty() ? "" : sha256_file(args.weights)},
          {"preset", args.preset},
          {"filter", core::tracking_filter_name(args.filter)},
          {"measurement", core::measurement_kind_name(args.measurement)},
          {"odometry", core::odometry_source_name(args.odometry)},
          {"frames", {first, end}},
          {"threads", args.threads},
          {"precision", args.precision},
          {"particles", args.particles},
          {"seed", args.seed},
          {"odom_sigma", {args.odom_sigma_m, args.odom_sigma_deg}},
          {"recovery", !args.no_recovery},
          {"lost_std_fraction", options.tracker.lost_std_fraction},
          {"recovery_min_gain", options.tracker.recovery_min_gain},
          {"recovery_confirmation", options.tracker.confirm_recovery},
          {"process_noise", core::process_noise_name(options.tracker.process_noise)},
          {"faults", faults},
          {"kidnap", {args.kidnap_frame, args.kidnap}}};
}

}  // namespace

nlohmann::json track_and_report(const TrackArgs& args) {
  const core::InferenceOptions inference =
      core::inference_options_from_names(args.precision, args.conv_kernel);
  const core::Precision precision = inference.precision;
  const core::TrackingFilter filter = args.filter;
  const core::OdometrySource odometry_source = args.odometry;
  const bool measuring = filter != core::TrackingFilter::kOdometryOnly;
  const bool network = measuring && args.measurement == core::MeasurementKind::kNetwork;
  const core::ModelConfig config = tracking_config(args);
  std::unique_ptr<core::MeasurementModel> model;
  if (measuring)
    model = network ? core::make_network_measurement(args.weights, config, args.threads, inference)
                    : core::make_mad_measurement(config, args.threads);
  SequenceInputs inputs(args.sequence, config);
  const auto [first, end] =
      parse_frame_span(args.frames, static_cast<int>(inputs.sequence().size()));
  if (odometry_source == core::OdometrySource::kRecorded && inputs.sequence().odometry().empty())
    throw std::invalid_argument(args.sequence + ": --odometry file, but the sequence has none");

  core::TrackSequenceOptions options;
  options.first_frame = first;
  options.end_frame = end;
  options.odometry = odometry_source;
  options.pipelining = args.pipeline;
  options.tracker.filter = filter;
  options.tracker.step_covariance = step_covariance(args);
  options.tracker.particles.particles = args.particles;
  options.tracker.particles.seed = args.seed;
  options.tracker.recover = !args.no_recovery;
  options.tracker.lost_std_fraction = args.lost_std_fraction >= 0
                                          ? args.lost_std_fraction
                                          : core::default_lost_std_fraction(args.measurement);
  if (args.recovery_min_gain >= 0) options.tracker.recovery_min_gain = args.recovery_min_gain;
  options.tracker.confirm_recovery = !args.no_recovery_confirmation;
  options.tracker.process_noise = args.process_noise;
  options.kidnap_frame = args.kidnap_frame;
  options.kidnap = {args.kidnap[0], args.kidnap[1], args.kidnap[2] * M_PI / 180.0};
  for (const std::string& spec : args.faults)
    options.faults.push_back(core::parse_scan_fault(spec));
  core::check_faults(options.faults, first, end);
  options.fault_seed = args.seed;
  const TrackResume resume(args.out, args.resume,
                           run_fingerprint(args, inputs, first, end, options));
  options.checkpoint_every = args.checkpoint_every;
  options.on_checkpoint = resume.writer();
  options.resume = resume.checkpoint();
  core::Progress progress(
      "track " + core::tracking_filter_name(filter) + "/" +
          (measuring ? core::measurement_kind_name(args.measurement) : "-") + ": frame",
      core::progress_mode(args.quiet), options.resume ? options.resume->next_frame - first : 0);
  SequenceTrackingSource source(inputs);
  const core::TrackRecord record = core::track_sequence(options, source, model.get(), &progress);

  TrackMethod method;
  method.config = config;
  method.filter = core::tracking_filter_name(filter);
  method.measurement = measuring ? core::measurement_kind_name(args.measurement) : "none";
  method.training = network ? training_label(args) : "";
  method.label = method_label(method.filter, method.measurement, method.training);
  method.odometry = core::odometry_source_name(odometry_source);
  method.particles = filter == core::TrackingFilter::kParticle ? args.particles : 0;
  method.threads = args.threads;
  method.pipeline = core::frame_pipelining_name(options.pipelining);
  method.precision = network ? core::precision_name(precision) : "";
  method.conv_kernels = network ? model->conv_kernels() : "";
  method.odom_sigma_m = args.odom_sigma_m;
  method.odom_sigma_deg = args.odom_sigma_deg;
  method.weights = network ? args.weights : "";
  method.recovery = options.tracker.recover && measuring;
  method.lost_std_fraction = options.tracker.lost_std_fraction;
  method.recovery_min_gain = options.tracker.recovery_min_gain;
  method.recovery_confirmation = options.tracker.confirm_recovery;
  method.process_noise = core::process_noise_name(options.tracker.process_noise);
  method.faults = options.faults;
  const nlohmann::json report =
      write_track_outputs(args.out, inputs, method, record, first, end, args.diverge_frames);
  resume.finished();
  return report;
}

int run_track(const TrackArgs& args) {
  track_and_report(args);
  return 0;
}

}  // namespace rall::tools
