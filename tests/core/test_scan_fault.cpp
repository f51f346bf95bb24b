// Injected sensor faults (scan_fault.hpp): the spec's grammar and its errors, the frames a run
// allows, and what blank and noise do to a sweep.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "rall/core/tracking/scan_fault.hpp"

using namespace rall::core;

TEST(ScanFault, ParsesKindAndHalfOpenFramesAndSaysWhatIsWrong) {
  const ScanFault f = parse_scan_fault("noise:100:120");
  EXPECT_EQ(f.kind, FaultKind::kNoise);
  EXPECT_EQ(f.first, 100);
  EXPECT_EQ(f.end, 120);
  EXPECT_EQ(to_string(f), "noise:100:120");
  EXPECT_EQ(parse_scan_fault("drop:5:6").kind, FaultKind::kDrop);
  for (const char* bad : {"blank", "blank:1", "blank:1:2:3", "fog:1:2", "blank:a:2", "blank:3:3",
                          "blank:4:2", "blank:1:2x", ""})
    EXPECT_THROW(parse_scan_fault(bad), std::invalid_argument) << bad;
  try {
    parse_scan_fault("fog:1:2");
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("blank|noise|drop"), std::string::npos) << e.what();
  }
}

TEST(ScanFault, FaultsMustLieInTheRunAfterItsFirstFrame) {
  const std::vector<ScanFault> faults = {parse_scan_fault("blank:10:20"),
                                         parse_scan_fault("drop:15:30")};
  EXPECT_NO_THROW(check_faults(faults, 0, 30));
  EXPECT_THROW(check_faults(faults, 0, 29), std::invalid_argument);
  EXPECT_THROW(check_faults(faults, 10, 40), std::invalid_argument);  // the first frame
  EXPECT_EQ(fault_at(faults, 9), nullptr);
  EXPECT_EQ(fault_at(faults, 15)->kind, FaultKind::kBlank);  // the first listed wins
  EXPECT_EQ(fault_at(faults, 20)->kind, FaultKind::kDrop);
  EXPECT_EQ(fault_at(faults, 30), nullptr);
}

TEST(ScanFault, BlankZeroesAndNoiseShufflesTheSweepsOwnBinsDeterministically) {
  PolarScan scan;
  scan.intensities = cv::Mat(40, 300, CV_8UC1);
  cv::randu(scan.intensities, 0, 256);
  scan.intensities.rowRange(0, 20).setTo(0);  // structure: half the sweep is empty
  const cv::Mat original = scan.intensities.clone();
  PolarScan noisy = scan;
  noisy.intensities = original.clone();
  apply_fault(FaultKind::kNoise, noisy, 7, 12);
  std::vector<uint8_t> a(original.begin<uint8_t>(), original.end<uint8_t>());
  std::vector<uint8_t> b(noisy.intensities.begin<uint8_t>(), noisy.intensities.end<uint8_t>());
  EXPECT_NE(a, b);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);  // the same intensity distribution
  EXPECT_GT(cv::countNonZero(noisy.intensities.rowRange(0, 20)), 1000);  // the structure is gone
  PolarScan again = scan;
  again.intensities = original.clone();
  apply_fault(FaultKind::kNoise, again, 7, 12);
  EXPECT_EQ(cv::norm(again.intensities, noisy.intensities, cv::NORM_INF), 0.0);
  again.intensities = original.clone();
  apply_fault(FaultKind::kNoise, again, 7, 13);  // another frame, another draw
  EXPECT_GT(cv::norm(again.intensities, noisy.intensities, cv::NORM_INF), 0.0);
  PolarScan blank = scan;
  blank.intensities = original.clone();
  apply_fault(FaultKind::kBlank, blank, 7, 12);
  EXPECT_EQ(cv::countNonZero(blank.intensities), 0);
  PolarScan dropped = scan;
  dropped.intensities = original.clone();
  apply_fault(FaultKind::kDrop, dropped, 7, 12);
  EXPECT_EQ(cv::norm(dropped.intensities, original, cv::NORM_INF), 0.0);
}
