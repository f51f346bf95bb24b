// MulRan readers: the real ray CSV sample, polar PNGs built from it, and global_pose.csv.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "radar_fixtures.hpp"
#include "rall/base/input_error.hpp"
#include "rall/datasets/mulran_global_pose.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/radar_file.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall::datasets;

constexpr const char* kRaySample = "mulran-sample/ray/1564718976161407002.csv";

TEST(MulRanRadar, RaySampleIsOneSweep) {
  RALL_REQUIRE_SHARED_DATA(path, kRaySample);
  const rall::core::PolarScan scan = read_mulran_ray_csv(path);
  ASSERT_EQ(scan.azimuth_count(), 400);
  ASSERT_EQ(scan.bin_count(), 3360);
  EXPECT_DOUBLE_EQ(scan.range_res_m, 0.05952);
  EXPECT_FALSE(scan.azimuth_ccw);
  // Named by its last azimuth's timestamp.
  EXPECT_EQ(scan.stamp_ns, 1564718976161407002);
  EXPECT_EQ(scan.azimuth_stamps_ns.back(), scan.stamp_ns);
  EXPECT_EQ(scan.azimuth_stamps_ns.front(), 1564718975911638410);
  for (int i = 1; i < 400; ++i) {
    EXPECT_GE(scan.azimuth_stamps_ns[i], scan.azimuth_stamps_ns[i - 1]);
    EXPECT_GT(scan.azimuths_rad[i], scan.azimuths_rad[i - 1]);
  }
  EXPECT_DOUBLE_EQ(scan.azimuths_rad.front(), 9 / 5600.0 * 2.0 * M_PI);
  EXPECT_DOUBLE_EQ(scan.azimuths_rad.back(), 5595 / 5600.0 * 2.0 * M_PI);
  EXPECT_EQ(detect_radar_format(path), RadarFormat::kMulRanRay);
}

TEST(MulRanRadar, RayIntensitiesMatchTheTextOfALine) {
  RALL_REQUIRE_SHARED_DATA(path, kRaySample);
  const rall::core::PolarScan scan = read_mulran_ray_csv(path);
  std::ifstream in(path);
  std::string line;
  for (int i = 0; i <= 217; ++i) std::getline(in, line);
  std::stringstream fields(line);
  std::string field;
  std::vector<std::string> values;
  while (std::getline(fields, field, ',')) values.push_back(field);
  ASSERT_EQ(values.size(), 3364u);
  EXPECT_EQ(scan.azimuth_stamps_ns[217], std::stoll(values[0]));
  EXPECT_DOUBLE_EQ(scan.azimuths_rad[217], std::stoi(values[2]) / 5600.0 * 2.0 * M_PI);
  for (int j = 0; j < 3360; ++j) {
    ASSERT_EQ(scan.intensities.at<uint8_t>(217, j), std::stoi(values[4 + j])) << "bin " << j;
  }
}

TEST(MulRanRadar, PolarPngBuiltFromTheRaySampleReadsBackEqual) {
  RALL_REQUIRE_SHARED_DATA(path, kRaySample);
  rall::test::ScratchDir tmp;
  const rall::core::PolarScan ray = read_mulran_ray_csv(path);
  const auto png = tmp / "1564718976161407002.png";
  write_mulran_polar_png(png, ray);

  const cv::Mat stored = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(stored.rows, 3360);  // range bins down
  EXPECT_EQ(stored.cols, 400);   // azimuths across
  EXPECT_EQ(stored.at<uint8_t>(1000, 217), ray.intensities.at<uint8_t>(217, 1000));
  EXPECT_EQ(detect_radar_format(png), RadarFormat::kMulRanPolar);

  const rall::core::PolarScan polar = read_mulran_polar_png(png);
  EXPECT_EQ(polar.stamp_ns, ray.stamp_ns);
  ASSERT_EQ(polar.intensities.size(), ray.intensities.size());
  EXPECT_EQ(cv::countNonZero(polar.intensities != ray.intensities), 0);
  EXPECT_TRUE(polar.azimuth_stamps_ns.empty());
  // No encoder values in this layout: azimuths are assumed uniform.
  for (int i = 0; i < 400; ++i) EXPECT_DOUBLE_EQ(polar.azimuths_rad[i], 2.0 * M_PI * i / 400);
}

TEST(MulRanGlobalPose, SubtractsTheUtmOriginInDoublePrecision) {
  rall::test::ScratchDir tmp;
  const double c = std::cos(0.3), s = std::sin(0.3);
  std::ostringstream csv;
  csv.precision(17);
  csv << "1000," << c << "," << -s << ",0,353012.125," << s << "," << c
      << ",0,4026178.5,0,0,1,19.0\n";
  csv << "2000,1,0,0,353013.375,0,1,0,4026177.25,0,0,1,19.1\n";
  rall::test::write_text(tmp / "global_pose.csv", csv.str());

  const MulRanGlobalPoses poses = read_mulran_global_pose(tmp / "global_pose.csv");
  ASSERT_EQ(poses.poses.size(), 2u);
  EXPECT_EQ(poses.stamps_ns[1], 2000);
  EXPECT_DOUBLE_EQ(poses.origin_utm.x(), 353012.125);
  EXPECT_DOUBLE_EQ(poses.poses[0].x, 0.0);
  EXPECT_DOUBLE_EQ(poses.poses[1].x, 1.25);
  EXPECT_DOUBLE_EQ(poses.poses[1].y, -1.25);
  EXPECT_NEAR(poses.poses[0].theta, 0.3, 1e-12);

  const MulRanGlobalPoses shifted =
      read_mulran_global_pose(tmp / "global_pose.csv", Eigen::Vector2d(353000.0, 4026000.0));
  EXPECT_DOUBLE_EQ(shifted.poses[0].y, 178.5);

  rall::test::write_text(tmp / "bad.csv", "1000,1,0,0,5,0,1,0,6,0,0\n");
  try {
    read_mulran_global_pose(tmp / "bad.csv");
    FAIL() << "a 11-field line was accepted";
  } catch (const rall::base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:1"), std::string::npos) << e.what();
  }
}

}  // namespace
