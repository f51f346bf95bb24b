#include "commands/simulate.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>

#include "commands/commands.hpp"
#include "commands/frame_span.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/core/map_info.hpp"
#include "rall/core/progress.hpp"
#include "rall/datasets/named_sequences.hpp"
#include "rall/datasets/pose_file.hpp"
#include "rall/datasets/sequence.hpp"
#include "rall/datasets/simulated_sequence.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

core::RadarSensor sensor_by_name(const std::string& name) {
  if (name == "cts350x") return core::cts350x();
  if (name == "cir204h") return core::cir204h();
  throw std::invalid_argument("unknown sensor '" + name + "' (expected cts350x or cir204h)");
}

datasets::SimulationSummary simulate(datasets::SimulationRequest request, const fs::path& out,
                                     bool quiet) {
  std::cout << "rall simulate: " << request.name << ", " << request.sensor.name << " in the "
            << datasets::name_of(request.layout) << " layout, frames " << request.first << ":"
            << request.end << " of " << request.route.size() << ", seed " << request.seed << " -> "
            << out.string() << "\n";
  request.progress = core::progress_callback("simulate: frame", core::progress_mode(quiet));
  const auto summary = datasets::write_simulated_sequence(request, out);
  std::cout << "rendered " << summary.rendered << " frames, kept " << summary.kept
            << " already written; " << summary.route_cleared_cells << " map cells cleared within "
            << request.params.route_clearance_m << " m of the route; "
            << (out / "sequence.json").string() << "\n";
  return summary;
}

}  // namespace

int run_simulate(const SimulateArgs& args) {
  datasets::SimulationRequest r;
  r.name = args.name.empty() ? fs::path(args.out).filename().string() : args.name;
  r.map_json = args.map;
  r.route_file = args.poses;
  r.vegetation_png = args.vegetation;
  r.route = datasets::read_pose2_file(args.poses);
  if (!args.odometry.empty()) r.odometry = datasets::read_odometry_steps_file(args.odometry);
  r.sensor = sensor_by_name(args.sensor);
  r.layout = args.layout;
  int usable = static_cast<int>(r.route.size());
  if (!r.odometry.empty()) usable = std::min(usable, static_cast<int>(r.odometry.size()) + 1);
  std::tie(r.first, r.end) = parse_frame_span(args.frames, usable);
  r.seed = args.seed;
  r.params = load_sim_params(args.params);
  r.threads = args.threads;
  r.render_frames = !args.describe_only;
  simulate(r, args.out, args.quiet);
  return 0;
}

int run_dataset_build(const DatasetBuildArgs& args) {
  const auto named = datasets::find_named_sim_sequence(args.name);
  if (!named)
    throw std::invalid_argument("unknown sequence '" + args.name +
                                "' (known: " + datasets::named_sim_sequence_list() + ")");
  const fs::path release = args.data;
  datasets::check_release_folder(release, {named->release});
  fs::create_directories(args.out);

  core::MapInfo info;
  info.image = fs::absolute(release / "maps" / named->release.map.image);
  info.res_m = 0.25;
  info.convention_abcd = named->release.map.convention_abcd;
  const fs::path map_json = fs::path(args.out) / "map.json";
  core::write_map_json(map_json, info);

  datasets::SimulationRequest r;
  r.name = named->name;
  r.map_json = map_json;
  r.route_file = release / named->release.gt;
  r.route = datasets::read_pose2_file(r.route_file);
  r.odometry = datasets::read_odometry_steps_file(release / named->release.odom);
  const int usable =
      std::min(static_cast<int>(r.route.size()), static_cast<int>(r.odometry.size()) + 1);
  r.route.resize(usable);
  r.sensor = sensor_by_name(named->sensor);
  r.layout = named->layout;
  std::tie(r.first, r.end) = parse_frame_span(args.frames, usable);
  r.seed = named->seed;
  r.params = load_sim_params(args.params);
  r.threads = args.threads;
  r.render_frames = !args.describe_only;
  const double mb_per_frame = 0.45;  // measured on simulated frames of both layouts
  std::cout << "rall dataset build: " << named->name << " from " << named->release.name
            << (named->release.training_only ? " (training only)" : "") << ", about "
            << static_cast<int>((r.end - r.first) * mb_per_frame) << " MB of radar PNGs\n";
  const datasets::SimulationSummary summary = simulate(r, args.out, args.quiet);
  // The proof for `rall reproduce plan` that this build finished, with what it read.
  std::vector<fs::path> inputs = {r.route_file, release / named->release.odom, info.image};
  if (!args.params.empty()) inputs.emplace_back(args.params);
  const nlohmann::json report = {{"sequence", named->name},
                                 {"frames", {r.first, r.end}},
                                 {"rendered", r.render_frames},
                                 {"route_clearance_m", r.params.route_clearance_m},
                                 {"route_cleared_cells", summary.route_cleared_cells},
                                 {"provenance", make_provenance(inputs, "simulated")}};
  base::write_text_atomically(fs::path(args.out) / "build_report.json", report.dump(2) + "\n");
  return 0;
}

