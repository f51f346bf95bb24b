#include "commands/track_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>

#include <opencv2/imgproc.hpp>
#include "commands/track_diagnostics.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/metrics/report.hpp"
#include "rall/metrics/stats.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/tools/line_plot.hpp"

#include "rall/tools/map_overlay.hpp"
#include "rall/tools/picture_file.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

constexpr double kChi2ThreeDof95 = 7.815;  // 95 % bound of a chi-square with 3 dof

struct ErrorsAlong {
  std::vector<double> distance_m, trans_m, rot_deg;
};

ErrorsAlong errors_along(const core::TrackRecord& r) {
  ErrorsAlong e;
  double d = 0;
  for (std::size_t i = 0; i < r.gt.size(); ++i) {
    if (i > 0) d += std::hypot(r.gt[i].x - r.gt[i - 1].x, r.gt[i].y - r.gt[i - 1].y);
    e.distance_m.push_back(d);
    e.trans_m.push_back(std::hypot(r.estimates[i].x - r.gt[i].x, r.estimates[i].y - r.gt[i].y));
    e.rot_deg.push_back(std::abs(core::wrap_angle(r.estimates[i].theta - r.gt[i].theta)) * 180 /
                        M_PI);
  }
  return e;
}

nlohmann::json divergence(const ErrorsAlong& e, double bound_m, double frames_needed) {
  int run = 0, longest = 0, first_frame = -1;
  for (std::size_t i = 0; i < e.trans_m.size(); ++i) {
    run = e.trans_m[i] > bound_m ? run + 1 : 0;
    if (run > longest) longest = run;
    if (first_frame < 0 && run >= frames_needed) first_frame = static_cast<int>(i) - run + 1;
  }
  return {{"diverged", first_frame >= 0},
          {"bound_m", bound_m},
          {"frames_needed", frames_needed},
          {"longest_run_beyond_bound_frames", longest},
          {"first_diverged_frame", first_frame >= 0 ? nlohmann::json(first_frame) : nullptr}};
}

nlohmann::json timing_summary(const std::vector<core::FrameTiming>& t) {
  auto mean_of = [&](auto field) {
    double s = 0;
    for (const core::FrameTiming& f : t) s += field(f);
    return t.empty() ? 0.0 : s / t.size();
  };
  // total: the stages' sum (io excluded), as the paper's timing table counts; wall: the loop's
  // elapsed time per frame, io included, less what overlapped (core::FramePipelining).
  const double total = mean_of([](const core::FrameTiming& f) { return f.pipeline_ms(); });
  const double wall = mean_of([](const core::FrameTiming& f) { return f.wall_ms; });
  return {{"odometry", mean_of([](const core::FrameTiming& f) { return f.odometry_ms; })},
          {"inputs", mean_of([](const core::FrameTiming& f) { return f.inputs_ms; })},
          {"measurement", mean_of([](const core::FrameTiming& f) { return f.measurement_ms; })},
          {"filter", mean_of([](const core::FrameTiming& f) { return f.filter_ms; })},
          {"search", mean_of([](const core::FrameTiming& f) { return f.search_ms; })},
          {"total", total},
          {"io_excluded", mean_of([](const core::FrameTiming& f) { return f.io_ms; })},
          {"hz", total > 0 ? 1000.0 / total : 0.0},
          {"wall", wall},
          {"wall_hz", wall > 0 ? 1000.0 / wall : 0.0}};
}

nlohmann::json nis_summary(const std::vector<double>& nis) {
  if (nis.empty()) return nullptr;
  std::vector<double> sorted = nis;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  int above = 0;
  for (double v : nis) {
    sum += v;
    above += v > kChi2ThreeDof95;
  }
  return {{"mean", sum / nis.size()},
          {"median", sorted[sorted.size() / 2]},
          {"fraction_above_chi2_95", static_cast<double>(above) / nis.size()},
          {"chi2_95_bound", kChi2ThreeDof95}};
}

