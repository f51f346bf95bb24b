// Three real radar-odometry trajectory pairs with every figure a third-party KITTI tool printed
// for them (result.txt). Our metrics must reproduce each to the printed precision.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "rall/metrics/ate.hpp"
#include "rall/metrics/kitti_drift.hpp"
#include "rall/metrics/rpe.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "shared_data.hpp"

using namespace rall::metrics;

namespace {

std::map<std::string, double> read_result(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::map<std::string, double> values;
  std::string line;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    if (comma == std::string::npos) continue;
    values[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  return values;
}

// The printed value has three decimals: ours must round to it.
void expect_printed(double ours, double printed, const std::string& what) {
  EXPECT_LE(std::abs(ours - printed), 0.0005 + 1e-9)
      << what << ": ours " << ours << ", printed " << printed;
}

class CfearFixture : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(CfearFixture, ReproducesEveryPrintedFigure) {
  RALL_REQUIRE_SHARED_DATA(dir, "cfear-eval-sample/" + GetParam());
  const Trajectory gt = read_trajectory(dir / "gt.txt", TrajectoryFormat::kKitti);
  const Trajectory est = read_trajectory(dir / "est.txt", TrajectoryFormat::kKitti);
  const auto printed = read_result(dir / "result.txt");
  ASSERT_EQ(gt.size(), est.size());

  const KittiResult kitti = compute_kitti_drift(gt, est, kitti_default_lengths(), 10);
  expect_printed(kitti.trans_pct, printed.at("Trans.err.(%)"), "KITTI translation %");
  expect_printed(kitti.rot_deg_per_100m, printed.at("Rot.err.(deg/100m)"), "KITTI deg/100m");

  const AteResult ate = compute_ate(gt, est, Alignment::kFirst);
  expect_printed(ate.trans_rmse_m, printed.at("ATE(m)"), "ATE first-pose aligned");

  const RpeResult rpe = compute_rpe(gt, est);
  expect_printed(rpe.trans_mean_m, printed.at("RPE(m)"), "RPE mean m");
  expect_printed(rpe.trans_std_m, printed.at("RPE-dev(m)"), "RPE std m");
  expect_printed(rpe.rot_mean_deg, printed.at("RPE(deg)"), "RPE mean deg");
  expect_printed(rpe.rot_std_deg, printed.at("RPE-dev(deg)"), "RPE std deg");
  expect_printed(rpe.trans_rmse_m, printed.at("RMSE (m)"), "RPE RMSE m");
}

INSTANTIATE_TEST_SUITE_P(Cfear, CfearFixture,
                         ::testing::Values("oxford-job2", "mulran-job1", "mulran-job4"),
                         [](const auto& info) {
                           std::string name = info.param;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });
