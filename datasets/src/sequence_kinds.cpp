#include "rall/datasets/sequence_kinds.hpp"

namespace rall::datasets {

const NamedChoices<SequenceLayout>& sequence_layouts() {
  static const NamedChoices<SequenceLayout> choices = {{"robotcar", SequenceLayout::kRobotCar},
                                                       {"mulran", SequenceLayout::kMulRan},
                                                       {"release", SequenceLayout::kRelease}};
  return choices;
}

const NamedChoices<GtFormat>& gt_formats() {
  static const NamedChoices<GtFormat> choices = {
      {"rall", GtFormat::kRall},
      {"robotcar-radar-odometry", GtFormat::kRobotCarRadarOdometry},
      {"mulran-global-pose", GtFormat::kMulRanGlobalPose}};
  return choices;
}

const NamedChoices<OdomFormat>& odom_formats() {
  static const NamedChoices<OdomFormat> choices = {{"", OdomFormat::kNone},
                                                   {"rall-rel", OdomFormat::kRallRel}};
  return choices;
}

const NamedChoices<RadarSource>& radar_sources() {
  static const NamedChoices<RadarSource> choices = {{"real", RadarSource::kReal},
                                                    {"simulated", RadarSource::kSimulated}};
  return choices;
}

const std::string& name_of(SequenceLayout layout) {
  return name_in(sequence_layouts(), layout);
}
const std::string& name_of(GtFormat format) {
  return name_in(gt_formats(), format);
}
const std::string& name_of(OdomFormat format) {
  return name_in(odom_formats(), format);
}
const std::string& name_of(RadarSource source) {
  return name_in(radar_sources(), source);
}

}  // namespace rall::datasets