int run_dataset_init(const DatasetInitArgs& args) {
  const fs::path data(args.data);
  const std::string name =
      args.name.empty() ? fs::absolute(data).lexically_normal().filename().string() : args.name;
  datasets::SequenceDescription d = datasets::describe_real_sequence(
      data, args.layout, fs::absolute(args.map).lexically_normal().string(), name);
  if (args.gt_to_map.size() == 3)
    d.gt_to_map = {args.gt_to_map[0], args.gt_to_map[1], args.gt_to_map[2]};
  if (args.utm_origin.size() == 2)
    d.utm_origin_m = std::array<double, 2>{args.utm_origin[0], args.utm_origin[1]};
  const fs::path out = args.out.empty() ? data : fs::path(args.out);
  fs::create_directories(out);
  datasets::write_sequence_json(out / "sequence.json", d);
  const datasets::Sequence s = datasets::Sequence::open(out);  // refuse what cannot be read back
  std::printf("wrote %s: %zu real %s frames, %.1f m\n", (out / "sequence.json").c_str(), s.size(),
              d.sensor.c_str(), s.length_m());
  return 0;
}

int run_dataset_info(const DatasetInfoArgs& args) {
  const datasets::Sequence s = datasets::Sequence::open(args.dir);
  const datasets::SequenceDescription& d = s.description();
  std::size_t missing = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.frame(i).radar_file.empty() || !fs::exists(s.frame(i).radar_file)) ++missing;
  nlohmann::json j = {{"name", d.name},
                      {"frames", s.size()},
                      {"length_m", s.length_m()},
                      {"duration_s", s.duration_s()},
                      {"sensor", d.sensor},
                      {"layout", datasets::name_of(d.layout)},
                      {"map", s.map_json().string()},
                      {"radar_source", datasets::name_of(d.radar_source)},
                      {"odometry_steps", s.odometry().size()},
                      {"radar_files_missing", missing}};
  if (args.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("%s: %zu frames, %.1f m in %.1f s, %s radar (%s layout), map %s\n", d.name.c_str(),
              s.size(), s.length_m(), s.duration_s(), d.sensor.c_str(),
              datasets::name_of(d.layout).c_str(), s.map_json().string().c_str());
  const bool simulated = d.radar_source == datasets::RadarSource::kSimulated;
  std::printf("radar: %s%s; odometry: %zu steps\n", datasets::name_of(d.radar_source).c_str(),
              simulated
                  ? (" (seed " + std::to_string(*d.sim_seed) + ", not the dataset's radar)").c_str()
                  : "",
              s.odometry().size());
  if (missing > 0)
    std::printf("%zu radar files missing%s\n", missing,
                simulated ? " (rendered on demand when read)" : "");
  return 0;
}

}  // namespace rall::tools
