#pragma once
// The sequences of the official RaLL release (folder `rall-official`): which GT, odometry and
// map file each paper sequence uses, and how the paper pools them.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rall::datasets {

struct ReleaseMap {
  std::string image;                      // file name under maps/
  std::array<double, 4> convention_abcd;  // the release's [a, b, c, d]
};

struct ReleaseSequence {
  std::string name;       // the paper's name, e.g. "Oxford-02"
  std::string group;      // "RobotCar" or "MulRan"
  std::string gt;         // relative to the release root
  std::string odom;       // relative steps dx dy dtheta
  std::string odom_pose;  // the release's dead-reckoning trajectory
  ReleaseMap map;
  bool training_only;  // Oxford-01: mapping and training, never a test
};

const std::vector<ReleaseSequence>& release_sequences();
std::vector<ReleaseSequence> release_test_sequences();  // the 13 the paper's tables report
std::optional<ReleaseSequence> find_release_sequence(const std::string& name);

// Fails with a message naming every missing file when `root` is not a complete release folder.
void check_release_folder(const std::filesystem::path& root,
                          const std::vector<ReleaseSequence>& sequences);

}  // namespace rall::datasets
