// The RobotCar adapter on the eleven real scans of robotcar-sample.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "rall/datasets/robotcar_radar.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall::datasets;

TEST(RobotCarRadar, ElevenScansMatchTheTimestampsFile) {
  RALL_REQUIRE_SHARED_DATA(dir, "robotcar-sample");
  const std::vector<RobotCarScanFile> scans = list_robotcar_scans(dir / "radar");
  const std::vector<RobotCarStamp> stamps = read_robotcar_timestamps(dir / "radar.timestamps");
  ASSERT_EQ(scans.size(), 11u);
  ASSERT_EQ(stamps.size(), 11u);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(scans[k].stamp_us, stamps[k].stamp_us);
    EXPECT_EQ(stamps[k].flag, 1);
  }

  int64_t previous_last_ns = 0;
  for (const RobotCarScanFile& file : scans) {
    SCOPED_TRACE(file.path.string());
    const rall::core::PolarScan scan = read_robotcar_scan(file.path);
    ASSERT_EQ(scan.azimuth_count(), 400);
    ASSERT_EQ(scan.bin_count(), 3768);
    EXPECT_DOUBLE_EQ(scan.range_res_m, 0.0432);
    EXPECT_FALSE(scan.azimuth_ccw);
    // Named by the first azimuth's timestamp; each sweep starts after the previous one ends.
    EXPECT_EQ(scan.stamp_ns, file.stamp_us * 1000);
    EXPECT_EQ(scan.azimuth_stamps_ns.front(), scan.stamp_ns);
    EXPECT_GT(scan.azimuth_stamps_ns.front(), previous_last_ns);
    previous_last_ns = scan.azimuth_stamps_ns.back();
    const double sweep_s = (scan.azimuth_stamps_ns.back() - scan.azimuth_stamps_ns.front()) * 1e-9;
    EXPECT_NEAR(sweep_s, 0.25, 0.01);  // 4 Hz
    for (int i = 0; i < 400; ++i) {
      const double ticks = scan.azimuths_rad[i] / (2.0 * M_PI) * 5600.0;
      EXPECT_GE(ticks, 0.0);
      EXPECT_LT(ticks, 5600.0);
      EXPECT_EQ(scan.valid[i], 1);
      if (i == 0) continue;
      EXPECT_GE(scan.azimuth_stamps_ns[i], scan.azimuth_stamps_ns[i - 1]);
      EXPECT_NEAR(ticks - scan.azimuths_rad[i - 1] / (2.0 * M_PI) * 5600.0, 5600.0 / 400, 1.0);
    }
  }
}

// Decodes rows by hand from the published layout (bytes 0..7 int64 LE us, 8..9 uint16 LE
// encoder, 10 valid, then bins) and compares with the reader.
TEST(RobotCarRadar, ReaderAgreesWithAByteByByteDecode) {
  RALL_REQUIRE_SHARED_DATA(dir, "robotcar-sample");
  const auto path = dir / "radar" / "1547131047604949.png";
  const cv::Mat raw = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(raw.type(), CV_8UC1);
  ASSERT_EQ(raw.cols, 3779);
  const rall::core::PolarScan scan = read_robotcar_scan(path);
  for (int i : {0, 1, 123, 399}) {
    SCOPED_TRACE(i);
    const uint8_t* b = raw.ptr<uint8_t>(i);
    int64_t stamp = 0;
    for (int k = 0; k < 8; ++k) stamp += static_cast<int64_t>(b[k]) << (8 * k);
    const int encoder = b[8] + 256 * b[9];
    EXPECT_EQ(scan.azimuth_stamps_ns[i], stamp * 1000);
    EXPECT_DOUBLE_EQ(scan.azimuths_rad[i], encoder / 5600.0 * 2.0 * M_PI);
    EXPECT_EQ(scan.valid[i], b[10] == 255 ? 1 : 0);
    for (int j : {0, 1, 500, 3767}) EXPECT_EQ(scan.intensities.at<uint8_t>(i, j), b[11 + j]);
  }
  // The first row of this sweep, decoded by hand: timestamp = the file name, encoder 13.
  const uint8_t* b = raw.ptr<uint8_t>(0);
  EXPECT_EQ(b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<int64_t>(b[3]) << 24) |
                (static_cast<int64_t>(b[4]) << 32) | (static_cast<int64_t>(b[5]) << 40) |
                (static_cast<int64_t>(b[6]) << 48) | (static_cast<int64_t>(b[7]) << 56),
            1547131047604949);
  EXPECT_EQ(b[8] | (b[9] << 8), 13);
}

TEST(RobotCarRadar, RangeResolutionIsASetting) {
  RALL_REQUIRE_SHARED_DATA(dir, "robotcar-sample");
  const rall::core::PolarScan scan =
      read_robotcar_scan(dir / "radar" / "1547131046353776.png", rall::core::cts350x(0.0438));
  EXPECT_DOUBLE_EQ(scan.range_res_m, 0.0438);
  EXPECT_NEAR(rall::core::cts350x().max_range_m, 3768 * 0.0432, 1e-9);
}

}  // namespace
