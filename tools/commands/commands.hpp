#pragma once
// The `rall` subcommands as plain functions over parsed arguments (CLI11 stays in main.cpp).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rall/datasets/sweep_instant.hpp"
#include "rall/metrics/alignment.hpp"
#include "rall/metrics/rpe.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/sim/sim_params.hpp"

namespace rall::tools {

struct EvaluateArgs {
  std::string gt, est, format, gt_format, cov, out;
  metrics::Alignment align = metrics::Alignment::kNone;
  metrics::Alignment rpg_align = metrics::Alignment::kSim3;  // whose scale RPG uses
  std::string plot_dir, map;          // --plot DIR, --map MAP.json (the plots' background)
  std::string gt_stamps, est_stamps;  // stamps for formats without them (first column per line)
  metrics::StampUnit stamps_unit = metrics::StampUnit::kSeconds;  // of the stamps files
  // The sweep instant each side's stamps name (sweep_instant.hpp); moved to mid-sweep before
  // pairing. The project's own outputs and dataset pose files are at mid-sweep already.
  datasets::SweepStamp gt_stamps_at = datasets::SweepStamp::kMidSweep;
  datasets::SweepStamp est_stamps_at = datasets::SweepStamp::kMidSweep;
  double t_max_diff_s = 0.125, t_offset_s = 0.0;
  std::vector<double> gt_start = {0.0, 0.0, 0.0};  // x y theta_deg of robotcar-ro's first scan
  double rpe_delta = 1.0;
  metrics::RpeUnit rpe_unit = metrics::RpeUnit::kFrames;
  bool rpe_all_pairs = false;
  std::vector<int> lengths;
  bool strict = false;
};
int run_evaluate(const EvaluateArgs& args);

struct ConvertArgs {
  std::string in, from, to, out, stamps;
  metrics::StampUnit stamps_unit = metrics::StampUnit::kSeconds;
  std::vector<double> start = {0.0, 0.0, 0.0};  // x y theta_deg: where rall-rel steps begin
};
int run_convert(const ConvertArgs& args);

struct TableRoArgs {
  std::string data, out, paper;
  int threads = 2;
};
int run_table_ro(const TableRoArgs& args);

// `rall table tracking` (the work is tools/lib tracking_table.hpp's run_table_tracking).
struct TableTrackingArgs {
  std::string runs, out, paper;  // paper "": results/paper_values.json
};

struct CheckArgs {
  std::string baseline, report;
  double rel = 1e-6, abs = 1e-9;
  std::vector<std::string> overrides, ignore;
};
int run_check(const CheckArgs& args);

struct EmbedArgs {
  std::string weights, scan, map, out;
  int threads = 2;
};
int run_embed(const EmbedArgs& args);

struct DemoArgs {
  std::string out = "out/demo";
  std::string weights;  // "" : the committed quick model (results/models/)
  unsigned seed = 7;
  int frames = 400;
  int threads = 2;
  std::string precision = "auto";
  std::string conv_kernel = "auto";  // libtorch | onednn | auto
  bool quiet = false;
};
int run_demo(const DemoArgs& args);

struct RadarToCartArgs {
  std::string input, out, format, sampling = "bilinear";
  int size = 512;
  double res = 0.25;
  double range_res = 0.0;  // 0: the sensor's default
  double gain = 1.0;       // output = saturate(intensity * gain), for viewing
};
int run_radar_to_cart(const RadarToCartArgs& args);

struct SimCompareArgs {
  std::string data, out = "results", params;
  uint64_t seed = 1;
};
struct OdometryArgs {
  std::string sequence, out, cov, report, params;
  std::string tum, kitti;  // the integrated poses for evo / the KITTI tools ("" : not written)
  bool quiet = false;
};
// ICP radar odometry over a sequence folder: OUT in the release's dx dy dtheta format.
int run_odometry(const OdometryArgs& args);

// Simulator parameters from a JSON file ("" gives the defaults); errors name the file.
sim::RadarSimParams load_sim_params(const std::string& path);

// Exit 3 (a check failed) when a threshold is missed.
int run_sim_compare(const SimCompareArgs& args);

struct SimClearanceArgs {
  std::string map, poses, out;  // out "": print the report
  double radius_m = 3.0;        // cells farther from the route than this are not profiled
  double inside_m = 1.0;  // a pose this close to structure sits inside it (the car's half width)
};
// How close a route drives to its map's occupied cells (commands/sim_clearance.cpp).
int run_sim_clearance(const SimClearanceArgs& args);

struct TableRealArgs {
  std::string data, out = "results";
  std::vector<std::string> weights, sequences;
  int offsets_per_scan = 10;     // sets of several scans (the RobotCar sample, sequences)
  int single_scan_offsets = 40;  // a set of one scan (the MulRan frame)
  int sequence_frames = 20;      // frames used of each --sequence, evenly spread
  uint64_t seed = 1;
  int threads = 2;
  std::string precision = "auto";
  std::string conv_kernel = "auto";  // libtorch | onednn | auto
  bool quiet = false;
  bool check_ground_truth = false;  // per-scan map-correlation check of the poses (slow)
};
// The measurement on real radar: real_radar.json and real_radar.md.
int run_table_real(const TableRealArgs& args);

}  // namespace rall::tools
