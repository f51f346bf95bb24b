#pragma once
// Aligning an estimate to ground truth before absolute errors are taken.
//   none   the paper's convention: both already live in the map frame
//   first  the estimate moved rigidly so its first pose equals GT's first pose
//   se2    least-squares rotation about z and planar translation (Umeyama on x, y)
//   se3    least-squares rigid motion (Umeyama on x, y, z)
//   sim3   least-squares similarity (Umeyama with scale)
#include <string>

#include "rall/base/named_choices.hpp"
#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

enum class Alignment { kNone, kFirst, kSe2, kSe3, kSim3 };

const base::NamedChoices<Alignment>& alignments();   // every value with its name
Alignment parse_alignment(const std::string& name);  // throws std::invalid_argument
std::string alignment_name(Alignment alignment);

struct AlignmentResult {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  double scale = 1.0;
};

// The transform with gt ~ scale * R * est + t, fitted on the first n poses (all of them when n
// is 0). Needs at least one pose for first, two for se2/se3 and sim3.
AlignmentResult fit_alignment(const Trajectory& gt, const Trajectory& est, Alignment alignment,
                              std::size_t n = 0);

// est with the alignment applied: positions scaled, rotated and shifted; orientations rotated.
Trajectory apply_alignment(const Trajectory& est, const AlignmentResult& alignment);

}  // namespace rall::metrics
