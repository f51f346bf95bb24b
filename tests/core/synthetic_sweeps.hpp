#pragma once
// Synthetic sweeps for the odometry tests: a world of walls and posts seen by a polar sensor
// that moves at constant velocity within each sweep.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "rall/core/pose2.hpp"

namespace rall::test::sweeps {

using core::Pose2;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

struct Sensor {
  int azimuths;
  int bins;
  double res_m;
};
constexpr Sensor kCts350x{400, 3768, 0.0432};
constexpr Sensor kCir204h{400, 3360, 0.05952};

// Dense samples along walls at several orientations and isolated posts, within ~60 m.
inline std::vector<Eigen::Vector2d> synthetic_world() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector2d> pts;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const int n = int((b - a).norm() / 0.04);
    for (int i = 0; i <= n; ++i) pts.push_back(a + (b - a) * (double(i) / n));
  };
  wall({-40, 12}, {45, 14});    // left street side
  wall({-40, -11}, {10, -10});  // right street side, with a gap
  wall({18, -10.5}, {50, -12});
  wall({10, -10}, {10, -35});  // a side street
  wall({18, -10.5}, {19, -35});
  wall({30, 14}, {38, 40});  // oblique building
  wall({-20, 12.5}, {-22, 30});
  for (int i = 0; i < 60; ++i)  // posts and parked cars
    pts.push_back({50.0 * u(rng), (u(rng) > 0 ? 1 : -1) * (5.0 + 30.0 * std::abs(u(rng)))});
  return pts;
}

// One sweep rendered at `mid` (world from body at mid-sweep) while the sensor moves by `step`
// per sweep at constant velocity: row i sees the world from the pose at its own time. Returns
// the intensities and fills the uniform azimuths.
inline cv::Mat render_sweep(const std::vector<Eigen::Vector2d>& world, const Sensor& sensor,
                            const Pose2& mid, const Pose2& step, bool ccw,
                            std::vector<double>& azimuths, uint64_t seed) {
  cv::Mat image(sensor.azimuths, sensor.bins, CV_8UC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 46);  // the noise floor
  const int n = sensor.azimuths;
  const double spacing = 2.0 * kPi / n;
  azimuths.resize(n);
  std::vector<Pose2> inverse_at(n);  // body-from-world of each row's time
  for (int i = 0; i < n; ++i) {
    azimuths[i] = i * spacing;
    const double s = (i + 0.5) / n - 0.5;
    // Linear interpolation of the step is accurate to well below a bin for these motions.
    inverse_at[i] = core::inverse(core::compose(mid, {s * step.x, s * step.y, s * step.theta}));
  }
  for (const Eigen::Vector2d& w : world) {
    // The row whose beam sees the point at that row's own time: a fixed point, found by
    // iterating from the mid-sweep row.
    int row = n / 2;
    Pose2 b;
    for (int iteration = 0; iteration < 6; ++iteration) {
      b = core::compose(inverse_at[row], {w.x(), w.y(), 0.0});
      const double a = ccw ? std::atan2(b.y, b.x) : -std::atan2(b.y, b.x);
      const int next = (int(std::lround(a / spacing)) % n + n) % n;
      if (next == row) break;
      row = next;
    }
    const int bin = int(std::hypot(b.x, b.y) / sensor.res_m);
    for (int d = -2; d <= 2; ++d) {  // the range profile of a return
      const int j = bin + d;
      if (j < 0 || j >= sensor.bins) continue;
      uint8_t& v = image.at<uint8_t>(row, j);
      v = std::max(v, uint8_t(220 - 40 * std::abs(d)));
    }
  }
  return image;
}

}  // namespace rall::test::sweeps
