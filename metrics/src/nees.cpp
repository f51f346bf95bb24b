#include "rall/metrics/nees.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <stdexcept>
#include <string>

#include "rall/metrics/stats.hpp"

namespace rall::metrics {

std::vector<double> nees_values(const Trajectory& gt, const Trajectory& est,
                                const std::vector<Cov3>& covariances) {
  const std::size_t n = std::min(common_length(gt, est), covariances.size());
  std::vector<double> values;
  values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d e(est.poses[i].translation().x() - gt.poses[i].translation().x(),
                            est.poses[i].translation().y() - gt.poses[i].translation().y(),
                            wrap_angle(yaw_of(est.poses[i]) - yaw_of(gt.poses[i])));
    const Eigen::LDLT<Cov3> ldlt(covariances[i]);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive() || ldlt.vectorD().minCoeff() <= 0.0) {
      throw std::invalid_argument("covariance of frame " + std::to_string(i) +
                                  " is not positive definite");
    }
    values.push_back(e.dot(ldlt.solve(e)));
  }
  return values;
}

NeesResult compute_nees(const Trajectory& gt, const Trajectory& est,
                        const std::vector<Cov3>& covariances) {
  const std::vector<double> values = nees_values(gt, est, covariances);
  NeesResult r;
  r.frames = values.size();
  r.mean = mean_of(values);
  r.median = median_of(values);
  const auto inside = std::count_if(values.begin(), values.end(),
                                    [](double v) { return v <= kChi2Dof3Quantile95; });
  r.frac_in_chi2_95 =
      values.empty() ? 0.0 : static_cast<double>(inside) / static_cast<double>(values.size());
  return r;
}

}  // namespace rall::metrics
