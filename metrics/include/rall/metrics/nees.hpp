#pragma once
// Normalised estimation error squared for planar estimates with a covariance per pose:
// e = (x_est - x_gt, y_est - y_gt, wrap(theta_est - theta_gt)) in the world frame,
// NEES = e^T Sigma^-1 e. A consistent filter has mean NEES ~ 3 and about 95 % of frames inside
// the chi-square(3) 95 % bound (7.8147).
#include <cstddef>
#include <vector>

#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

constexpr double kChi2Dof3Quantile95 = 7.814727903251178;

struct NeesResult {
  std::size_t frames = 0;
  double mean = 0;
  double median = 0;
  double frac_in_chi2_95 = 0;
};

std::vector<double> nees_values(const Trajectory& gt, const Trajectory& est,
                                const std::vector<Cov3>& covariances);
NeesResult compute_nees(const Trajectory& gt, const Trajectory& est,
                        const std::vector<Cov3>& covariances);

}  // namespace rall::metrics
