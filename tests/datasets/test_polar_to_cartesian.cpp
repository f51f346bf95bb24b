// Polar -> cartesian on synthetic scans: a single bright bin must land where the vehicle-frame
// convention of core's map crop puts its body point.
#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/imgproc.hpp>

#include "radar_fixtures.hpp"
#include "rall/core/map_crop.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"

namespace {

using namespace rall::datasets;
using rall::core::Sampling;

// 201 px at 0.25 m: pixel (100, 100) is centred on the vehicle and the axes run through pixel
// centres. A bin of 0.1 m centred at (202 + 0.5) * 0.1 = 20.25 m = 81 px.
constexpr int kSize = 201;
constexpr double kRes = 0.25;
constexpr int kBin = 202;
constexpr int kOffsetPx = 81;

CartesianGrid grid(Sampling sampling, int size = kSize, double res = kRes) {
  CartesianGrid g;
  g.size_px = size;
  g.res_m = res;
  g.sampling = sampling;
  return g;
}

cv::Point brightest(const cv::Mat& image) {
  cv::Point at;
  double max = 0.0;
  cv::minMaxLoc(image, nullptr, &max, nullptr, &at);
  EXPECT_GT(max, 0.0);
  return at;  // x = column, y = row
}

struct Direction {
  const char* name;
  int row;  // the bright azimuth row of a 400-row uniform scan
  bool ccw;
  int expected_row, expected_col;
};

class BrightBin : public ::testing::TestWithParam<std::tuple<Direction, Sampling>> {};

TEST_P(BrightBin, LandsAtTheExpectedPixel) {
  const auto& [d, sampling] = GetParam();
  auto scan = rall::test::make_uniform_scan(400, 1000, 0.1, d.ccw);
  scan.intensities.at<uint8_t>(d.row, kBin) = 255;
  const cv::Mat out = polar_to_cartesian(scan, grid(sampling));
  ASSERT_EQ(out.type(), CV_8UC1);
  ASSERT_EQ(out.rows, kSize);
  ASSERT_EQ(out.cols, kSize);
  EXPECT_EQ(out.at<uint8_t>(d.expected_row, d.expected_col), 255);
  EXPECT_EQ(brightest(out), cv::Point(d.expected_col, d.expected_row));
  // Nothing bright far from it.
  cv::Mat far = out.clone();
  cv::circle(far, cv::Point(d.expected_col, d.expected_row), 3, cv::Scalar(0), cv::FILLED);
  EXPECT_EQ(cv::countNonZero(far), 0);
}

constexpr int kC = kSize / 2;
INSTANTIATE_TEST_SUITE_P(
    FourDirections, BrightBin,
    ::testing::Combine(::testing::Values(Direction{"forward", 0, false, kC - kOffsetPx, kC},
                                         Direction{"right_cw", 100, false, kC, kC + kOffsetPx},
                                         Direction{"behind", 200, false, kC + kOffsetPx, kC},
                                         Direction{"left_cw", 300, false, kC, kC - kOffsetPx},
                                         Direction{"left_ccw", 100, true, kC, kC - kOffsetPx},
                                         Direction{"right_ccw", 300, true, kC, kC + kOffsetPx}),
                       ::testing::Values(Sampling::kBilinear, Sampling::kNearest)),
    [](const auto& info) {
      return std::string(std::get<0>(info.param).name) +
             (std::get<1>(info.param) == Sampling::kNearest ? "_nearest" : "_bilinear");
    });

TEST(PolarToCartesian, NonUniformEncoderAzimuthsAreHonoured) {
  // Rows 0..299 span [0, pi) and rows 300..399 span [pi, 2 pi): row 150 points right (pi / 2),
  // where a uniform assumption would put it at 135 degrees.
  auto scan = rall::test::make_uniform_scan(400, 1000, 0.1);
  for (int i = 0; i < 400; ++i) {
    scan.azimuths_rad[i] = i < 300 ? M_PI * i / 300 : M_PI + M_PI * (i - 300) / 100;
  }
  scan.intensities.at<uint8_t>(150, kBin) = 255;
  for (Sampling sampling : {Sampling::kBilinear, Sampling::kNearest}) {
    const cv::Mat out = polar_to_cartesian(scan, grid(sampling));
    EXPECT_EQ(brightest(out), cv::Point(kC + kOffsetPx, kC));
    EXPECT_EQ(out.at<uint8_t>(kC, kC + kOffsetPx), 255);
  }
}

TEST(PolarToCartesian, ASweepStartingMidTurnWrapsAcrossTwoPi) {
  // Row 0 points behind (pi); row 200 is the one pointing forward.
  auto scan = rall::test::make_uniform_scan(400, 1000, 0.1);
  for (int i = 0; i < 400; ++i) scan.azimuths_rad[i] = 2.0 * M_PI * ((i + 200) % 400) / 400;
  scan.intensities.at<uint8_t>(200, kBin) = 255;
  EXPECT_EQ(brightest(polar_to_cartesian(scan, grid(Sampling::kBilinear))),
            cv::Point(kC, kC - kOffsetPx));
}

TEST(PolarToCartesian, ALastRowRepeatingTheFirstAzimuthIsAllowed) {
  // Rows 0..398 at i / 399 turns and row 399 back at 0 (a full turn). Row 398 (359.1 deg) must
  // still bracket the pixels between it and 360 deg.
  auto scan = rall::test::make_uniform_scan(400, 1000, 0.1);
  for (int i = 0; i < 399; ++i) scan.azimuths_rad[i] = 2.0 * M_PI * i / 399;
  scan.azimuths_rad[399] = 0.0;
  scan.intensities.at<uint8_t>(398, kBin) = 255;
  const cv::Mat out = polar_to_cartesian(scan, grid(Sampling::kBilinear));
  // 20.25 m ahead, 0.25 m left: 359.29 deg clockwise, a fifth of the way from row 398 to 360.
  EXPECT_NEAR(out.at<uint8_t>(kC - kOffsetPx, kC - 1), 0.79 * 0.985 * 255, 6.0);
}

TEST(PolarToCartesian, BilinearInterpolatesBetweenTheLastAndTheFirstAzimuth) {
  // Uniform rows at i * 0.9 deg: just left of forward (clockwise azimuth 359.1..360 deg) lies
  // between the last row (100) and the first (200).
  auto scan = rall::test::make_uniform_scan(400, 1000, 0.1);
  scan.intensities.row(399).setTo(100);
  scan.intensities.row(0).setTo(200);
  const cv::Mat out = polar_to_cartesian(scan, grid(Sampling::kBilinear));
  const double last = 2.0 * M_PI * 399 / 400;
  int checked = 0;
  for (int r = 0; r < kC - 10; ++r) {
    for (int c = 0; c < kSize; ++c) {
      const double forward = (kC - r) * kRes, left = (kC - c) * kRes;
      double angle = std::atan2(-left, forward);
      if (angle < 0) angle += 2.0 * M_PI;
      if (angle <= last) continue;
      const double expected = 100.0 + 100.0 * (angle - last) / (2.0 * M_PI - last);
      EXPECT_NEAR(out.at<uint8_t>(r, c), expected, 4.0) << r << "," << c;
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST(PolarToCartesian, BeyondMaxRangeIsZero) {
  auto scan = rall::test::make_uniform_scan(400, 100, 0.1);  // 10 m of range
  scan.intensities.setTo(255);
  const cv::Mat out = polar_to_cartesian(scan, grid(Sampling::kBilinear));
  EXPECT_EQ(out.at<uint8_t>(kC, kC), 255);
  EXPECT_EQ(out.at<uint8_t>(kC - 39, kC), 255);  // 9.75 m
  EXPECT_EQ(out.at<uint8_t>(kC - 41, kC), 0);    // 10.25 m
  EXPECT_EQ(out.at<uint8_t>(0, 0), 0);

  CartesianGrid clipped = grid(Sampling::kNearest);
  clipped.max_range_m = 5.0;
  const cv::Mat near = polar_to_cartesian(scan, clipped);
  EXPECT_EQ(near.at<uint8_t>(kC, kC + 20), 255);  // 5.0 m
  EXPECT_EQ(near.at<uint8_t>(kC, kC + 21), 0);    // 5.25 m
}

TEST(PolarToCartesian, SizeAndResolutionSetTheScale) {
  auto scan = rall::test::make_uniform_scan(400, 1000, 0.1);
  scan.intensities.at<uint8_t>(0, kBin) = 255;  // 20.25 m forward
  const cv::Mat coarse = polar_to_cartesian(scan, grid(Sampling::kBilinear, 101, 0.75));
  EXPECT_EQ(coarse.size(), cv::Size(101, 101));
  EXPECT_EQ(brightest(coarse), cv::Point(50, 50 - 27));
  const cv::Mat wide = polar_to_cartesian(scan, grid(Sampling::kNearest, 401, 0.25));
  EXPECT_EQ(brightest(wide), cv::Point(200, 200 - kOffsetPx));
  // An even size puts the vehicle on a pixel corner: the nearest pixels to the forward axis are
  // columns 99 and 100, and row 19 is centred 20.125 m ahead, inside bin 201 ([20.1, 20.2) m).
  auto near_axis = rall::test::make_uniform_scan(400, 1000, 0.1);
  near_axis.intensities.at<uint8_t>(0, 201) = 255;
  const cv::Mat even = polar_to_cartesian(near_axis, grid(Sampling::kNearest, 200, 0.25));
  EXPECT_EQ(even.size(), cv::Size(200, 200));
  EXPECT_EQ(even.at<uint8_t>(19, 99), 255);
  EXPECT_EQ(even.at<uint8_t>(19, 100), 255);
  EXPECT_EQ(cv::countNonZero(even), 2);

  EXPECT_THROW(PolarToCartesian(grid(Sampling::kBilinear, 0, 0.25)), std::invalid_argument);
  EXPECT_THROW(PolarToCartesian(grid(Sampling::kBilinear, 64, 0.0)), std::invalid_argument);
  EXPECT_THROW(PolarToCartesian(grid(Sampling::kBilinear, 64, -1.0)), std::invalid_argument);
}

TEST(PolarToCartesian, OverlaysCoreMapCropAtTheSamePose) {
  // A map cell at body (forward 0, left 20.25 m) for the identity pose, cropped by core...
  rall::core::MapInfo info;
  info.res_m = kRes;
  info.convention_abcd = {-50, 50, -50, 50};
  info.width_px = info.height_px = 400;
  cv::Mat map = cv::Mat::zeros(400, 400, CV_8UC1);
  const Eigen::Vector2i cell = rall::core::world_to_cell(info, 0.0, 20.25);
  map.at<uint8_t>(cell.y(), cell.x()) = 255;
  const auto crop = rall::core::crop_map(map, info, {}, kSize, kSize, kRes, Sampling::kNearest);
  // ...and a radar return at the same body point (clockwise azimuth 270 deg).
  auto scan = rall::test::make_uniform_scan(400, 1000, 0.1);
  scan.intensities.at<uint8_t>(300, kBin) = 255;
  const cv::Mat radar = polar_to_cartesian(scan, grid(Sampling::kNearest));
  EXPECT_EQ(brightest(radar), brightest(crop.image));
}

TEST(PolarToCartesian, TheCachedLookupFollowsChangingScans) {
  PolarToCartesian converter(grid(Sampling::kBilinear));
  auto a = rall::test::make_uniform_scan(400, 1000, 0.1);
  a.intensities.at<uint8_t>(100, kBin) = 255;
  auto b = a;
  b.intensities = a.intensities.clone();
  for (int i = 0; i < 400; ++i) b.azimuths_rad[i] = 2.0 * M_PI * ((i + 100) % 400) / 400;
  auto c = a;
  c.range_res_m = 0.2;  // 40.5 m: outside a 201 px window at 0.25 m
  for (int round = 0; round < 2; ++round) {
    EXPECT_EQ(brightest(converter.convert(a)), cv::Point(kC + kOffsetPx, kC));
    EXPECT_EQ(brightest(converter.convert(b)), cv::Point(kC, kC + kOffsetPx));  // row 100 = 180 deg
    EXPECT_EQ(cv::countNonZero(converter.convert(c)), 0);
  }
  const cv::Mat fresh = polar_to_cartesian(a, grid(Sampling::kBilinear));
  EXPECT_EQ(cv::countNonZero(fresh != converter.convert(a)), 0);
}

TEST(PolarToCartesian, RejectsInconsistentScans) {
  auto scan = rall::test::make_uniform_scan(400, 100, 0.1);
  PolarToCartesian converter(grid(Sampling::kBilinear));
  auto short_azimuths = scan;
  short_azimuths.azimuths_rad.pop_back();
  EXPECT_THROW(converter.convert(short_azimuths), std::invalid_argument);
  auto backwards = scan;
  std::swap(backwards.azimuths_rad[10], backwards.azimuths_rad[11]);
  EXPECT_THROW(converter.convert(backwards), std::invalid_argument);
  auto outside = scan;
  outside.azimuths_rad[5] = 7.0;
  EXPECT_THROW(converter.convert(outside), std::invalid_argument);
  auto no_res = scan;
  no_res.range_res_m = 0.0;
  EXPECT_THROW(converter.convert(no_res), std::invalid_argument);
  auto color = scan;
  color.intensities = cv::Mat::zeros(400, 100, CV_8UC3);
  EXPECT_THROW(converter.convert(color), std::invalid_argument);
}

}  // namespace
