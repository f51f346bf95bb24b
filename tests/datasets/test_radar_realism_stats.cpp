// The realism statistics on scans built to have (or lack) each property.
#include <gtest/gtest.h>

#include "rall/base/random.hpp"
#include "rall/datasets/radar_realism_stats.hpp"

namespace rall::datasets {
namespace {

rall::core::PolarScan empty_scan(int azimuths = 400, int bins = 1500, double res = 0.05) {
  rall::core::PolarScan s;
  s.range_res_m = res;
  s.intensities = cv::Mat(azimuths, bins, CV_8UC1, cv::Scalar(20));
  for (int a = 0; a < azimuths; ++a) s.azimuths_rad.push_back(2 * M_PI * a / azimuths);
  return s;
}

TEST(RadarRealismStats, ACircularWallIsContinuousAndScatteredDotsAreNot) {
  rall::core::PolarScan wall = empty_scan(), dots = empty_scan();
  rall::base::Random rng(3);
  for (int a = 0; a < 400; ++a) {
    for (int j = 600; j < 610; ++j) wall.intensities.at<uint8_t>(a, j) = 120;  // 30 m, all round
    const int j = 100 + static_cast<int>(rng.uniform() * 1300);  // one dot per azimuth, anywhere
    for (int w = j; w < j + 10; ++w) dots.intensities.at<uint8_t>(a, w) = 120;
  }
  const auto sw = compute_realism_stats({wall}, {}, {});
  const auto sd = compute_realism_stats({dots}, {}, {});
  EXPECT_GT(sw.wall_continuity, 0.99);
  EXPECT_LT(sd.wall_continuity, 0.2);
  EXPECT_LT(sw.azimuth_hf_power, 0.05);  // constant along azimuth: no high frequencies
  EXPECT_GT(sd.azimuth_hf_power, 0.5);
  EXPECT_FALSE(sw.has_map);
  const RealismComparison c = compare_realism(sw, sd);
  EXPECT_FALSE(c.continuity_ok);
  EXPECT_FALSE(c.spectrum_ok);
  EXPECT_TRUE(compare_realism(sw, sw).all_ok());
}

TEST(RadarRealismStats, TheNearRingRatioSeesBrightNearBins) {
  rall::core::PolarScan ring = empty_scan();
  ring.intensities.colRange(0, 40).setTo(100);  // the first 2 m
  const auto s = compute_realism_stats({ring}, {}, {});
  EXPECT_NEAR(s.near_ring_ratio, (40 * 100.0 + 10 * 20.0) / 50.0 / 20.0, 1e-9);
  EXPECT_NEAR(compute_realism_stats({empty_scan()}, {}, {}).near_ring_ratio, 1.0, 1e-9);
  EXPECT_THROW(compute_realism_stats({}, {}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace rall::datasets
