// CLI11 wiring of the dataset-side subcommands: sim compare, map build, world, simulate,
// dataset build and dataset info.
#include <memory>

#include "cli_registry.hpp"
#include "commands/commands.hpp"
#include "commands/map_build.hpp"
#include "commands/simulate.hpp"
#include "commands/world.hpp"

namespace rall::tools {

namespace {
constexpr const char* kDescribeOnlyHelp =
    "Write sequence.json, GT and odometry only; frames render on demand when read";
// The layouts a download or a simulation is in (release folders are made by dataset build).
const std::vector<std::pair<std::string, datasets::SequenceLayout>> kRealLayouts = {
    {"robotcar", datasets::SequenceLayout::kRobotCar},
    {"mulran", datasets::SequenceLayout::kMulRan}};
}  // namespace

std::vector<RegisteredCommand> register_dataset_commands(CLI::App& app) {
  std::vector<RegisteredCommand> out;

  auto* sim = app.add_subcommand("sim", "Radar simulator utilities");
  sim->require_subcommand(1);
  auto compare_args = std::make_shared<SimCompareArgs>();
  auto* compare = sim->add_subcommand(
      "compare", "Simulated versus real radar in numbers, with thresholds and a naive baseline");
  compare->add_option("--data", compare_args->data, "The shared data folder (../shared/data)")
      ->required()
      ->check(CLI::ExistingDirectory);
  compare->add_option("--out", compare_args->out, "Folder for sim_vs_real.json and .png")
      ->capture_default_str();
  compare->add_option("--params", compare_args->params, "Simulator parameters JSON")
      ->check(CLI::ExistingFile);
  compare->add_option("--seed", compare_args->seed, "Simulator seed")->capture_default_str();
  out.push_back({compare, [compare_args] { return run_sim_compare(*compare_args); }});
  auto clearance_args = std::make_shared<SimClearanceArgs>();
  auto* clearance = sim->add_subcommand(
      "clearance",
      "How close a route drives to its map's structure, and what route_clearance_m frees");
  clearance->add_option("--map", clearance_args->map, "map.json")
      ->required()
      ->check(CLI::ExistingFile);
  clearance->add_option("--poses", clearance_args->poses, "Route: 'x y theta' per line (route.txt)")
      ->required()
      ->check(CLI::ExistingFile);
  clearance->add_option("--out", clearance_args->out, "Report JSON (default: printed)");
  clearance
      ->add_option("--radius-m", clearance_args->radius_m, "Profile cells within this of the route")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  clearance
      ->add_option("--inside-m", clearance_args->inside_m,
                   "A pose closer than this to structure sits inside it")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  out.push_back({clearance, [clearance_args] { return run_sim_clearance(*clearance_args); }});

  auto* map = app.add_subcommand("map", "Lidar maps");
  map->require_subcommand(1);
  auto mb = std::make_shared<MapBuildArgs>();
  auto* build = map->add_subcommand(
      "build", "Accumulate lidar sweeps at GT poses into map.png + map.json (ground removed)");
  build->add_option("--clouds", mb->clouds, "Folder of <timestamp>.bin sweeps")
      ->required()
      ->check(CLI::ExistingDirectory);
  build->add_option("--format", mb->format, "robotcar-velodyne | mulran-ouster")
      ->required()
      ->check(CLI::IsMember({"robotcar-velodyne", "mulran-ouster"}));
  build
      ->add_option("--poses", mb->poses,
                   "'timestamp x y theta' lines, MulRan global_pose.csv or RobotCar "
                   "gt/radar_odometry.csv")
      ->required()
      ->check(CLI::ExistingFile);
  build->add_option("--out", mb->out, "Output folder (map.png, map.json)")->required();
  build->add_option("--res", mb->res, "Metres per pixel")->capture_default_str();
  build->add_option("--z-min", mb->z_min, "Lower edge of the height band, base frame [m]");
  build->add_option("--z-max", mb->z_max, "Upper edge of the height band, base frame [m]");
  build->add_option("--min-hits", mb->min_hits, "Points for a cell to count as occupied")
      ->capture_default_str();
  build->add_option("--every", mb->every, "Use every K-th sweep")->capture_default_str();
  build->add_option("--min-range", mb->min_range, "Drop points nearer the sensor [m]")
      ->capture_default_str();
  build->add_option("--max-range", mb->max_range, "Drop points farther from the sensor [m]")
      ->capture_default_str();
  build->add_option("--margin", mb->margin, "Free border around the data [m]")
      ->capture_default_str();
  build->add_option("--velodyne", mb->velodyne, "left | right | auto (RobotCar)")
      ->capture_default_str()
      ->check(CLI::IsMember({"left", "right", "auto"}));
  build->add_option("--extrinsic", mb->extrinsic, "X Y Z ROLL PITCH YAW of the sensor (m, rad)")
      ->expected(6);
  out.push_back({build, [mb] { return run_map_build(*mb); }});

  auto wa = std::make_shared<WorldArgs>();
  auto* world = app.add_subcommand(
      "world", "Generate a procedural city, a loop driven through it and drifting odometry");
  world->add_option("--out", wa->out, "Output folder (map.png, map.json, gt.txt, odom.txt, ...)")
      ->required();
  world->add_option("--params", wa->params, "world.json (missing keys keep their defaults)")
      ->check(CLI::ExistingFile);
  world->add_option("--seed", wa->seed, "Seed (overrides the params')");
  world->add_option("--frames", wa->frames, "Frames at 4 Hz (overrides the params')");
  out.push_back({world, [wa] { return run_world(*wa); }});

  auto sa = std::make_shared<SimulateArgs>();
  auto* simulate = app.add_subcommand(
      "simulate", "Render radar along GT poses on a map, written in the RobotCar or MulRan layout");
  simulate->add_option("--map", sa->map, "map.json")->required()->check(CLI::ExistingFile);
  simulate->add_option("--poses", sa->poses, "GT route, 'x y theta' per frame in the map frame")
      ->required()
      ->check(CLI::ExistingFile);
  simulate->add_option("--odometry", sa->odometry, "Odometry steps 'dx dy dtheta' (release)")
      ->check(CLI::ExistingFile);
  simulate->add_option("--sensor", sa->sensor, "cts350x | cir204h")
      ->capture_default_str()
      ->check(CLI::IsMember({"cts350x", "cir204h"}));
  simulate->add_option("--frames", sa->frames, "A:B, half-open (default: all)");
  simulate->add_option("--seed", sa->seed, "Simulator seed")->capture_default_str();
  add_choice(simulate, "--layout", sa->layout, kRealLayouts, "Dataset layout to write");
  simulate->add_option("--params", sa->params, "Simulator parameters JSON")
      ->check(CLI::ExistingFile);
  simulate
      ->add_option("--vegetation", sa->vegetation,
                   "Vegetation mask PNG of the map's size (rall world writes one)")
      ->check(CLI::ExistingFile);
  simulate->add_option("--name", sa->name, "Sequence name (default: the folder's)");
  simulate->add_option("--threads", sa->threads, "Render threads")->capture_default_str();
  simulate->add_flag("--describe-only", sa->describe_only, kDescribeOnlyHelp);
  simulate->add_flag("--quiet", sa->quiet, kQuietHelp);
  simulate->add_option("--out", sa->out, "Output sequence folder")->required();
  out.push_back({simulate, [sa] { return run_simulate(*sa); }});

  auto* dataset = app.add_subcommand("dataset", "Named benchmark sequences and sequence folders");
  dataset->require_subcommand(1);
  auto db = std::make_shared<DatasetBuildArgs>();
  auto* dbuild = dataset->add_subcommand(
      "build", "Materialise a named simulated sequence (oxford-sim-01..06, dcc-sim-01..03, ...)");
  dbuild->add_option("name", db->name, "Sequence name")->required();
  dbuild->add_option("--data", db->data, "The release folder (rall-official)")
      ->required()
      ->check(CLI::ExistingDirectory);
  dbuild->add_option("--out", db->out, "Output sequence folder")->required();
  dbuild->add_option("--frames", db->frames, "A:B, half-open (default: all)");
  dbuild->add_option("--params", db->params, "Simulator parameters JSON")->check(CLI::ExistingFile);
  dbuild->add_option("--threads", db->threads, "Render threads")->capture_default_str();
  dbuild->add_flag("--describe-only", db->describe_only, kDescribeOnlyHelp);
  dbuild->add_flag("--quiet", db->quiet, kQuietHelp);
  out.push_back({dbuild, [db] { return run_dataset_build(*db); }});

  auto dn = std::make_shared<DatasetInitArgs>();
  auto* dinit = dataset->add_subcommand(
      "init", "Write sequence.json for a real RobotCar or MulRan download (which stays read-only)");
  dinit->add_option("data", dn->data, "The download's sequence folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_choice(dinit, "--layout", dn->layout, kRealLayouts, "The download's layout")->required();
  dinit->add_option("--map", dn->map, "map.json of the prior map")
      ->required()
      ->check(CLI::ExistingFile);
  dinit->add_option("--name", dn->name, "Sequence name (default: the folder's)");
  dinit->add_option("--gt-to-map", dn->gt_to_map, "X Y THETA: the GT frame on the map")
      ->expected(3);
  dinit->add_option("--utm-origin", dn->utm_origin, "E N subtracted from MulRan UTM")->expected(2);
  dinit->add_option("--out", dn->out, "Folder for sequence.json (default: the download's)");
  out.push_back({dinit, [dn] { return run_dataset_init(*dn); }});

  auto oa = std::make_shared<OdometryArgs>();
  auto* odom = app.add_subcommand("odometry", "ICP radar odometry over a sequence folder");
  odom->add_option("--sequence", oa->sequence, "Sequence folder (sequence.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  odom->add_option("--out", oa->out, "Steps 'dx dy dtheta' (release format)")->required();
  odom->add_option("--cov", oa->cov, "Per-step covariances (9 numbers per line)");
  odom->add_option("--report", oa->report, "JSON report of the integrated odometry against GT");
  odom->add_option("--params", oa->params, "Odometry parameters JSON")->check(CLI::ExistingFile);
  odom->add_option("--tum", oa->tum,
                   "Also write the integrated poses as TUM (radar stamps, z = 0)");
  odom->add_option("--kitti", oa->kitti, "Also write the integrated poses as KITTI 3x4 rows");
  odom->add_flag("--quiet", oa->quiet, kQuietHelp);
  out.push_back({odom, [oa] { return run_odometry(*oa); }});

  auto di = std::make_shared<DatasetInfoArgs>();
  auto* dinfo = dataset->add_subcommand("info", "Summarise a sequence folder (its sequence.json)");
  dinfo->add_option("dir", di->dir, "Sequence folder")->required()->check(CLI::ExistingDirectory);
  dinfo->add_flag("--json", di->json, "Print JSON");
  out.push_back({dinfo, [di] { return run_dataset_info(*di); }});
  return out;
}

}  // namespace rall::tools
