// The differentiable Kalman filter: prediction against Pose2 composition and a numerical
// Jacobian, the update's weighting, angle wrapping, covariance kept SPD, and gradients that reach
// both the offset and its covariance through L3.
#include <gtest/gtest.h>

#include <cmath>

#include "rall/core/filter/kalman_filter.hpp"
#include "rall/core/pose2.hpp"

namespace {

using namespace rall::core;

torch::Tensor row(double x, double y, double t) {
  return torch::tensor({x, y, t}, torch::kFloat64).unsqueeze(0);
}

KalmanState state(double x, double y, double t, double var) {
  return {row(x, y, t), torch::eye(3, torch::kFloat64).unsqueeze(0) * var};
}

TEST(KalmanFilter, PredictionComposesLikePose2AndPropagatesWithTheJacobian) {
  const Pose2 a{3.0, -2.0, 2.9}, u{1.5, 0.4, 0.5};
  const KalmanState s{row(a.x, a.y, a.theta),
                      torch::diag(torch::tensor({0.1, 0.2, 0.05}, torch::kFloat64)).unsqueeze(0)};
  const auto p = kf_predict(s, row(u.x, u.y, u.theta), torch::zeros({3, 3}, torch::kFloat64));
  const Pose2 expected = compose(a, u);
  EXPECT_NEAR(p.mean[0][0].item<double>(), expected.x, 1e-12);
  EXPECT_NEAR(p.mean[0][1].item<double>(), expected.y, 1e-12);
  EXPECT_NEAR(p.mean[0][2].item<double>(), expected.theta, 1e-12);  // wrapped past pi
  // Σ̄ = F Σ Fᵀ with F from central differences of compose().
  Eigen::Matrix3d f = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    Pose2 hi = a, lo = a;
    (k == 0 ? hi.x : k == 1 ? hi.y : hi.theta) += 1e-6;
    (k == 0 ? lo.x : k == 1 ? lo.y : lo.theta) -= 1e-6;
    const Pose2 ph = compose(hi, u), pl = compose(lo, u);
    f.col(k) << (ph.x - pl.x) / 2e-6, (ph.y - pl.y) / 2e-6, wrap_angle(ph.theta - pl.theta) / 2e-6;
  }
  const Eigen::Matrix3d sigma = Eigen::Vector3d(0.1, 0.2, 0.05).asDiagonal();
  const Eigen::Matrix3d want = f * sigma * f.transpose();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p.covariance[0][r][c].item<double>(), want(r, c), 1e-7);
}

TEST(KalmanFilter, UpdateWeighsPredictionAndObservationByTheirCovariances) {
  const KalmanState predicted = state(10.0, 5.0, 0.3, 0.5);
  const auto offset = row(1.0, -2.0, 0.1);
  const Pose2 z = boxplus({10.0, 5.0, 0.3}, {1.0, -2.0, 0.1});
  const auto zt = boxplus(predicted.mean, offset);
  EXPECT_NEAR(zt[0][0].item<double>(), z.x, 1e-12);
  EXPECT_NEAR(zt[0][1].item<double>(), z.y, 1e-12);
  // Equal covariances: halfway, and the covariance halves.
  const auto equal =
      kf_update(predicted, offset, torch::eye(3, torch::kFloat64).unsqueeze(0) * 0.5);
  EXPECT_NEAR(equal.mean[0][0].item<double>(), 0.5 * (10.0 + z.x), 1e-9);
  EXPECT_NEAR(equal.mean[0][2].item<double>(), 0.5 * (0.3 + z.theta), 1e-9);
  EXPECT_NEAR(equal.covariance[0][1][1].item<double>(), 0.25, 1e-9);
  // A far more certain observation wins.
  const auto sure =
      kf_update(predicted, offset, torch::eye(3, torch::kFloat64).unsqueeze(0) * 1e-6);
  EXPECT_NEAR(sure.mean[0][1].item<double>(), z.y, 1e-4);
}

TEST(KalmanFilter, AnglesWrapAcrossPi) {
  const KalmanState predicted = state(0, 0, 3.1, 0.1);
  // z at -3.1 rad: 0.083 rad from 3.1 across pi, not 6.2 rad back through zero.
  const auto out = kf_update(predicted, row(0, 0, 2 * M_PI - 6.2),
                             torch::eye(3, torch::kFloat64).unsqueeze(0) * 0.1);
  EXPECT_GT(std::abs(out.mean[0][2].item<double>()), 3.1);
}

TEST(KalmanFilter, CovarianceStaysSymmetricPositiveDefiniteOverManySteps) {
  KalmanState s = state(0, 0, 0, 1.0);
  const auto q = diagonal_covariance(0.2, 0.02, torch::kFloat64);
  torch::manual_seed(3);
  for (int t = 0; t < 200; ++t) {
    s = kf_predict(s, row(2.0, 0.1, 0.05), q);
    const auto a = torch::randn({1, 3, 3}, torch::kFloat64) * 0.3;
    const auto r = torch::matmul(a, a.transpose(1, 2)) + torch::eye(3, torch::kFloat64) * 1e-4;
    s = kf_update(s, torch::randn({1, 3}, torch::kFloat64) * 0.1, r);
    ASSERT_LT((s.covariance - s.covariance.transpose(1, 2)).abs().max().item<double>(), 1e-12) << t;
    ASSERT_GT(torch::linalg_eigvalsh(s.covariance).min().item<double>(), 0.0) << t;
  }
}

