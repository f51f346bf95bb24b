#pragma once
// The real radar in ../shared/data placed on the release's maps, for every comparison of real
// with simulated radar (`rall sim compare`, `rall table real`):
//   robotcar-sample: eleven CTS350-X scans of drive 2019-01-10-14-36-48; the first is placed
//     at Oxford-02 frame 4379 and refined by map correlation (good to about 0.5 m), the rest
//     chained from it by the sample's gt/radar_odometry.csv;
//   mulran-sample: one CIR204-H frame at DCC-01 frame 0, refined by map correlation (its pose
//     is itself a map-correlation result, good to about 0.5 m).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "rall/core/radar/polar_scan.hpp"
#include "rall/sim/sim_params.hpp"

namespace rall::tools {

struct RealScanSet {
  std::string name;     // robotcar-sample | mulran-sample | a sequence's name
  std::string dataset;  // RobotCar | MulRan
  core::RadarSensor sensor;
  cv::Mat map;  // the lidar map
  core::MapInfo map_info;
  std::vector<core::PolarScan> scans;
  std::vector<core::Pose2> poses;  // one per scan, map frame
  // The route a simulated world is edited along (the release GT nearby).
  std::vector<core::Pose2> world_route;
  nlohmann::json ground_truth;                // how the poses were obtained, with their uncertainty
  std::vector<std::filesystem::path> inputs;  // for provenance
};

// Throw base::InputError naming a missing file. data: the folder holding rall-official/,
// robotcar-sample/ and mulran-sample/.
RealScanSet load_robotcar_sample(const std::filesystem::path& data);
RealScanSet load_mulran_sample(const std::filesystem::path& data);
// Up to max_frames frames, evenly spread, of a real sequence folder (`rall dataset init`), at
// its own GT.
RealScanSet load_real_sequence(const std::filesystem::path& dir, int max_frames);

// A check of the poses, not a correction: per scan, where map correlation would move it
// (refine_offset x, y, theta in the pose's frame, on the alignment's 0.5 m / 1.5 deg grid) and
// the correlation before and after; and where it would move the whole set as one rigid body
// (datasets::align_chain_to_map, down to 0.125 m / 0.375 deg). Slow (grid searches).
nlohmann::json check_poses_by_map_correlation(const RealScanSet& set);

// The simulator's scans at the set's poses (scan i as frame i, 0.25 s apart), on a world built
// from the set's map and edited along its world_route.
std::vector<core::PolarScan> simulate_at_poses(const RealScanSet& set,
                                               const sim::RadarSimParams& params, uint64_t seed);

}  // namespace rall::tools
