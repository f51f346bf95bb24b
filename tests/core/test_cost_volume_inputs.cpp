// The offset grid's construction, and the cost volume's refusal of malformed inputs on both
// paths (fast and reference).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// ---------------------------------------------------------------------------- the grid

TEST(CostVolumeGrid, SymmetricStepsWithExactEnds) {
  const OffsetGrid one = make_offset_grid(4.0, 0.1, 1);
  EXPECT_EQ(one.dx_m, std::vector<double>{0.0});
  EXPECT_EQ(one.size(), 1);
  const OffsetGrid g = make_offset_grid(6.0, 6 * kDeg, 7);
  EXPECT_EQ(g.size(), 343);
  EXPECT_EQ(g.dx_m, (std::vector<double>{-6, -4, -2, 0, 2, 4, 6}));
  EXPECT_EQ(g.dy_m, g.dx_m);
  EXPECT_DOUBLE_EQ(g.dtheta_rad.front(), -6 * kDeg);
  EXPECT_EQ(g.dtheta_rad[3], 0.0);
  EXPECT_DOUBLE_EQ(g.dtheta_rad.back(), 6 * kDeg);
  EXPECT_THROW(make_offset_grid(1.0, 0.1, 0), std::invalid_argument);
  EXPECT_THROW(make_offset_grid(-1.0, 0.1, 3), std::invalid_argument);
}

// ---------------------------------------------------------------------- bad input

TEST(CostVolume, RejectsBadInput) {
  const OffsetGrid grid = make_offset_grid(1.0, 0.01, 3);
  const torch::Tensor ok = torch::zeros({1, 1, 8, 8});
  const auto expect_throw = [&](const torch::Tensor& scan, const torch::Tensor& map,
                                const std::string& needle, const OffsetGrid& g, double res) {
    for (bool fast : {false, true}) {
      try {
        difference(scan, map, g, res, Sampling::kNearest, fast);
        ADD_FAILURE() << "no throw for " << needle;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      }
    }
  };
  expect_throw(torch::zeros({1, 8, 8}), ok, "scan_feat must have shape (N, 1, H, W)", grid, 1);
  expect_throw(ok, torch::zeros({1, 2, 8, 8}), "map_feat must have shape (N, 1, H, W)", grid, 1);
  expect_throw(ok, torch::zeros({1, 1, 8, 9}), "map_feat must have scan_feat's shape", grid, 1);
  expect_throw(ok, torch::zeros({2, 1, 8, 8}), "map_feat must have scan_feat's shape", grid, 1);
  expect_throw(ok.to(torch::kInt32), ok, "scan_feat must be float32", grid, 1);
  expect_throw(ok, ok.to(torch::kFloat16), "map_feat must be float32", grid, 1);
  expect_throw(ok, ok.to(torch::kFloat64), "dtypes differ", grid, 1);
  expect_throw(ok, torch::Tensor(), "map_feat is undefined", grid, 1);
  expect_throw(ok, ok, "grid is empty", OffsetGrid{}, 1);
  expect_throw(ok, ok, "res_m", grid, 0.0);
}

}  // namespace
}  // namespace rall::core::nn
