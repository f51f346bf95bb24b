// The cost volume's sign conventions on real maps: crop the official map at a GT pose (the
// "scan") and at that pose perturbed by a known offset (the "map"), both with the one map crop
// of core/, then score every candidate with identity embeddings and a plain mean absolute
// difference. The best candidate must be the offset that undoes the perturbation.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <fstream>

#include "rall/core/map_crop.hpp"
#include "rall/core/nn/cost_volume.hpp"
#include "shared_data.hpp"

using namespace rall::core;

namespace {

struct MapCase {
  const char* image;
  std::array<double, 4> abcd;
  const char* gt;
};

std::vector<Pose2> read_poses(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<Pose2> poses;
  Pose2 p{};
  while (in >> p.x >> p.y >> p.theta) poses.push_back(p);
  return poses;
}

torch::Tensor to_tensor(const cv::Mat& crop) {
  cv::Mat f;
  crop.convertTo(f, CV_32F, 1.0 / 255.0);
  return torch::from_blob(f.data, {1, 1, f.rows, f.cols}, torch::kFloat32).clone();
}

// Index of `value` in an axis of the grid.
int64_t index_of(const std::vector<double>& axis, double value) {
  for (std::size_t i = 0; i < axis.size(); ++i)
    if (std::abs(axis[i] - value) < 1e-9) return static_cast<int64_t>(i);
  return -1;
}

}  // namespace

TEST(OffsetRecovery, MadVolumePeaksAtTheOffsetThatUndoesThePerturbation) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  const MapCase cases[] = {
      {"oxford_laser_map.png", {-800, 1200, -500, 1500}, "gt_poses/RobotCar/pose_xy_02.txt"},
      {"laser_map_kaist.png", {-200, 800, -500, 500}, "gt_poses/MulRan/pose_kaist_02.txt"}};
  const int size = 256;
  const double res = 0.5;
  const nn::OffsetGrid grid = nn::make_offset_grid(4.0, 4.0 * M_PI / 180.0, 5);
  const int64_t ny = static_cast<int64_t>(grid.dy_m.size()),
                nt = static_cast<int64_t>(grid.dtheta_rad.size());
  const double deg = M_PI / 180.0;
  // Asymmetric offsets: different x, y and theta, both signs.
  const Pose2 offsets[] = {{2.0, -4.0, 2.0 * deg},
                           {-4.0, 2.0, -4.0 * deg},
                           {4.0, 0.0, -2.0 * deg},
                           {-2.0, 4.0, 4.0 * deg}};

  for (const MapCase& mc : cases) {
    MapInfo info;
    info.image = root / "maps" / mc.image;
    info.res_m = 0.25;
    info.convention_abcd = mc.abcd;
    const cv::Mat map = load_map_image(info);
    const std::vector<Pose2> poses = read_poses(root / mc.gt);
    ASSERT_GT(poses.size(), 2000u);
    for (std::size_t frame : {500ul, 1500ul}) {
      const Pose2 truth = poses[frame];
      const torch::Tensor scan =
          to_tensor(crop_map(map, info, truth, size, size, res, Sampling::kNearest).image);
      for (const Pose2& d : offsets) {
        // The prior x_bar with x_bar ⊞ d = truth.
        const Pose2 prior{truth.x - (std::cos(truth.theta) * d.x - std::sin(truth.theta) * d.y),
                          truth.y - (std::sin(truth.theta) * d.x + std::cos(truth.theta) * d.y),
                          wrap_angle(truth.theta - d.theta)};
        const Pose2 check = boxplus(prior, d);
        ASSERT_NEAR(check.x, truth.x, 1e-9);
        ASSERT_NEAR(check.y, truth.y, 1e-9);
        const torch::Tensor crop =
            to_tensor(crop_map(map, info, prior, size, size, res, Sampling::kNearest).image);
        for (bool fast : {false, true}) {
          const torch::Tensor diff =
              nn::difference(scan, crop, grid, res, Sampling::kNearest, fast);
          const torch::Tensor mad = diff.abs().mean({2, 3}).squeeze(0);  // (n)
          const int64_t best = mad.argmin().item<int64_t>();
          const int64_t i = best / (ny * nt), j = (best / nt) % ny, k = best % nt;
          EXPECT_EQ(i, index_of(grid.dx_m, d.x)) << mc.image << " frame " << frame << " fast "
                                                 << fast << " offset " << d.x << "," << d.y;
          EXPECT_EQ(j, index_of(grid.dy_m, d.y)) << mc.image << " frame " << frame;
          EXPECT_EQ(k, index_of(grid.dtheta_rad, d.theta)) << mc.image << " frame " << frame;
        }
      }
    }
  }
}
