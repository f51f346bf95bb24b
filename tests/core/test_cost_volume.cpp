#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/core/nn/cost_volume.hpp"

namespace rall::core::nn {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double max_abs_diff(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

torch::Tensor random_embedding(int64_t n, int64_t h, int64_t w, uint64_t seed,
                               torch::Dtype dtype = torch::kFloat32) {
  torch::manual_seed(seed);
  return torch::rand({n, 1, h, w}, torch::TensorOptions().dtype(dtype));
}

OffsetGrid single(double dx, double dy, double dtheta) {
  return {{dx}, {dy}, {dtheta}};
}

// The warped map embedding of the only candidate: E_r - D with E_r = 0.
torch::Tensor warp_only(const torch::Tensor& map, const OffsetGrid& grid, double res,
                        Sampling sampling, bool fast) {
  return -difference(torch::zeros_like(map), map, grid, res, sampling, fast);
}

const char* name(Sampling s) {
  return s == Sampling::kNearest ? "nearest" : "bilinear";
}

// ------------------------------------------------------------------ fast == reference

struct Case {
  int64_t height, width;
  double res;
  OffsetGrid grid;
};

std::vector<Case> comparison_cases() {
  return {
      {64, 64, 0.25, make_offset_grid(2.0, 2 * kDeg, 3)},
      {64, 64, 0.5, make_offset_grid(4.0, 4 * kDeg, 5)},
      {128, 128, 0.25, make_offset_grid(4.0, 4 * kDeg, 5)},
      {48, 80, 0.5, make_offset_grid(3.3, 5 * kDeg, 3)},  // non-square, sub-pixel
      // Large rotations exercise the bounds; whole-pixel translations take the shared
      // canvas, sub-pixel ones (±8.4 px) the per-candidate kernels.
      {64, 64, 0.25, make_offset_grid(2.0, 30 * kDeg, 5)},
      {64, 64, 0.25, make_offset_grid(2.1, 30 * kDeg, 5)},
  };
}

// Nearest sampling jumps by a whole pixel where a sample point crosses a pixel edge, and
// the two paths round their float coordinates differently (grid_sample's error alone is
// ~1e-5 px at W = 128). So a float comparison of nearest results tolerates a few pixels,
// each of which must lie within 1e-3 px of an edge; the double comparison below is exact.
int64_t mismatches_off_edges(const torch::Tensor& fast, const torch::Tensor& ref, const Case& c,
                             int64_t* total_mismatches) {
  const torch::Tensor bad = ((fast - ref).abs() > 1e-5).nonzero();
  *total_mismatches = bad.size(0);
  int64_t off_edge = 0;
  auto idx = bad.accessor<int64_t, 2>();
  for (int64_t i = 0; i < bad.size(0); ++i) {
    const auto t = candidate_theta(c.grid, idx[i][1], c.height, c.width, c.res);
    const double xo = (2.0 * idx[i][3] + 1) / c.width - 1,
                 yo = (2.0 * idx[i][2] + 1) / c.height - 1;
    const double col = (t[0] * xo + t[1] * yo + t[2] + 1) * c.width / 2;
    const double row = (t[3] * xo + t[4] * yo + t[5] + 1) * c.height / 2;
    const bool near_edge =
        std::abs(col - std::round(col)) < 1e-3 || std::abs(row - std::round(row)) < 1e-3;
    if (!near_edge) ++off_edge;
  }
  return off_edge;
}

TEST(CostVolume, FastMatchesReferenceFloat) {
  for (const Case& c : comparison_cases()) {
    const torch::Tensor scan = random_embedding(2, c.height, c.width, 1);
    const torch::Tensor map = random_embedding(2, c.height, c.width, 2);
    for (Sampling s : {Sampling::kNearest, Sampling::kBilinear}) {
      SCOPED_TRACE(std::string(name(s)) + " H=" + std::to_string(c.height) +
                   " n=" + std::to_string(c.grid.size()));
      const torch::Tensor ref = difference_reference(scan, map, c.grid, c.res, s);
      const torch::Tensor fast = difference_fast(scan, map, c.grid, c.res, s);
      ASSERT_EQ(fast.sizes(), ref.sizes());
      ASSERT_EQ(fast.sizes(), (std::vector<int64_t>{2, c.grid.size(), c.height, c.width}));
      if (s == Sampling::kBilinear) {
        // Float sample coordinates near W carry ~FLT_EPSILON * W px of rounding in either
        // path (each is ~1e-5 off the double result at W = 128), times a pixel-to-pixel
        // step of at most 1 for these [0, 1) embeddings.
        const double tol = 4 * std::numeric_limits<float>::epsilon() * std::max(c.height, c.width);
        EXPECT_LE(max_abs_diff(fast, ref), tol);
      } else {
        int64_t total = 0;
        EXPECT_EQ(mismatches_off_edges(fast, ref, c, &total), 0);
        EXPECT_LE(total, fast.numel() / 10000);
      }
    }
  }
}

TEST(CostVolume, FastMatchesReferenceDouble) {
  for (const Case& c : comparison_cases()) {
    const torch::Tensor scan = random_embedding(2, c.height, c.width, 3, torch::kFloat64);
    const torch::Tensor map = random_embedding(2, c.height, c.width, 4, torch::kFloat64);
    for (Sampling s : {Sampling::kNearest, Sampling::kBilinear}) {
      SCOPED_TRACE(std::string(name(s)) + " H=" + std::to_string(c.height));
      const torch::Tensor ref = difference_reference(scan, map, c.grid, c.res, s);
      const torch::Tensor fast = difference_fast(scan, map, c.grid, c.res, s);
      ASSERT_EQ(fast.scalar_type(), torch::kFloat64);
      EXPECT_LE(max_abs_diff(fast, ref), 1e-10);
    }
  }
}

// ------------------------------------------------------------------------- gradients

TEST(CostVolume, FastGradientsMatchReference) {
  const Case c{64, 64, 0.25, make_offset_grid(2.0, 2 * kDeg, 3)};
  const Case rotated{48, 80, 0.5, make_offset_grid(3.3, 30 * kDeg, 3)};
  for (const Case& cs : {c, rotated}) {
    // Double for nearest, so that no sample sits on a rounding edge in one path only.
    for (Sampling s : {Sampling::kNearest, Sampling::kBilinear}) {
      SCOPED_TRACE(std::string(name(s)) + " H=" + std::to_string(cs.height));
      const auto dtype = s == Sampling::kNearest ? torch::kFloat64 : torch::kFloat32;
      torch::Tensor grads[2][2];
      for (bool fast : {false, true}) {
        const torch::Tensor scan = random_embedding(2, cs.height, cs.width, 5, dtype);
        const torch::Tensor map = random_embedding(2, cs.height, cs.width, 6, dtype);
        scan.requires_grad_(true);
        map.requires_grad_(true);
        const torch::Tensor d = difference(scan, map, cs.grid, cs.res, s, fast);
        torch::manual_seed(7);
        const torch::Tensor upstream = torch::randn(d.sizes(), d.options());
        (d * upstream).sum().backward();
        grads[fast][0] = scan.grad();
        grads[fast][1] = map.grad();
      }
      EXPECT_LE(max_abs_diff(grads[1][0], grads[0][0]), 1e-4);
      EXPECT_LE(max_abs_diff(grads[1][1], grads[0][1]), 1e-4);
      EXPECT_GT(grads[1][1].abs().sum().item<double>(), 0.0);
    }
  }
}

TEST(CostVolume, FastFloatGradientsMatchReferenceNearest) {
  // Float nearest on whole-pixel shifts: no sample near an edge, so gradients agree too.
  const OffsetGrid grid{{-0.5, 0.0, 0.75}, {-1.0, 0.25}, {0.0}};
  const torch::Tensor scan = random_embedding(2, 64, 64, 8).requires_grad_(true);
  const torch::Tensor map = random_embedding(2, 64, 64, 9).requires_grad_(true);
  torch::manual_seed(10);
  const torch::Tensor upstream = torch::randn({2, grid.size(), 64, 64});
  torch::Tensor g[2];
  for (bool fast : {false, true}) {
    map.mutable_grad() = torch::Tensor();
    (difference(scan, map, grid, 0.25, Sampling::kNearest, fast) * upstream).sum().backward();
    g[fast] = map.grad().clone();
  }
  EXPECT_LE(max_abs_diff(g[1], g[0]), 1e-4);
}

TEST(CostVolume, FastGradientsDoNotDependOnThreads) {
  const int threads = torch::get_num_threads();
  for (const OffsetGrid& grid : {make_offset_grid(2.0, 3 * kDeg, 3),     // shared canvas
                                 make_offset_grid(2.1, 3 * kDeg, 3)}) {  // per candidate
    for (Sampling s : {Sampling::kNearest, Sampling::kBilinear}) {
      torch::Tensor g[2];
      for (int t : {1, 2}) {
        torch::set_num_threads(t);
        const torch::Tensor map = random_embedding(2, 48, 48, 14).requires_grad_(true);
        torch::manual_seed(15);
        const torch::Tensor up = torch::randn({2, grid.size(), 48, 48});
        (difference_fast(torch::zeros_like(map), map, grid, 0.25, s) * up).sum().backward();
        g[t - 1] = map.grad();
      }
      EXPECT_TRUE(torch::equal(g[0], g[1])) << name(s);
    }
  }
  torch::set_num_threads(threads);
}

// Central differences of L = sum(upstream * D) against the fast path's backward.
// Sub-pixel translations take the per-candidate kernels, whole pixels the shared canvas.
TEST(CostVolume, FastGradientsMatchFiniteDifferences) {
  const OffsetGrid sub_pixel{{-0.7, 0.45}, {0.3, -1.1}, {-10 * kDeg, 0.0, 13 * kDeg}};
  const OffsetGrid whole_pixels{{-0.5, 0.5}, {0.0, 1.0}, {-10 * kDeg, 0.0, 13 * kDeg}};
  const double res = 0.5;
  for (const auto& [s, grid] : {std::pair{Sampling::kBilinear, sub_pixel},
                                {Sampling::kNearest, sub_pixel},
                                {Sampling::kBilinear, whole_pixels},
                                {Sampling::kNearest, whole_pixels}}) {
    SCOPED_TRACE(std::string(name(s)) + (grid.dx_m[0] == -0.5 ? " whole" : " sub-pixel"));
    torch::Tensor inputs[2] = {random_embedding(1, 16, 16, 11, torch::kFloat64),
                               random_embedding(1, 16, 16, 12, torch::kFloat64)};
    torch::manual_seed(13);
    const torch::Tensor upstream = torch::randn({1, grid.size(), 16, 16}, torch::kFloat64);
    const auto loss = [&](const torch::Tensor& scan, const torch::Tensor& map) {
      return (difference_fast(scan, map, grid, res, s) * upstream).sum();
    };
    for (auto& t : inputs) t.requires_grad_(true);
    loss(inputs[0], inputs[1]).backward();
    for (int which = 0; which < 2; ++which) {
      const torch::Tensor analytic = inputs[which].grad();
      torch::NoGradGuard no_grad;
      torch::Tensor x[2] = {inputs[0].detach().clone(), inputs[1].detach().clone()};
      double worst = 0.0;
      for (int64_t i = 0; i < x[which].numel(); ++i) {
        double* v = x[which].data_ptr<double>() + i;
        const double keep = *v, eps = 1e-6;
        *v = keep + eps;
        const double up = loss(x[0], x[1]).item<double>();
        *v = keep - eps;
        const double down = loss(x[0], x[1]).item<double>();
        *v = keep;
        const double numeric = (up - down) / (2 * eps);
        worst = std::max(worst, std::abs(numeric - analytic.view(-1)[i].item<double>()));
      }
      EXPECT_LE(worst, 1e-6) << (which ? "map_feat" : "scan_feat");
    }
  }
}

// ------------------------------------------------------------------------- semantics

class CostVolumeSemantics : public ::testing::TestWithParam<std::tuple<bool, Sampling>> {
 protected:
  bool fast() const { return std::get<0>(GetParam()); }
  Sampling sampling() const { return std::get<1>(GetParam()); }
  // Nearest and the fast path are exact here; grid_sample's bilinear is off by float
  // rounding of its coordinates.
  double tolerance() const { return !fast() && sampling() == Sampling::kBilinear ? 1e-5 : 0.0; }
  static constexpr int64_t kSize = 32;
  static constexpr double kRes = 0.5;
};

TEST_P(CostVolumeSemantics, IdentityCandidateIsThePlainDifference) {
  const torch::Tensor scan = random_embedding(2, kSize, kSize, 20);
  const torch::Tensor map = random_embedding(2, kSize, kSize, 21);
  const torch::Tensor d = difference(scan, map, single(0, 0, 0), kRes, sampling(), fast());
  EXPECT_LE(max_abs_diff(d, scan - map), tolerance());
}

TEST_P(CostVolumeSemantics, ForwardCandidateMovesContentDown) {
  const torch::Tensor map = random_embedding(1, kSize, kSize, 22);
  const int k = 3;
  const torch::Tensor w = warp_only(map, single(k * kRes, 0, 0), kRes, sampling(), fast());
  // warped(r, c) = E_l(r - k, c): the candidate ahead sees everything k px further down.
  using torch::indexing::None;
  using torch::indexing::Slice;
  EXPECT_LE(max_abs_diff(w.index({0, 0, Slice(k, None)}), map.index({0, 0, Slice(0, -k)})),
            tolerance());
  EXPECT_LE(w.index({0, 0, Slice(0, k)}).abs().max().item<double>(), tolerance());
}

TEST_P(CostVolumeSemantics, LeftCandidateMovesContentRight) {
  const torch::Tensor map = random_embedding(1, kSize, kSize, 23);
  const int k = 5;
  const torch::Tensor w = warp_only(map, single(0, k * kRes, 0), kRes, sampling(), fast());
  using torch::indexing::None;
  using torch::indexing::Slice;
  // warped(r, c) = E_l(r, c - k).
  EXPECT_LE(max_abs_diff(w.index({0, 0, Slice(), Slice(k, None)}),
                         map.index({0, 0, Slice(), Slice(0, -k)})),
            tolerance());
  EXPECT_LE(w.index({0, 0, Slice(), Slice(0, k)}).abs().max().item<double>(), tolerance());
}

TEST_P(CostVolumeSemantics, QuarterTurnTurnsTheImageClockwise) {
  // Candidate heading +90° (CCW): as crop_map at theta = pi/2, the view turns clockwise,
  // warped(r, c) = E_l(H - 1 - c, r), i.e. rot90 of E_l by -90°.
  const torch::Tensor map = random_embedding(1, kSize, kSize, 24);
  const torch::Tensor w = warp_only(map, single(0, 0, kPi / 2), kRes, sampling(), fast());
  const torch::Tensor expected = torch::rot90(map, -1, {2, 3});
  EXPECT_LE(max_abs_diff(w, expected), std::max(tolerance(), 1e-6));
}

TEST_P(CostVolumeSemantics, TranslationIsInTheRotatedFrame) {
  // Eq. 1: with dθ = 90°, a forward offset dx moves the candidate along x̄'s +y (left), so
  // warped(r, c) = E_l(H - 1 - c, r - k). (x̄ ⊕ d would give E_l(H - 1 - c - k, r).)
  const torch::Tensor map = random_embedding(1, kSize, kSize, 25);
  const int k = 4;
  const torch::Tensor w = warp_only(map, single(k * kRes, 0, kPi / 2), kRes, sampling(), fast());
  const torch::Tensor turned = torch::rot90(map, -1, {2, 3});  // turned(r, c) = E_l(H-1-c, r)
  using torch::indexing::None;
  using torch::indexing::Slice;
  // E_l(H - 1 - c, r - k) = turned(r - k, c): rows shifted down by k.
  EXPECT_LE(max_abs_diff(w.index({0, 0, Slice(k, None)}), turned.index({0, 0, Slice(0, -k)})),
            std::max(tolerance(), 1e-6));
}

INSTANTIATE_TEST_SUITE_P(BothPaths, CostVolumeSemantics,
                         ::testing::Combine(::testing::Bool(),
                                            ::testing::Values(Sampling::kNearest,
                                                              Sampling::kBilinear)),
                         [](const auto& info) {
                           return std::string(std::get<0>(info.param) ? "Fast" : "Reference") +
                                  (std::get<1>(info.param) == Sampling::kNearest ? "Nearest"
                                                                                 : "Bilinear");
                         });

// The warp is the crop at the candidate pose: on a map whose crop at x̄ is the map window
// itself, warping that crop by d equals crop_map at x̄ ⊞ d wherever the sample stays inside
// the window (the rest is the window's zero border, not the map's).
TEST(CostVolume, WarpEqualsTheCropAtTheCandidatePose) {
  const MapInfo info{"synthetic.png", 0.25, {-25, 25, -25, 25}, 200, 200};
  cv::Mat map(200, 200, CV_32FC1);
  cv::RNG rng(30);
  rng.fill(map, cv::RNG::UNIFORM, 1.0, 255.0);  // no zeros: 0 means "outside the window"
  const Pose2 xbar{2.0, -1.5, 0.0};
  const int size = 64;
  cv::Mat el =
      crop_map(map, info, xbar, size, size, 0.25, Sampling::kNearest, CropType::kFloat32).image;
  const torch::Tensor map_feat =
      torch::from_blob(el.ptr<float>(), {1, 1, size, size}, torch::kFloat32).clone();
  const OffsetGrid grid{{-1.3, 0.7}, {0.45, -2.2}, {-0.3, 0.5}};
  for (bool fast : {false, true}) {
    const torch::Tensor warped = warp_only(map_feat, grid, 0.25, Sampling::kNearest, fast);
    for (int64_t m = 0; m < grid.size(); ++m) {
      const Pose2 d{grid.dx_m[m / 4], grid.dy_m[(m / 2) % 2], grid.dtheta_rad[m % 2]};
      const cv::Mat want = crop_map(map, info, boxplus(xbar, d), size, size, 0.25,
                                    Sampling::kNearest, CropType::kFloat32)
                               .image;
      auto w = warped.accessor<float, 4>();
      int inside = 0, wrong = 0;
      for (int r = 0; r < size; ++r) {
        for (int c = 0; c < size; ++c) {
          if (w[0][m][r][c] == 0.0f) continue;
          ++inside;
          if (w[0][m][r][c] != want.at<float>(r, c)) ++wrong;
        }
      }
      EXPECT_GT(inside, size * size / 2) << "candidate " << m;
      EXPECT_LE(wrong, 2) << "candidate " << m << (fast ? " fast" : " reference");
    }
  }
}

// ---------------------------------------------------------------------- bad input

TEST(CostVolume, AcceptsNonContiguousInput) {
  const torch::Tensor scan = random_embedding(1, 24, 24, 40).transpose(2, 3);
  const torch::Tensor map = random_embedding(1, 24, 24, 41).transpose(2, 3);
  const OffsetGrid grid = make_offset_grid(1.0, 3 * kDeg, 3);
  EXPECT_LE(max_abs_diff(difference_fast(scan, map, grid, 0.5, Sampling::kBilinear),
                         difference_reference(scan.contiguous(), map.contiguous(), grid, 0.5,
                                              Sampling::kBilinear)),
            1e-5);
}

}  // namespace
}  // namespace rall::core::nn