void write_timings_csv(const fs::path& path, const std::vector<core::FrameTiming>& t, int first) {
  std::ostringstream s;
  s << "frame,io_ms,odometry_ms,inputs_ms,measurement_ms,filter_ms,search_ms,pipeline_ms,wall_ms\n";
  for (std::size_t i = 0; i < t.size(); ++i)
    s << first + static_cast<int>(i) << "," << t[i].io_ms << "," << t[i].odometry_ms << ","
      << t[i].inputs_ms << "," << t[i].measurement_ms << "," << t[i].filter_ms << ","
      << t[i].search_ms << "," << t[i].pipeline_ms() << "," << t[i].wall_ms << "\n";
  base::write_text_atomically(path, s.str());
}

// Per frame: distance travelled, errors and the GT pose, so that pooled statistics and plots
// need neither the sequence nor its map.
void write_errors_csv(const fs::path& path, const core::TrackRecord& r, const ErrorsAlong& e,
                      int first) {
  std::ostringstream s;
  s.precision(10);
  s << "frame,distance_m,trans_error_m,rot_error_deg,gt_x_m,gt_y_m,gt_theta_rad\n";
  for (std::size_t i = 0; i < e.trans_m.size(); ++i)
    s << first + static_cast<int>(i) << "," << e.distance_m[i] << "," << e.trans_m[i] << ","
      << e.rot_deg[i] << "," << r.gt[i].x << "," << r.gt[i].y << "," << r.gt[i].theta << "\n";
  base::write_text_atomically(path, s.str());
}

// Where the faults were and where recoveries ran, at the GT poses of those frames.
std::vector<MapMarkers> event_markers(const TrackMethod& method, const core::TrackRecord& record,
                                      int first) {
  MapMarkers faults{"fault (blank, noise or drop)", {}, cv::Scalar(0, 140, 255), 4, cv::FILLED};
  for (std::size_t i = 0; i < record.gt.size(); ++i)
    if (core::fault_at(method.faults, first + static_cast<int>(i)))
      faults.at.push_back(record.gt[i]);
  MapMarkers recoveries{"recovery (large-offset search)", {}, cv::Scalar(200, 0, 200), 10, 2};
  MapMarkers declined{
      "declined search (no better than the prediction)", {}, cv::Scalar(150, 150, 150), 10, 2};
  for (const core::RecoveryEvent& e : record.recoveries)
    (e.accepted ? recoveries : declined)
        .at.push_back(record.gt.at(static_cast<std::size_t>(e.frame - first)));
  return {faults, recoveries, declined};
}

void write_pictures(const fs::path& out, const SequenceInputs& inputs, const TrackMethod& method,
                    const core::TrackRecord& record, const ErrorsAlong& errors, int first) {
  const std::string name = inputs.sequence().description().name;
  const std::vector<MapMarkers> markers = event_markers(method, record, first);
  const cv::Mat picture = draw_tracks_on_map(
      inputs.map(), inputs.map_info(),
      {{"ground truth", record.gt, cv::Scalar(0, 170, 0)},
       {method.label, record.estimates, cv::Scalar(0, 0, 230)}},
      name + ": " + method.label + " (" +
          datasets::name_of(inputs.sequence().description().radar_source) + " radar)",
      900, 30.0, markers);
  write_picture_png(out / "track.png", picture);
  MapTrack coloured{method.label + " (colour: translation error)", record.estimates,
                    cv::Scalar(0, 0, 230)};
  coloured.colour_values = errors.trans_m;
  coloured.colour_max = method.config.offset_range_m;  // the divergence bound
  coloured.colour_label = "translation error [m]";
  const cv::Mat by_error = draw_tracks_on_map(
      inputs.map(), inputs.map_info(),
      {{"ground truth", record.gt, cv::Scalar(150, 150, 150)}, coloured},
      name + ": " + method.label + ", error along the track (" +
          datasets::name_of(inputs.sequence().description().radar_source) + " radar)",
      900, 30.0, markers);
  write_picture_png(out / "track_error.png", by_error);
  LineSeries trans{"translation error [m]", errors.distance_m, errors.trans_m, {200, 80, 0}};
  LineSeries rot{"heading error [deg]", errors.distance_m, errors.rot_deg, {0, 0, 220}};
  plot_lines(out / "error.png", {trans, rot},
             {name + ": " + method.label + ", error along the distance travelled",
              "distance travelled [m]", "error", false, 1000, 450});
}

}  // namespace

