#pragma once
// Helpers for the dataset tests: a per-test scratch folder and synthetic radar files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "rall/core/radar/polar_scan.hpp"

namespace rall::test {

// A fresh folder under the system temp dir, named after the running test and process, removed
// at the end.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() /
            ("rall_datasets_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline std::vector<char> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A RobotCar-layout polar image: per row an int64 LE timestamp, a uint16 LE encoder count,
// the valid byte, then `bins` zero bins.
inline cv::Mat make_robotcar_raw(int rows, int bins, int64_t first_stamp_us, int64_t step_us,
                                 int first_encoder = 13, int encoder_step = 14) {
  cv::Mat raw(rows, 11 + bins, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < rows; ++i) {
    uint8_t* row = raw.ptr<uint8_t>(i);
    const uint64_t stamp = static_cast<uint64_t>(first_stamp_us + i * step_us);
    for (int k = 0; k < 8; ++k) row[k] = static_cast<uint8_t>(stamp >> (8 * k));
    const int encoder = first_encoder + i * encoder_step;
    row[8] = static_cast<uint8_t>(encoder & 0xff);
    row[9] = static_cast<uint8_t>(encoder >> 8);
    row[10] = 255;
  }
  return raw;
}

// A polar scan with `rows` uniform azimuths i / rows * 2 pi and all-zero intensities.
inline core::PolarScan make_uniform_scan(int rows, int bins, double range_res_m,
                                         bool azimuth_ccw = false) {
  core::PolarScan scan;
  scan.intensities = cv::Mat::zeros(rows, bins, CV_8UC1);
  scan.range_res_m = range_res_m;
  scan.azimuth_ccw = azimuth_ccw;
  scan.valid.assign(rows, 1);
  for (int i = 0; i < rows; ++i) scan.azimuths_rad.push_back(2.0 * M_PI * i / rows);
  return scan;
}

}  // namespace rall::test
