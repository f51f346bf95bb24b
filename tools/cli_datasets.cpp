// CLI11 wiring of the dataset-side subcommands: sim compare, map build, world.
#include <memory>

#include "cli_registry.hpp"
#include "commands/commands.hpp"
#include "commands/map_build.hpp"
#include "commands/world.hpp"

namespace rall::tools {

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
  build->add_option("--poses", mb->poses,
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
  return out;
}

}  // namespace rall::tools
