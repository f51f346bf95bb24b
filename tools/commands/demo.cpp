// The README's main job on a fresh machine: a procedural world, simulated CTS350-X radar along
// a loop through it, read back through sequence.json like any dataset, then localization along
// the loop with the committed quick model (rall track: KF on the network's measurements, ICP
// odometry), a report and pictures.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "commands/localization.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/core/png_write.hpp"
#include "rall/core/progress.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/radar_texture_stats.hpp"
#include "rall/datasets/sequence.hpp"
#include "rall/datasets/simulated_sequence.hpp"
#include "rall/metrics/report.hpp"
#include "rall/sim/world_generator.hpp"
#include "rall/tools/data_home.hpp"
#include "rall/tools/map_overlay.hpp"
#include "rall/tools/provenance.hpp"
#include "summary.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

// The committed quick model: stage l3's when present, else stage l12's.
fs::path default_weights() {
  const fs::path models = results_file("models");
  for (const char* run : {"quick-l12-l3", "quick-l12"})
    if (fs::exists(models / run / "model.safetensors")) return models / run / "model.safetensors";
  throw std::runtime_error("rall demo: no committed model under " + models.string() +
                           " (quick-l12-l3/ or quick-l12/model.safetensors); pass --weights FILE");
}

// Localization along the loop from GT at the first frame; returns the summary for the report.
nlohmann::json track_the_loop(const DemoArgs& args, const fs::path& out) {
  TrackArgs track;
  track.sequence = (out / "sequence").string();
  track.weights = args.weights.empty() ? default_weights().string() : args.weights;
  track.out = (out / "track").string();
  track.threads = args.threads;
  track.precision = args.precision;
  track.conv_kernel = args.conv_kernel;
  track.quiet = args.quiet;
  track.checkpoint_every = 0;  // the demo starts again after a kill (tools/README.md)
  std::cout << "rall demo: localizing along the loop with " << track.weights << "\n";
  const nlohmann::json r = track_and_report(track);
  return {{"method", r.at("method")},     {"weights", track.weights},
          {"ate", r.at("ate")},           {"diverged", r.at("diverged")},
          {"recovery", r.at("recovery")}, {"timing_ms_per_frame", r.at("timing_ms_per_frame")},
          {"report", "track/report.json"}};
}

std::vector<core::Pose2> dead_reckoning(const core::Pose2& start,
                                        const std::vector<core::Pose2>& steps) {
  std::vector<core::Pose2> poses = {start};
  for (const core::Pose2& s : steps) poses.push_back(core::compose(poses.back(), s));
  return poses;
}

}  // namespace

int run_demo(const DemoArgs& args) {
  const auto started = std::chrono::steady_clock::now();
  const fs::path out(args.out);
  sim::WorldParams world_params;
  world_params.seed = args.seed;
  world_params.frames = args.frames;
  std::cout << "rall demo: generating a world (seed " << args.seed << ", " << args.frames
            << " frames at 4 Hz)\n";
  const sim::GeneratedWorld world = sim::generate_world(world_params);
  sim::write_generated_world(world, world_params, out / "world");

  datasets::SimulationRequest request;
  request.name = "demo-world-" + std::to_string(args.seed);
  request.map_json = out / "world/map.json";
  request.route_file = out / "world/gt.txt";
  request.vegetation_png = out / "world/vegetation.png";
  request.route = world.gt;
  request.odometry = world.odometry;
  request.sensor = core::cts350x();
  request.layout = datasets::SequenceLayout::kRobotCar;
  request.first = 0;
  request.end = static_cast<int>(world.gt.size());
  request.seed = args.seed;
  request.threads = args.threads;
  request.progress =
      core::progress_callback("simulating CTS350-X radar: frame", core::progress_mode(args.quiet));
  datasets::write_simulated_sequence(request, out / "sequence");

  // From here on only what a user of a real download would have: the sequence folder.
  const datasets::Sequence sequence = datasets::Sequence::open(out / "sequence");
  const std::vector<core::Pose2> gt = sequence.gt_poses();
  const std::vector<core::Pose2> odom = dead_reckoning(gt.front(), sequence.odometry());
  nlohmann::json report =
      metrics::evaluate_trajectory(datasets::to_trajectory(gt), datasets::to_trajectory(odom),
                                   std::nullopt, metrics::EvaluationOptions{});
  report["method"] = "odometry only (dead reckoning of the sequence's odom.txt)";
  std::vector<core::PolarScan> sample;
  for (std::size_t i = 0; i < sequence.size(); i += std::max<std::size_t>(1, sequence.size() / 8))
    sample.push_back(sequence.scan(i));
  nlohmann::json texture = datasets::to_json(datasets::compute_texture_stats(sample, {}));
  texture.erase("histogram");
  report["radar"] = {
      {"sensor", "cts350x"}, {"frames", sequence.size()}, {"texture_of_sampled_frames", texture}};
  report["world"] = {{"seed", args.seed},
                     {"loop_length_m", world.loop_length_m},
                     {"world_size_m", world.world_size_m}};
  report["tracking"] = track_the_loop(args, out);
  report["provenance"] =
      make_provenance({out / "world/map.png", out / "world/gt.txt", out / "world/odom.txt",
                       report["tracking"]["weights"].get<std::string>()},
                      "simulated");
  base::write_text_atomically(out / "report.json", report.dump(2) + "\n");

  core::MapInfo info = core::read_map_json(sequence.map_json());
  const cv::Mat map = core::load_map_image(info);
  const cv::Mat tracks = draw_tracks_on_map(
      map, info,
      {{"ground truth", gt, {40, 160, 40}}, {"odometry (drifting)", odom, {40, 40, 220}}},
      "rall demo: procedural world, simulated radar (not real data)");
  datasets::CartesianGrid grid;
  grid.size_px = tracks.rows;
  grid.res_m = 0.25;
  const std::size_t shown = sequence.size() / 3;
  const cv::Mat radar = overlay_radar_on_map(
      datasets::polar_to_cartesian(sequence.scan(shown), grid), map, info, gt[shown], grid.res_m,
      "frame " + std::to_string(shown) + ": simulated radar (yellow) on the map (blue)");
  cv::Mat picture;
  cv::hconcat(std::vector<cv::Mat>{tracks, radar}, picture);
  core::write_png_atomically(out / "demo.png", picture);

  std::cout << "odometry alone:\n";
  print_summary(std::cout, report);
  const nlohmann::json& ate = report["tracking"]["ate"];
  std::printf("localization (%s): ATE trans RMSE %.3f m, median %.3f m; rot RMSE %.3f deg%s\n",
              report["tracking"]["method"].value("label", "?").c_str(),
              ate.value("trans_rmse_m", 0.0), ate.value("trans_median_m", 0.0),
              ate.value("rot_rmse_deg", 0.0),
              report["tracking"].value("diverged", false) ? " (diverged)" : "");
  const nlohmann::json& timing = report["tracking"]["timing_ms_per_frame"];
  std::printf(
      "localization speed: %.1f ms a frame in its stages (%.1f Hz), %.1f ms elapsed "
      "(%.1f Hz, radar reads included) on %d threads\n",
      timing.value("total", 0.0), timing.value("hz", 0.0), timing.value("wall", 0.0),
      timing.value("wall_hz", 0.0), args.threads);
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("wrote %s, %s, world/, sequence/, track/ in %.0f s (radar_source: simulated)\n",
              (out / "report.json").c_str(), (out / "demo.png").c_str(), s);
  return 0;
}

}  // namespace rall::tools
