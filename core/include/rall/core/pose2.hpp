#pragma once
// Planar poses (x [m], y [m], theta [rad]) and the two ways they combine:
// ordinary SE(2) composition and the RaLL paper's offset operator (Eq. 1).
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace rall::core {

// World from body: the body origin at (x, y), body +x rotated theta CCW from world +x.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// Wraps to (-pi, pi]; both pi and -pi map to pi.
double wrap_angle(double rad);

bool is_finite(const Pose2& p);

// a ⊕ b: b expressed in a's frame, rotated by a.theta. Result theta is wrapped.
Pose2 compose(const Pose2& a, const Pose2& b);
// The pose i with compose(a, i) == identity.
Pose2 inverse(const Pose2& a);
// b expressed in a's frame: compose(a, between(a, b)) == b.
Pose2 between(const Pose2& a, const Pose2& b);

// The paper's Eq. 1, x ⊞ d: the translation of d is rotated by theta + d.theta (not by
// theta as in compose), i.e. d's translation is expressed in the candidate's own frame.
Pose2 boxplus(const Pose2& x, const Pose2& d);
// The offset d with boxplus(x, d) == z (d.theta wrapped to (-pi, pi]).
Pose2 boxminus(const Pose2& z, const Pose2& x);

// Embedding in 3D: z = 0, rotation about +z. from_isometry3d reads the yaw only.
Eigen::Isometry3d to_isometry3d(const Pose2& p);
Pose2 from_isometry3d(const Eigen::Isometry3d& t);

// Homogeneous SE(2): [R t; 0 0 1].
Eigen::Matrix3d to_matrix3d(const Pose2& p);
Pose2 from_matrix3d(const Eigen::Matrix3d& m);

inline Pose2 operator*(const Pose2& a, const Pose2& b) {
  return compose(a, b);
}

}  // namespace rall::core
