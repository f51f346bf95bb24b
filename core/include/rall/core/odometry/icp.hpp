#pragma once
// 2-D ICP: source points moved onto a fixed target cloud by Gauss-Newton over (x, y, theta),
// nearest neighbours from a k-d tree (nanoflann) over the target, point-to-line residuals where
// the target is locally linear (point-to-point elsewhere), a robust kernel, and a covariance of
// the result.
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "rall/core/pose2.hpp"

namespace rall::core {

enum class IcpMetric { kPointToPoint, kPointToLine };
enum class RobustKernel { kNone, kHuber, kCauchy };

struct IcpParams {
  IcpMetric metric = IcpMetric::kPointToLine;
  RobustKernel kernel = RobustKernel::kHuber;
  // One stage per entry, coarse to fine: pairs farther apart than this are not matched.
  std::vector<double> max_correspondence_m = {2.0, 1.0, 0.5};
  // The kernel's c in each stage, as a fraction of its max_correspondence_m: residuals beyond
  // c are down-weighted (a fixed small c would ignore the far pairs that pull in a coarse stage).
  double kernel_scale_ratio = 0.5;
  int max_iterations_per_stage = 12;
  // A stage ends when an update moves the estimate less than both of these.
  double converge_translation_m = 1e-3;
  double converge_rotation_rad = 1e-4;
  // Target normals: principal axes of a target point's nearest neighbours within the radius.
  int normal_neighbours = 6;
  double normal_radius_m = 2.0;
  // A neighbourhood is a line when its smaller eigenvalue is below this fraction of the larger;
  // other target points keep point-to-point residuals.
  double max_line_eigen_ratio = 0.15;
  // Point-to-line pairs seen at a grazing angle (|cos| of the angle between the source ray and
  // the target normal below this) are dropped, for surfaces whose returns the beam width may
  // smear along them. Off: it made no difference on the RobotCar sample.
  double min_incidence_cos = 0.0;
  int min_correspondences = 30;
  // covariance = covariance_scale * sigma^2 H^-1 + diag(floor_xy^2, floor_xy^2, floor_theta^2),
  // H the Gauss-Newton Hessian at convergence and sigma^2 the weighted residual variance.
  // H^-1 alone treats every pair as independent and comes out ~10x too confident in standard
  // deviation on the real RobotCar sample; the scale and the floor bring it to the errors seen
  // there, while the Hessian still widens the degenerate directions (a corridor's length).
  double covariance_scale = 25.0;
  double covariance_floor_xy_m = 0.03;
  double covariance_floor_theta_rad = 0.00087;  // 0.05 deg
};

// Throws std::invalid_argument naming the field.
void validate(const IcpParams& params);

// The target cloud with its k-d tree and normals, built once and matched against many times.
class IcpTarget {
 public:
  explicit IcpTarget(std::vector<Eigen::Vector2d> points, const IcpParams& params = {});
  ~IcpTarget();
  IcpTarget(IcpTarget&&) noexcept;
  IcpTarget& operator=(IcpTarget&&) noexcept;

  const std::vector<Eigen::Vector2d>& points() const;
  // Unit normal per point, or (0, 0) where the neighbourhood is not a line.
  const std::vector<Eigen::Vector2d>& normals() const;
  // Index and squared distance of the nearest target point; false when the target is empty.
  bool nearest(const Eigen::Vector2d& query, int& index, double& distance_sq) const;

 private:
  struct Tree;  // owns the points, so that the tree's view of them survives a move
  std::unique_ptr<Tree> tree_;
  std::vector<Eigen::Vector2d> normals_;
};

struct IcpResult {
  Pose2 transform;  // target_from_source: a source point p lies at transform ⊕ p in the target
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // over (x, y, theta)
  bool converged = false;       // the last stage met the convergence test
  int iterations = 0;           // over all stages
  int correspondences = 0;      // pairs within the last stage's distance
  int inliers = 0;              // of those, residuals within the last stage's kernel c
  double residual_rms_m = 0.0;  // of the inliers' residuals
  bool degenerate = false;      // fewer than min_correspondences pairs, or a singular Hessian
};

IcpResult align(const IcpTarget& target, const std::vector<Eigen::Vector2d>& source,
                const Pose2& initial, const IcpParams& params = {});

}  // namespace rall::core
