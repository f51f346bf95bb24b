// The model's scan filter and the training augmentation of polar scans.
#include <gtest/gtest.h>

#include "../support/shared_data.hpp"
#include "rall/datasets/model_scan.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "rall/datasets/scan_augmentation.hpp"
#include "rall/datasets/scan_filter.hpp"

namespace rall::datasets {
namespace {

rall::core::PolarScan ramp_scan(int azimuths, int bins) {
  rall::core::PolarScan s;
  s.range_res_m = 0.1;
  s.intensities = cv::Mat(azimuths, bins, CV_8UC1);
  for (int a = 0; a < azimuths; ++a) {
    s.azimuths_rad.push_back(2 * M_PI * a / azimuths);
    for (int j = 0; j < bins; ++j) s.intensities.at<uint8_t>(a, j) = static_cast<uint8_t>(j % 200);
  }
  return s;
}

core::ScanFilterConfig k_strongest(int k, int min_intensity, double min_range_m) {
  core::ScanFilterConfig f;
  f.kind = core::ScanFilter::kKStrongest;
  f.k = k;
  f.min_intensity = min_intensity;
  f.min_range_m = min_range_m;
  return f;
}

TEST(ScanFilter, KeepsTheKStrongestBinsPerAzimuthAboveTheFloorAndBeyondTheMinimumRange) {
  rall::core::PolarScan s =
      ramp_scan(4, 300);  // values j % 200: the strongest are 199 (j = 199), 198, ...
  s.intensities.at<uint8_t>(1, 5) = 255;  // within min_range: never kept
  const rall::core::PolarScan f = apply_scan_filter(s, k_strongest(3, 60, 1.0));
  for (int a = 0; a < 4; ++a) {
    EXPECT_EQ(cv::countNonZero(f.intensities.row(a)), 3) << a;
    for (int j : {197, 198, 199}) EXPECT_EQ(f.intensities.at<uint8_t>(a, j), j);
  }
  EXPECT_EQ(f.intensities.at<uint8_t>(1, 5), 0);
  EXPECT_EQ(f.azimuths_rad, s.azimuths_rad);
  // Only the 255 bin reaches a floor of 250 (with no minimum range).
  EXPECT_EQ(cv::countNonZero(apply_scan_filter(s, k_strongest(3, 250, 0.0)).intensities), 1);
  // The input is not touched.
  EXPECT_EQ(s.intensities.at<uint8_t>(2, 199), 199);
  // none leaves the scan as it is.
  EXPECT_EQ(cv::norm(apply_scan_filter(s, {}).intensities, s.intensities, cv::NORM_INF), 0);
}

TEST(ScanFilter, WidensKeptBinsToTheSampleSpacing) {
  rall::core::PolarScan s = ramp_scan(2, 300);
  const rall::core::PolarScan f =
      apply_scan_filter(s, k_strongest(1, 0, 0.0), /*sample_spacing_m=*/0.5);
  // One kept bin (199), widened by floor(0.25 / 0.1) = 2 bins each side.
  for (int j = 197; j <= 201; ++j) EXPECT_EQ(f.intensities.at<uint8_t>(0, j), 199) << j;
  EXPECT_EQ(cv::countNonZero(f.intensities.row(0)), 5);
}

TEST(ScanFilter, ModelImagesOfARealScanKeepItsStrongestReturns) {
  RALL_REQUIRE_SHARED_DATA(png, "robotcar-sample/radar/1547131046353776.png");
  const rall::core::PolarScan scan = read_robotcar_scan(png);
  core::ModelConfig config = core::preset_config("quick");
  ModelScanImages raw(config, 0.25);
  config.scan_filter = k_strongest(12, 60, 2.5);
  ModelScanImages filtered(config, 0.25);
  const cv::Mat a = raw(scan), b = filtered(scan);
  ASSERT_EQ(b.type(), CV_32FC1);
  const double lit_raw = cv::countNonZero(a > 0.0) / static_cast<double>(a.total());
  const double lit = cv::countNonZero(b > 0.0) / static_cast<double>(b.total());
  EXPECT_GT(lit, 0.01);  // the strongest returns survive the conversion
  EXPECT_LT(lit, 0.5 * lit_raw);
}

TEST(ScanAugmentation, IsDeterministicPerKeyAndChangesTheScan) {
  const rall::core::PolarScan s = ramp_scan(400, 600);
  const rall::core::PolarScan a = augment_artefacts(s, 7), b = augment_artefacts(s, 7),
                              c = augment_artefacts(s, 8);
  EXPECT_EQ(cv::norm(a.intensities, b.intensities, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a.intensities, c.intensities, cv::NORM_L1), 0);
  EXPECT_GT(cv::norm(a.intensities, s.intensities, cv::NORM_L1), 0);
  EXPECT_EQ(a.intensities.size(), s.intensities.size());
}

TEST(ScanAugmentation, SimParametersStayInTheirDocumentedRanges) {
  const rall::sim::RadarSimParams base;
  const RandomizedSimRanges r;
  for (uint64_t key = 0; key < 50; ++key) {
    const rall::sim::RadarSimParams p = randomize_sim_params(base, key);
    EXPECT_GE(p.facet_sigma_db, r.facet_sigma_min_db);
    EXPECT_LE(p.facet_sigma_db, r.facet_sigma_max_db);
    EXPECT_GE(p.attenuation_ref_m, base.attenuation_ref_m * r.attenuation_ref_scale_min);
    EXPECT_LE(p.attenuation_ref_m, base.attenuation_ref_m * r.attenuation_ref_scale_max);
    EXPECT_LE(std::abs(p.gain_db - base.gain_db), r.gain_db);
    EXPECT_EQ(p.frame_period_s, base.frame_period_s);  // world and time keys stay
    EXPECT_EQ(p.traffic_per_km, base.traffic_per_km);
  }
  EXPECT_NE(randomize_sim_params(base, 1).facet_sigma_db,
            randomize_sim_params(base, 2).facet_sigma_db);
  EXPECT_THROW(augmentation_from_name("rotate"), std::invalid_argument);
  EXPECT_EQ(augmentation_from_name("both"), Augmentation::kBoth);
}

}  // namespace
}  // namespace rall::datasets
