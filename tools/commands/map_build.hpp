#pragma once
// `rall map build`: a binary lidar occupancy map (map.png + map.json in core's convention) from a
// folder of lidar sweeps and the vehicle's ground-truth poses.
#include <optional>
#include <string>
#include <vector>

namespace rall::tools {

struct MapBuildArgs {
  std::string clouds;  // --clouds DIR: <timestamp>.bin sweeps
  std::string format;  // --format robotcar-velodyne | mulran-ouster
  std::string poses;   // --poses FILE: "timestamp x y theta", MulRan global_pose.csv or RobotCar
                       //   gt/radar_odometry.csv (told apart by content)
  std::string out;     // --out DIR: writes DIR/map.png and DIR/map.json
  double res = 0.25;   // --res M [m/px]
  // --z-min / --z-max: the height band in the base frame [m]. Give both or neither; with
  // neither the ground is estimated from the first sweeps and the band is ground + [0.5, 3.5].
  std::optional<double> z_min, z_max;
  int min_hits = 3;                          // --min-hits N: points in a cell for it to be occupied
  int every = 1;                             // --every K: use every K-th sweep inside the pose span
  double min_range = 3.0, max_range = 60.0;  // --min-range / --max-range M, from the sensor
  double margin = 20.0;                      // --margin M: free border around the data
  // --velodyne left | right | auto (RobotCar only; auto: "right" in the folder name -> right).
  std::string velodyne = "auto";
  // --extrinsic X Y Z ROLL PITCH YAW (m, rad; R = Rz Ry Rx): the sensor in the base frame.
  // Empty: the dataset's published calibration (datasets/README.md, "Lidar map builder").
  std::vector<double> extrinsic;
};

// Throws base::InputError on bad input files, std::invalid_argument on bad arguments.
int run_map_build(const MapBuildArgs& args);

}  // namespace rall::tools