TEST(KalmanFilter, L3GradientsReachTheOffsetAndItsCovariance) {
  auto offset = row(0.5, -0.3, 0.02).requires_grad_(true);
  auto log_var = torch::full({1, 3}, std::log(0.3), torch::kFloat64).requires_grad_(true);
  auto run = [&](const torch::Tensor& off, const torch::Tensor& lv) {
    KalmanState s = state(1, 2, 0.1, 0.5);
    std::vector<torch::Tensor> means, covs;
    for (int t = 0; t < 3; ++t) {
      s = kf_predict(s, row(1.0, 0.0, 0.01), diagonal_covariance(0.5, 0.05, torch::kFloat64));
      s = kf_update(s, off, torch::diag_embed(torch::exp(lv)));
      means.push_back(s.mean);
      covs.push_back(s.covariance);
    }
    const auto truth =
        torch::stack({row(2.2, 2.0, 0.12), row(3.2, 2.1, 0.13), row(4.2, 2.2, 0.14)});
    return l3_loss(torch::stack(means), torch::stack(covs), truth, 10.0);
  };
  const auto loss = run(offset, log_var);
  loss.backward();
  ASSERT_TRUE(offset.grad().defined());
  ASSERT_TRUE(log_var.grad().defined());
  EXPECT_GT(offset.grad().abs().sum().item<double>(), 0.0);
  EXPECT_GT(log_var.grad().abs().sum().item<double>(), 0.0);
  // Against central differences.
  torch::NoGradGuard no_grad;
  for (int k = 0; k < 3; ++k) {
    auto hi = offset.detach().clone(), lo = offset.detach().clone();
    hi[0][k] += 1e-6;
    lo[0][k] -= 1e-6;
    const double numeric =
        (run(hi, log_var.detach()) - run(lo, log_var.detach())).item<double>() / 2e-6;
    EXPECT_NEAR(offset.grad()[0][k].item<double>(), numeric,
                1e-5 * std::max(1.0, std::abs(numeric)));
    auto vh = log_var.detach().clone(), vl = log_var.detach().clone();
    vh[0][k] += 1e-6;
    vl[0][k] -= 1e-6;
    const double numeric_v =
        (run(offset.detach(), vh) - run(offset.detach(), vl)).item<double>() / 2e-6;
    EXPECT_NEAR(log_var.grad()[0][k].item<double>(), numeric_v,
                1e-5 * std::max(1.0, std::abs(numeric_v)));
  }
}

TEST(KalmanFilter, ShapeErrorsNameTheTensor) {
  const KalmanState s = state(0, 0, 0, 1);
  try {
    kf_predict(s, torch::zeros({1, 2}, torch::kFloat64), torch::eye(3, torch::kFloat64));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("odometry"), std::string::npos);
  }
}

// One step, one sample: the error e against Σ = c * diag(e²), so e^T Σ^-1 e = 3 / c.
double l3_at_scale(double c, L3Form form) {
  const torch::Tensor e = torch::tensor({0.3, -0.2, 0.01}, torch::kFloat64);
  const torch::Tensor cov = torch::diag(c * e * e).reshape({1, 1, 3, 3});
  const torch::Tensor truth = torch::zeros({1, 1, 3}, torch::kFloat64);
  return l3_loss(e.reshape({1, 1, 3}), cov, truth, 10.0, form).item<double>();
}

TEST(L3Loss, NllFormIsMahalanobisPlusLogDetAndBestWhereTheCovarianceFitsTheError) {
  const double log_det = std::log(0.09 * 0.04 * 1e-4);
  EXPECT_NEAR(l3_at_scale(1.0, L3Form::kNll), 3.0 + log_det, 1e-9);
  EXPECT_NEAR(l3_at_scale(2.0, L3Form::kDet), 1.5 + 10.0 * 8.0 * 0.09 * 0.04 * 1e-4, 1e-9);
  EXPECT_LT(l3_at_scale(1.0, L3Form::kNll), l3_at_scale(0.8, L3Form::kNll));
  EXPECT_LT(l3_at_scale(1.0, L3Form::kNll), l3_at_scale(1.25, L3Form::kNll));
  // The paper's form with beta = 10 still falls as the covariance grows past the error.
  EXPECT_LT(l3_at_scale(4.0, L3Form::kDet), l3_at_scale(1.0, L3Form::kDet));
  EXPECT_THROW(l3_form_from_name("logdet"), std::invalid_argument);
  EXPECT_EQ(l3_form_from_name("nll"), L3Form::kNll);
}

}  // namespace