nlohmann::json write_track_outputs(const fs::path& out, const SequenceInputs& inputs,
                                   const TrackMethod& method, const core::TrackRecord& record,
                                   int first, int end, double diverge_frames) {
  fs::create_directories(out);
  datasets::write_pose2_file(out / "est.txt", record.estimates);
  // The same estimate for evo and the KITTI tools: TUM with the frames' radar stamps (z = 0).
  metrics::Trajectory stamped = datasets::to_trajectory(record.estimates);
  for (std::size_t k = 0; k < record.estimates.size(); ++k)
    stamped.stamps_s.push_back(
        static_cast<double>(inputs.sequence().frame(static_cast<std::size_t>(first) + k).stamp_ns) *
        1e-9);
  metrics::write_trajectory(out / "est.tum", stamped, metrics::TrajectoryFormat::kTum);
  metrics::write_trajectory(out / "est.kitti", stamped, metrics::TrajectoryFormat::kKitti);
  metrics::write_covariances(out / "cov.txt", record.covariances);
  write_timings_csv(out / "timings.csv", record.timings, first);
  write_odometry_csv(out / "odometry.csv", record, first);
  const ErrorsAlong errors = errors_along(record);
  write_errors_csv(out / "errors.csv", record, errors, first);

  const datasets::SequenceDescription& d = inputs.sequence().description();
  nlohmann::json report = metrics::evaluate_trajectory(
      datasets::to_trajectory(record.gt), datasets::to_trajectory(record.estimates),
      record.covariances, metrics::EvaluationOptions{});
  const nlohmann::json div = divergence(errors, method.config.offset_range_m, diverge_frames);
  report["sequence"] = d.name;
  report["radar_source"] = datasets::name_of(d.radar_source);
  report["method"] = {{"filter", method.filter},
                      {"measurement", method.measurement},
                      {"training", method.training.empty() ? nlohmann::json(nullptr)
                                                           : nlohmann::json(method.training)},
                      {"label", method.label},
                      {"odometry", method.odometry},
                      {"particles", method.particles},
                      {"threads", method.threads},
                      {"pipeline", method.pipeline},
                      {"precision", method.precision},
                      {"conv_kernels", method.conv_kernels},
                      {"process_noise", method.process_noise},
                      {"lost_std_fraction", method.lost_std_fraction},
                      {"recovery_min_gain", method.recovery_min_gain},
                      {"recovery_confirmation", method.recovery_confirmation},
                      {"odom_sigma_m", method.odom_sigma_m},
                      {"odom_sigma_deg", method.odom_sigma_deg},
                      {"weights", method.weights}};
  report["config"] = core::to_json(method.config);
  report["frame_range"] = {first, end};
  report["diverged"] = div["diverged"];
  report["divergence"] = div;
  report["timing_ms_per_frame"] = timing_summary(record.timings);
  report["nis"] = nis_summary(record.nis);
  if (report.contains("nees")) report["nees"].update(nees_tracked(record));
  report["ate"].update(fractions_within(errors.trans_m));
  report["odometry"] = odometry_summary(record);
  report["recovery"] = recovery_summary(record, first, method.recovery);
  report["faults"] = faults_summary(method.faults);
  std::vector<fs::path> inputs_hashed = {inputs.sequence().dir() / "sequence.json",
                                         inputs.sequence().map_json()};
  if (!method.weights.empty()) inputs_hashed.push_back(method.weights);
  report["provenance"] = make_provenance(inputs_hashed, datasets::name_of(d.radar_source));
  write_pictures(out, inputs, method, record, errors, first);
  base::write_text_atomically(out / "report.json", report.dump(2) + "\n");
  std::cout << "rall track: " << d.name << " frames " << first << ":" << end << ", " << method.label
            << ": ATE RMSE " << report["ate"]["trans_rmse_m"].get<double>() << " m, "
            << report["ate"]["rot_rmse_deg"].get<double>() << " deg"
            << (div["diverged"].get<bool>() ? " (DIVERGED)" : "") << ", "
            << report["timing_ms_per_frame"]["total"].get<double>() << " ms/frame ("
            << report["timing_ms_per_frame"]["wall"].get<double>() << " elapsed) -> "
            << (out / "report.json").string()
            << " (radar_source: " << datasets::name_of(d.radar_source) << ")\n";
  return report;
}

}  // namespace rall::tools
