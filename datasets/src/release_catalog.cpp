#include "rall/datasets/release_catalog.hpp"

#include <stdexcept>

namespace rall::datasets {

namespace {

const ReleaseMap kOxford{"oxford_laser_map.png", {-800, 1200, -500, 1500}};
const ReleaseMap kDcc{"laser_map_dcc.png", {-200, 600, -200, 600}};
const ReleaseMap kKaist{"laser_map_kaist.png", {-200, 800, -500, 500}};
const ReleaseMap kRiverside{"laser_map_riverside.png", {-1100, 1100, -400, 1800}};

ReleaseSequence robotcar(const std::string& name, const std::string& seq, bool training) {
  return {name,
          "RobotCar",
          "gt_poses/RobotCar/pose_xy_" + seq + ".txt",
          "odom/RobotCar/seq" + seq + "_odom.txt",
          "odom/RobotCar/seq" + seq + "_odom_pose.txt",
          kOxford,
          training};
}

ReleaseSequence mulran(const std::string& name, const std::string& gt_stem,
                       const std::string& odom_stem, const ReleaseMap& map) {
  return {name,
          "MulRan",
          "gt_poses/MulRan/pose_" + gt_stem + ".txt",
          "odom/MulRan/" + odom_stem + "_odom.txt",
          "odom/MulRan/" + odom_stem + "_odom_pose.txt",
          map,
          false};
}

}  // namespace

const std::vector<ReleaseSequence>& release_sequences() {
  static const std::vector<ReleaseSequence> sequences = {
      robotcar("Oxford-01", "01", true),
      robotcar("Oxford-02", "02", false),
      robotcar("Oxford-03", "07", false),
      robotcar("Oxford-04", "08", false),
      robotcar("Oxford-05", "09", false),
      robotcar("Oxford-06", "10", false),
      mulran("DCC-01", "dcc_01", "DCC01", kDcc),
      mulran("DCC-02", "dcc_02", "DCC02", kDcc),
      mulran("DCC-03", "dcc_03", "DCC03", kDcc),
      mulran("KAIST-01", "kaist_01", "Kaist01", kKaist),
      mulran("KAIST-02", "kaist_02", "Kaist02", kKaist),
      mulran("KAIST-03", "kaist_03", "Kaist03", kKaist),
      mulran("Riverside-01", "riverside_01", "Riverside01", kRiverside),
      mulran("Riverside-02", "riverside_02", "Riverside02", kRiverside),
  };
  return sequences;
}

std::vector<ReleaseSequence> release_test_sequences() {
  std::vector<ReleaseSequence> tests;
  for (const ReleaseSequence& s : release_sequences())
    if (!s.training_only) tests.push_back(s);
  return tests;
}

std::optional<ReleaseSequence> find_release_sequence(const std::string& name) {
  for (const ReleaseSequence& s : release_sequences())
    if (s.name == name) return s;
  return std::nullopt;
}

void check_release_folder(const std::filesystem::path& root,
                          const std::vector<ReleaseSequence>& sequences) {
  std::string missing;
  for (const ReleaseSequence& s : sequences) {
    for (const std::string& rel : {s.gt, s.odom_pose}) {
      if (!std::filesystem::exists(root / rel)) missing += "\n  " + (root / rel).string();
    }
  }
  if (!missing.empty()) {
    throw std::runtime_error("release folder " + root.string() + " is incomplete; missing:" +
                             missing + "\n(expected the data/ folder of the public RaLL release)");
  }
}

}  // namespace rall::datasets
