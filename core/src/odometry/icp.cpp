#include "rall/core/odometry/icp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <nanoflann.hpp>

namespace rall::core {

// nanoflann 1.4 reads the points through this adaptor interface.
struct IcpTarget::Tree {
  using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Tree>,
                                                    Tree, 2, uint32_t>;

  explicit Tree(std::vector<Eigen::Vector2d> p)
      : points(std::move(p)), index(2, *this, nanoflann::KDTreeSingleIndexAdaptorParams(8)) {}

  std::size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return points[i][int(dim)]; }
  template <class BoundingBox>
  bool kdtree_get_bbox(BoundingBox&) const {
    return false;
  }

  std::vector<Eigen::Vector2d> points;
  Index index;
};

namespace {

// Unit normal of the neighbourhood's principal line, or zero when it is not line-like.
Eigen::Vector2d line_normal(const std::vector<Eigen::Vector2d>& pts, const uint32_t* idx,
                            const double* dist_sq, std::size_t found, const IcpParams& p) {
  const double radius_sq = p.normal_radius_m * p.normal_radius_m;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  int n = 0;
  for (std::size_t k = 0; k < found; ++k) {
    if (dist_sq[k] > radius_sq) break;  // sorted nearest first
    mean += pts[idx[k]];
    ++n;
  }
  if (n < 3) return Eigen::Vector2d::Zero();
  mean /= n;
  double a = 0.0, b = 0.0, c = 0.0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector2d d = pts[idx[k]] - mean;
    a += d.x() * d.x();
    b += d.x() * d.y();
    c += d.y() * d.y();
  }
  const double half_trace = 0.5 * (a + c);
  const double root = std::hypot(0.5 * (a - c), b);
  const double major = half_trace + root, minor = half_trace - root;
  if (!(major > 0) || minor > p.max_line_eigen_ratio * major) return Eigen::Vector2d::Zero();
  const double phi = 0.5 * std::atan2(2.0 * b, a - c);  // direction of the major axis
  return {-std::sin(phi), std::cos(phi)};
}

double kernel_weight(RobustKernel kernel, double residual, double scale) {
  switch (kernel) {
    case RobustKernel::kNone:
      return 1.0;
    case RobustKernel::kHuber: {
      const double r = std::abs(residual);
      return r <= scale ? 1.0 : scale / r;
    }
    case RobustKernel::kCauchy: {
      const double u = residual / scale;
      return 1.0 / (1.0 + u * u);
    }
  }
  return 1.0;
}

// The normal equations at one estimate, over the pairs within max_distance.
struct Linearization {
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  double weighted_sq = 0.0;  // sum of w r^2
  int residuals = 0;         // scalar residuals
  int pairs = 0;
  int inliers = 0;
  double inlier_sq = 0.0;
};

Linearization linearize(const IcpTarget& target, const std::vector<Eigen::Vector2d>& source,
                        const Pose2& t, double max_distance, const IcpParams& p) {
  Linearization lin;
  const double scale = p.kernel_scale_ratio * max_distance;
  const double c = std::cos(t.theta), s = std::sin(t.theta);
  const double max_sq = max_distance * max_distance;
  const bool lines = p.metric == IcpMetric::kPointToLine;
  const auto& tp = target.points();
  const auto& tn = target.normals();
  for (const Eigen::Vector2d& src : source) {
    const Eigen::Vector2d rp(c * src.x() - s * src.y(), s * src.x() + c * src.y());
    const Eigen::Vector2d q(rp.x() + t.x, rp.y() + t.y);
    int k = 0;
    double d_sq = 0.0;
    if (!target.nearest(q, k, d_sq) || d_sq > max_sq) continue;
    ++lin.pairs;
    const Eigen::Vector2d e = q - tp[k];
    const Eigen::Vector2d& n = tn[k];
    if (lines && (n.x() != 0.0 || n.y() != 0.0)) {
      if (std::abs(n.dot(rp)) < p.min_incidence_cos * rp.norm()) {
        --lin.pairs;
        continue;
      }
      const double r = n.dot(e);
      const Eigen::Vector3d j(n.x(), n.y(), n.x() * -rp.y() + n.y() * rp.x());
      const double w = kernel_weight(p.kernel, r, scale);
      lin.hessian.noalias() += w * j * j.transpose();
      lin.gradient.noalias() += w * r * j;
      lin.weighted_sq += w * r * r;
      lin.residuals += 1;
      if (std::abs(r) <= scale) {
        ++lin.inliers;
        lin.inlier_sq += r * r;
      }
    } else {
      const double r = e.norm();
      const double w = kernel_weight(p.kernel, r, scale);
      const Eigen::Vector3d jx(1.0, 0.0, -rp.y()), jy(0.0, 1.0, rp.x());
      lin.hessian.noalias() += w * (jx * jx.transpose() + jy * jy.transpose());
      lin.gradient.noalias() += w * (e.x() * jx + e.y() * jy);
      lin.weighted_sq += w * d_sq;
      lin.residuals += 2;
      if (r <= scale) {
        ++lin.inliers;
        lin.inlier_sq += d_sq;
      }
    }
  }
  return lin;
}

}  // namespace

