#pragma once
// A trajectory as the metrics see it: absolute SE(3) poses (world from body),
// optional timestamps and optional per-pose planar covariances over (x, y, theta).
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

namespace rall::metrics {

using Pose3 = Eigen::Isometry3d;
using Cov3 = Eigen::Matrix3d;  // over (x [m], y [m], theta [rad])

struct Trajectory {
  std::vector<Pose3, Eigen::aligned_allocator<Pose3>> poses;
  std::vector<double> stamps_s;  // empty, or one per pose

  std::size_t size() const { return poses.size(); }
  bool empty() const { return poses.empty(); }
};

// Planar helpers shared by every metric.
Pose3 pose_from_xytheta(double x, double y, double theta_rad);
double yaw_of(const Pose3& pose);                 // rotation about z, in (-pi, pi]
double wrap_angle(double rad);                    // to (-pi, pi]
double rotation_angle(const Eigen::Matrix3d& r);  // geodesic angle, [0, pi]

// inv(inv(A_i) A_j) * inv(B_i) B_j with general 4x4 inverses, as NumPy-based tools compute it.
// Poses read from text are rounded and not exactly orthonormal; for small angles the trace-based
// angle amplifies the difference between a transpose and a true inverse, so fidelity needs this.
Eigen::Matrix4d relative_motion_error(const Pose3& a_i, const Pose3& a_j, const Pose3& b_i,
                                      const Pose3& b_j);

// Cumulative path length along the translations, starting at 0 (one entry per pose).
std::vector<double> path_distances(const Trajectory& trajectory);

// The first min(a, b) poses of both, the common prefix used when lengths differ.
std::size_t common_length(const Trajectory& a, const Trajectory& b);

}  // namespace rall::metrics
