#include "rall/metrics/alignment.hpp"

#include <Eigen/Geometry>
#include <stdexcept>

namespace rall::metrics {

const base::NamedChoices<Alignment>& alignments() {
  static const base::NamedChoices<Alignment> choices = {{"none", Alignment::kNone},
                                                        {"first", Alignment::kFirst},
                                                        {"se2", Alignment::kSe2},
                                                        {"se3", Alignment::kSe3},
                                                        {"sim3", Alignment::kSim3}};
  return choices;
}

Alignment parse_alignment(const std::string& name) {
  if (const Alignment* alignment = base::value_in(alignments(), name)) return *alignment;
  throw std::invalid_argument("unknown alignment '" + name +
                              "' (expected none, first, se2, se3 or sim3)");
}

std::string alignment_name(Alignment alignment) {
  return base::name_in(alignments(), alignment);
}

namespace {

Eigen::Matrix3Xd positions(const Trajectory& t, std::size_t n) {
  Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i)
    p.col(static_cast<Eigen::Index>(i)) = t.poses[i].translation();
  return p;
}

}  // namespace

AlignmentResult fit_alignment(const Trajectory& gt, const Trajectory& est, Alignment alignment,
                              std::size_t n) {
  const std::size_t available = common_length(gt, est);
  if (n == 0 || n > available) n = available;
  AlignmentResult result;
  if (alignment == Alignment::kNone) return result;
  if (n == 0) throw std::invalid_argument("alignment needs at least one pose");

  if (alignment == Alignment::kFirst) {
    const Pose3 move = gt.poses[0] * est.poses[0].inverse();
    result.rotation = move.linear();
    result.translation = move.translation();
    return result;
  }
  if (n < 2)
    throw std::invalid_argument("alignment " + alignment_name(alignment) +
                                " needs at least two poses");

  const Eigen::Matrix3Xd src = positions(est, n);
  const Eigen::Matrix3Xd dst = positions(gt, n);
  if (alignment == Alignment::kSe2) {
    const Eigen::Matrix2Xd src2 = src.topRows<2>(), dst2 = dst.topRows<2>();
    const Eigen::Matrix3d t2 = Eigen::umeyama(src2, dst2, false);
    result.rotation.topLeftCorner<2, 2>() = t2.topLeftCorner<2, 2>();
    result.translation.head<2>() = t2.topRightCorner<2, 1>();
    return result;
  }
  const Eigen::Matrix4d t = Eigen::umeyama(src, dst, alignment == Alignment::kSim3);
  const Eigen::Matrix3d sr = t.topLeftCorner<3, 3>();
  result.scale = alignment == Alignment::kSim3 ? std::cbrt(sr.determinant()) : 1.0;
  result.rotation = sr / result.scale;
  result.translation = t.topRightCorner<3, 1>();
  return result;
}

Trajectory apply_alignment(const Trajectory& est, const AlignmentResult& alignment) {
  Trajectory out = est;
  for (Pose3& pose : out.poses) {
    const Eigen::Vector3d p =
        alignment.scale * (alignment.rotation * pose.translation()) + alignment.translation;
    pose.linear() = alignment.rotation * pose.linear();
    pose.translation() = p;
  }
  return out;
}

}  // namespace rall::metrics
