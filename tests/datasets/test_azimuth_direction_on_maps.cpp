// The azimuth direction of both sensors, settled on real data: a real scan converted with the
// preset's direction overlays the release's lidar map at the GT pose where it was found (a
// search over every GT pose of the release), and its mirror image does not.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/imgproc.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall;

constexpr int kSize = 256;
constexpr double kRes = 0.25;

// Zero-mean normalised cross-correlation of two CV_32F images.
double zncc(const cv::Mat& a, const cv::Mat& b) {
  cv::Scalar mean_a, std_a, mean_b, std_b;
  cv::meanStdDev(a, mean_a, std_a);
  cv::meanStdDev(b, mean_b, std_b);
  const cv::Mat za = (a - mean_a[0]) / std_a[0];
  const cv::Mat zb = (b - mean_b[0]) / std_b[0];
  return cv::mean(za.mul(zb))[0];
}

// The scan without its noise floor, blurred so a metre of misalignment still correlates.
cv::Mat radar_image(core::PolarScan scan, bool azimuth_ccw, double floor) {
  scan.azimuth_ccw = azimuth_ccw;
  datasets::CartesianGrid grid;
  grid.size_px = kSize;
  grid.res_m = kRes;
  cv::Mat image, kept, blurred;
  datasets::polar_to_cartesian(scan, grid).convertTo(image, CV_32F);
  cv::threshold(image, kept, floor, 255, cv::THRESH_TOZERO);
  cv::GaussianBlur(kept, blurred, cv::Size(0, 0), 2.0);
  return blurred;
}

cv::Mat map_image(const std::filesystem::path& map_png, double a, double d,
                  const core::Pose2& pose) {
  core::MapInfo info;
  info.image = map_png;
  info.res_m = kRes;
  info.convention_abcd = {a, 0.0, 0.0, d};
  const cv::Mat map = core::load_map_image(info);
  const auto crop = core::crop_map(map, info, pose, kSize, kSize, kRes, core::Sampling::kBilinear,
                                   core::CropType::kFloat32);
  cv::Mat blurred;
  cv::GaussianBlur(crop.image, blurred, cv::Size(0, 0), 2.0);
  return blurred;
}

core::Pose2 gt_pose(const std::filesystem::path& file, int line) {
  std::ifstream in(file);
  core::Pose2 p;
  for (int i = 0; i <= line; ++i) in >> p.x >> p.y >> p.theta;
  return p;
}

TEST(AzimuthDirection, MulRanSampleOverlaysTheDccMapClockwise) {
  RALL_REQUIRE_SHARED_DATA(ray, "mulran-sample/ray/1564718976161407002.csv");
  RALL_REQUIRE_SHARED_DATA(release, "rall-official");
  const core::PolarScan scan = datasets::read_mulran_ray_csv(ray);
  ASSERT_FALSE(scan.azimuth_ccw);
  // DCC-01 GT frame 0 moved by the offset the search found (-4 m, 0 m, -4.5 deg).
  const core::Pose2 pose = core::compose(gt_pose(release / "gt_poses/MulRan/pose_dcc_01.txt", 0),
                                         {-4.0, 0.0, -4.5 * M_PI / 180.0});
  const cv::Mat map = map_image(release / "maps/laser_map_dcc.png", -200, 600, pose);
  const double clockwise = zncc(radar_image(scan, false, 60), map);
  const double mirrored = zncc(radar_image(scan, true, 60), map);
  RecordProperty("zncc_clockwise", std::to_string(clockwise));
  RecordProperty("zncc_mirrored", std::to_string(mirrored));
  EXPECT_GT(clockwise, 0.55);
  EXPECT_LT(mirrored, 0.15);
}

TEST(AzimuthDirection, RobotCarSampleOverlaysTheOxfordMapClockwise) {
  RALL_REQUIRE_SHARED_DATA(scan_png, "robotcar-sample/radar/1547131046353776.png");
  RALL_REQUIRE_SHARED_DATA(release, "rall-official");
  const core::PolarScan scan = datasets::read_robotcar_scan(scan_png);
  ASSERT_FALSE(scan.azimuth_ccw);
  const core::Pose2 pose = gt_pose(release / "gt_poses/RobotCar/pose_xy_02.txt", 4379);
  const cv::Mat map = map_image(release / "maps/oxford_laser_map.png", -800, 1500, pose);
  const double clockwise = zncc(radar_image(scan, false, 80), map);
  const double mirrored = zncc(radar_image(scan, true, 80), map);
  RecordProperty("zncc_clockwise", std::to_string(clockwise));
  RecordProperty("zncc_mirrored", std::to_string(mirrored));
  EXPECT_GT(clockwise, 0.3);
  EXPECT_LT(mirrored, 0.1);
}

}  // namespace
