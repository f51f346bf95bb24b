#pragma once
// One description of a sequence, real or simulated: DIR/sequence.json, the only thing
// `rall track`, `rall train` and `rall dataset info` read to find frames, GT, odometry and map.
//
//   name, layout (robotcar | mulran | release), sensor (cts350x | cir204h), range_res_m,
//   azimuth_ccw, map (a map.json, relative to DIR or absolute), gt_file + gt_format,
//   odom_file + odom_format ("" when there is none), first_frame, num_frames,
//   radar_source (real | simulated), gt_to_map [x, y, theta] (the GT file's frame in the map:
//   RobotCar GT is relative only, so this is the absolute start pose; MulRan GT is UTM, so this
//   places UTM minus utm_origin_m on the map), utm_origin_m [e, n] (MulRan), and for simulated
//   data sim_seed, sim_params and sim_route (the full GT route in the map frame that the
//   simulated world was built along, sim_route_first: the route line of frame 0, and
//   sim_vegetation: the world's vegetation mask when it had one), and
//   data_dir: where the layout's files are when not beside sequence.json (a read-only download),
//   and for the release layout radar_dir: its pre-rendered cartesian images <i+1>.png for GT
//   line i (the release's scripts read them; they are not public), frames 0.25 s apart.
//
// gt_format: rall (x y theta per frame, the map frame after gt_to_map), robotcar-radar-odometry
// (gt/radar_odometry.csv chained from the first scan), mulran-global-pose (global_pose.csv,
// interpolated at the radar stamps). odom_format: rall-rel (dx dy dtheta, line i moves frame
// i to i + 1 in frame i's body frame).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "rall/core/radar/polar_scan.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/sequence_kinds.hpp"
#include "rall/sim/sim_params.hpp"

namespace rall::sim {
class RadarSimulator;
class SimWorld;
}  // namespace rall::sim

namespace rall::datasets {

struct SequenceDescription {
  std::string name;
  SequenceLayout layout = SequenceLayout::kRobotCar;
  std::string sensor = "cts350x";
  double range_res_m = 0.0432;
  bool azimuth_ccw = false;
  std::string map;
  std::string gt_file;
  GtFormat gt_format = GtFormat::kRall;
  std::string odom_file;
  OdomFormat odom_format = OdomFormat::kNone;
  int first_frame = 0;
  int num_frames = 0;
  RadarSource radar_source = RadarSource::kReal;
  core::Pose2 gt_to_map;
  std::optional<std::array<double, 2>> utm_origin_m;
  std::optional<uint64_t> sim_seed;
  std::optional<nlohmann::json> sim_params;
  std::string sim_route;
  int sim_route_first = 0;
  std::string sim_vegetation;  // the world's vegetation mask PNG, when it had one
  std::string data_dir;        // "" : the folder of sequence.json
  std::string radar_dir;       // release layout only
};

// The release's files of one paper sequence (release_catalog.hpp), e.g. "Oxford-02", with an
// optional folder of its pre-rendered cartesian images. Throws base::InputError naming a
// missing file, std::invalid_argument on an unknown name.
SequenceDescription describe_release_sequence(const std::filesystem::path& release_root,
                                              const std::string& paper_name,
                                              const std::string& map_json,
                                              const std::string& radar_dir = "");

// A description of a real download in its layout's own file names (gt/radar_odometry.csv or
// global_pose.csv, every scan listed), counting its frames. Throws base::InputError naming
// what is missing.
SequenceDescription describe_real_sequence(const std::filesystem::path& data_dir,
                                           SequenceLayout layout, const std::string& map_json,
                                           const std::string& name);

nlohmann::json to_json(const SequenceDescription& d);
// Throws base::InputError naming `source` and the key on an unknown or missing key, a wrong
// type or a value outside its set.
SequenceDescription sequence_description_from_json(const nlohmann::json& j,
                                                   const std::string& source);
SequenceDescription read_sequence_json(const std::filesystem::path& path);
void write_sequence_json(const std::filesystem::path& path, const SequenceDescription& d);
core::RadarSensor sensor_of(const SequenceDescription& d);

struct SequenceFrame {
  int64_t stamp_ns = 0;  // the sweep's middle (sweep_instant.hpp); release: frame index / 4 Hz
  std::filesystem::path radar_file;  // may not exist for simulated data rendered on demand
  core::Pose2 gt;                    // map frame
};

// A sequence folder opened through its sequence.json. Frames are num_frames from first_frame
// of the layout's scan list.
class Sequence {
 public:
  // Throws base::InputError naming the file on a missing or malformed sequence.json, GT,
  // odometry or radar listing, or on fewer frames than the description claims.
  static Sequence open(const std::filesystem::path& dir);
  ~Sequence();
  Sequence(Sequence&&) noexcept;
  Sequence& operator=(Sequence&&) noexcept;

  const SequenceDescription& description() const { return description_; }
  const std::filesystem::path& dir() const { return dir_; }
  std::size_t size() const { return frames_.size(); }
  const SequenceFrame& frame(std::size_t i) const { return frames_.at(i); }
  std::vector<core::Pose2> gt_poses() const;
  // Steps between consecutive frames (size() - 1), or empty without an odometry file.
  const std::vector<core::Pose2>& odometry() const { return odometry_; }
  std::filesystem::path map_json() const;
  // Reads frame i's radar file; for simulated data whose file is missing, renders it (the same
  // bytes as when the sequence was written).
  core::PolarScan scan(std::size_t i) const;
  // Simulated sequences only: frame i rendered afresh with other simulator parameters on the
  // sequence's own world and seed (training's domain randomization). Throws
  // std::invalid_argument for real data.
  core::PolarScan scan_rendered_with(std::size_t i, const sim::RadarSimParams& params) const;
  bool is_simulated() const {
    return description_.radar_source == RadarSource::kSimulated &&
           description_.sim_params.has_value();
  }
  const sim::RadarSimParams& sim_params() const;
  // Frame i as a cartesian image: the release layout's own pre-rendered PNG (which must be
  // grid.size_px square), otherwise scan(i) converted on `grid`.
  cv::Mat cartesian(std::size_t i, const CartesianGrid& grid) const;
  // Metres along the GT and seconds between the first and last frame.
  double length_m() const;
  double duration_s() const;

 private:
  Sequence() = default;
  std::filesystem::path dir_;
  SequenceDescription description_;
  std::vector<SequenceFrame> frames_;
  std::vector<core::Pose2> odometry_;
  struct OnDemand;
  void prepare_on_demand() const;
  core::PolarScan render_on_demand(std::size_t i, const sim::RadarSimParams* params) const;
  mutable std::unique_ptr<OnDemand> on_demand_;
};

}  // namespace rall::datasets
