#pragma once
// Simulated sequences written in the real RobotCar or MulRan layout, so the real adapters read
// them back: one code path for real and simulated data.
//
// robotcar: radar/<first azimuth us>.png (the dataset's polar layout with per-row metadata),
//   radar.timestamps, gt/radar_odometry.csv (rows source = later scan, dataset frame y right),
//   odom.txt (release dx dy dtheta) when odometry is given, sequence.json (gt_to_map = the
//   first frame's pose).
// mulran: sensor_data/radar/polar/<last azimuth ns>.png, global_pose.csv (UTM = map frame +
//   utm_origin_m, at the radar stamps), odom.txt, sequence.json.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "rall/core/pose2.hpp"
#include "rall/datasets/sequence_kinds.hpp"
#include "rall/sim/radar_simulator.hpp"
#include "rall/sim/sim_params.hpp"

namespace rall::datasets {

// Simulated clocks start here (2020-09-13T12:26:40Z), one frame every frame_period_s.
inline constexpr int64_t kSimEpochNs = 1'600'000'000'000'000'000;
// A UTM-sized origin for simulated MulRan GT, so readers exercise the double-precision path.
inline constexpr double kSimUtmEasting = 353000.0, kSimUtmNorthing = 4026000.0;

// The vegetation mask of a simulated world (empty path: none). Throws base::InputError naming
// the file when it is not 8-bit gray of the map's size.
cv::Mat load_vegetation_mask(const std::filesystem::path& png, const cv::Mat& map);

// Frame route_frame as the layout's reader returns it from the written file (a MulRan polar
// PNG stores no azimuths or per-azimuth stamps, so those come back uniform and empty).
core::PolarScan render_as_written(const sim::RadarSimulator& simulator, int route_frame,
                                  const core::Pose2& pose, double period_s, SequenceLayout layout);

struct SimulationRequest {
  std::string name;
  std::filesystem::path map_json;    // the map the world is built from (absolute or relative)
  std::filesystem::path route_file;  // the full GT route, x y theta per line, map frame
  // Optional: map cells whose structure is vegetation (penetrable, weak), a PNG of the map's
  // size, as the world generator writes it.
  std::filesystem::path vegetation_png;
  std::vector<core::Pose2> route;     // its poses
  std::vector<core::Pose2> odometry;  // release steps along the route (may be empty)
  core::RadarSensor sensor;
  SequenceLayout layout = SequenceLayout::kRobotCar;  // robotcar or mulran
  int first = 0, end = 0;                             // route frames [first, end)
  uint64_t seed = 1;
  sim::RadarSimParams params;
  int threads = 2;
  // false: write the description, GT and odometry only; frames are then rendered on demand
  // when read (Sequence::scan), the same bytes as written ones.
  bool render_frames = true;
  // Called after each frame with (frames done, frames in all).
  std::function<void(int, int)> progress;
};

struct SimulationSummary {
  int rendered = 0;              // frames rendered now
  int kept = 0;                  // frames whose files were already there (a resumed run)
  long route_cleared_cells = 0;  // map cells the world frees around the route (route_clearance_m)
  std::filesystem::path dir;
};

// Writes DIR in the layout; frames already written (complete files, since writes are atomic)
// are kept, so a killed run resumes. Throws std::invalid_argument on an empty or out-of-range
// frame span or an unknown layout.
SimulationSummary write_simulated_sequence(const SimulationRequest& request,
                                           const std::filesystem::path& dir);

}  // namespace rall::datasets
