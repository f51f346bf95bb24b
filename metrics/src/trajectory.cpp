#include "rall/metrics/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace rall::metrics {

Pose3 pose_from_xytheta(double x, double y, double theta_rad) {
  Pose3 pose = Pose3::Identity();
  pose.linear() = Eigen::AngleAxisd(theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(x, y, 0.0);
  return pose;
}

double yaw_of(const Pose3& pose) {
  return std::atan2(pose.linear()(1, 0), pose.linear()(0, 0));
}

double wrap_angle(double rad) {
  double wrapped = std::remainder(rad, 2.0 * M_PI);  // in [-pi, pi]
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

double rotation_angle(const Eigen::Matrix3d& r) {
  const double c = 0.5 * (r.trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

Eigen::Matrix4d relative_motion_error(const Pose3& a_i, const Pose3& a_j, const Pose3& b_i,
                                      const Pose3& b_j) {
  const Eigen::Matrix4d rel_a = a_i.matrix().inverse() * a_j.matrix();
  const Eigen::Matrix4d rel_b = b_i.matrix().inverse() * b_j.matrix();
  return rel_a.inverse() * rel_b;
}

std::vector<double> path_distances(const Trajectory& trajectory) {
  std::vector<double> dist;
  dist.reserve(trajectory.size());
  if (trajectory.empty()) return dist;
  dist.push_back(0.0);
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    const Eigen::Vector3d d =
        trajectory.poses[i - 1].translation() - trajectory.poses[i].translation();
    dist.push_back(dist.back() + std::sqrt(d.x() * d.x() + d.y() * d.y() + d.z() * d.z()));
  }
  return dist;
}

std::size_t common_length(const Trajectory& a, const Trajectory& b) {
  return std::min(a.size(), b.size());
}

}  // namespace rall::metrics
