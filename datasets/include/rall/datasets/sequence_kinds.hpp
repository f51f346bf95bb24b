#pragma once
// The choices a sequence.json makes, as enums: parsed once where the file (or a command line)
// is read, named back only where a file or a report is written. The names are sequence.json's.
#include <string>

#include "rall/base/named_choices.hpp"

namespace rall::datasets {

// Where a sequence's radar and GT files are and how they are named (datasets/README.md).
enum class SequenceLayout {
  kRobotCar,  // "robotcar": radar/<first azimuth us>.png, radar.timestamps, gt/radar_odometry.csv
  kMulRan,    // "mulran": sensor_data/radar/polar/<last azimuth ns>.png, global_pose.csv
  kRelease,   // "release": the RaLL release's GT lines and pre-rendered cartesian images
};

enum class GtFormat {
  kRall,                   // "rall": x y theta per frame
  kRobotCarRadarOdometry,  // "robotcar-radar-odometry": gt/radar_odometry.csv, relative
  kMulRanGlobalPose,       // "mulran-global-pose": global_pose.csv, UTM
};

enum class OdomFormat {
  kNone,     // "": no odometry file
  kRallRel,  // "rall-rel": dx dy dtheta per step, in the earlier frame's body frame
};

enum class RadarSource {
  kReal,       // "real": a dataset's own scans
  kSimulated,  // "simulated": rendered by rall's simulator (sim_seed, sim_params)
};

using base::name_in;
using base::NamedChoices;

// Every value with its name, in declaration order (for the JSON reader and the CLI).
const NamedChoices<SequenceLayout>& sequence_layouts();
const NamedChoices<GtFormat>& gt_formats();
const NamedChoices<OdomFormat>& odom_formats();
const NamedChoices<RadarSource>& radar_sources();

const std::string& name_of(SequenceLayout layout);
const std::string& name_of(GtFormat format);
const std::string& name_of(OdomFormat format);
const std::string& name_of(RadarSource source);

}  // namespace rall::datasets