void validate(const IcpParams& p) {
  auto fail = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("ICP parameter '" + key + "': " + what);
  };
  if (!(p.kernel_scale_ratio > 0)) fail("kernel_scale_ratio", "must be > 0");
  if (p.max_correspondence_m.empty()) fail("max_correspondence_m", "needs at least one stage");
  for (double d : p.max_correspondence_m)
    if (!(d > 0)) fail("max_correspondence_m", "every stage must be > 0");
  if (p.max_iterations_per_stage < 1) fail("max_iterations_per_stage", "must be >= 1");
  if (!(p.converge_translation_m >= 0)) fail("converge_translation_m", "must be >= 0");
  if (!(p.converge_rotation_rad >= 0)) fail("converge_rotation_deg", "must be >= 0");
  if (p.normal_neighbours < 3) fail("normal_neighbours", "must be >= 3");
  if (!(p.normal_radius_m > 0)) fail("normal_radius_m", "must be > 0");
  if (!(p.max_line_eigen_ratio >= 0 && p.max_line_eigen_ratio <= 1))
    fail("max_line_eigen_ratio", "must be in [0, 1]");
  if (!(p.min_incidence_cos >= 0 && p.min_incidence_cos < 1))
    fail("min_incidence_cos", "must be in [0, 1)");
  if (p.min_correspondences < 3) fail("min_correspondences", "must be >= 3");
  if (!(p.covariance_scale > 0)) fail("covariance_scale", "must be > 0");
  if (!(p.covariance_floor_xy_m >= 0)) fail("covariance_floor_xy_m", "must be >= 0");
  if (!(p.covariance_floor_theta_rad >= 0)) fail("covariance_floor_theta_deg", "must be >= 0");
}

IcpTarget::IcpTarget(std::vector<Eigen::Vector2d> points, const IcpParams& p)
    : tree_(std::make_unique<Tree>(std::move(points))) {
  const auto& pts = tree_->points;
  normals_.assign(pts.size(), Eigen::Vector2d::Zero());
  if (p.metric != IcpMetric::kPointToLine) return;
  const std::size_t k = std::size_t(p.normal_neighbours);
  std::vector<uint32_t> idx(k);
  std::vector<double> dist_sq(k);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::size_t found = tree_->index.knnSearch(pts[i].data(), k, idx.data(), dist_sq.data());
    normals_[i] = line_normal(pts, idx.data(), dist_sq.data(), found, p);
  }
}

IcpTarget::~IcpTarget() = default;
IcpTarget::IcpTarget(IcpTarget&&) noexcept = default;
IcpTarget& IcpTarget::operator=(IcpTarget&&) noexcept = default;

const std::vector<Eigen::Vector2d>& IcpTarget::points() const {
  return tree_->points;
}
const std::vector<Eigen::Vector2d>& IcpTarget::normals() const {
  return normals_;
}

bool IcpTarget::nearest(const Eigen::Vector2d& query, int& index, double& distance_sq) const {
  if (tree_->points.empty()) return false;
  uint32_t i = 0;
  nanoflann::KNNResultSet<double, uint32_t> result(1);
  result.init(&i, &distance_sq);
  tree_->index.findNeighbors(result, query.data(), nanoflann::SearchParams());
  index = int(i);
  return result.size() == 1;
}

IcpResult align(const IcpTarget& target, const std::vector<Eigen::Vector2d>& source,
                const Pose2& initial, const IcpParams& p) {
  IcpResult result;
  Pose2 t = initial;
  Linearization lin;
  for (double max_distance : p.max_correspondence_m) {
    result.converged = false;
    for (int it = 0; it < p.max_iterations_per_stage; ++it) {
      lin = linearize(target, source, t, max_distance, p);
      ++result.iterations;
      if (lin.pairs < p.min_correspondences) {
        result.degenerate = true;
        break;
      }
      const Eigen::LDLT<Eigen::Matrix3d> ldlt(lin.hessian);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
          ldlt.vectorD().minCoeff() <= 1e-9 * ldlt.vectorD().maxCoeff()) {
        result.degenerate = true;
        break;
      }
      const Eigen::Vector3d delta = -ldlt.solve(lin.gradient);
      t = {t.x + delta.x(), t.y + delta.y(), wrap_angle(t.theta + delta.z())};
      if (delta.head<2>().norm() < p.converge_translation_m &&
          std::abs(delta.z()) < p.converge_rotation_rad) {
        result.converged = true;
        break;
      }
    }
    if (result.degenerate) break;
  }
  result.transform = t;
  result.correspondences = lin.pairs;
  result.inliers = lin.inliers;
  result.residual_rms_m = lin.inliers > 0 ? std::sqrt(lin.inlier_sq / lin.inliers) : 0.0;

  Eigen::Matrix3d floor = Eigen::Matrix3d::Zero();
  floor.diagonal() << p.covariance_floor_xy_m * p.covariance_floor_xy_m,
      p.covariance_floor_xy_m * p.covariance_floor_xy_m,
      p.covariance_floor_theta_rad * p.covariance_floor_theta_rad;
  if (result.degenerate || lin.residuals <= 3) {
    result.covariance = Eigen::Matrix3d::Identity() * 1e6 + floor;  // no information
    return result;
  }
  const double sigma_sq = lin.weighted_sq / double(lin.residuals - 3);
  result.covariance = p.covariance_scale * sigma_sq * lin.hessian.inverse() + floor;
  return result;
}

}  // namespace rall::core
