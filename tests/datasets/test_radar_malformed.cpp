// Malformed radar input is refused with a message naming the file and what was expected.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>

#include "radar_fixtures.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/png_write.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/datasets/radar_file.hpp"
#include "rall/datasets/robotcar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall::datasets;
using rall::base::InputError;

// Runs `read`, which must throw InputError whose message contains every one of `needles`.
void expect_refused(const std::function<void()>& read, const std::vector<std::string>& needles) {
  try {
    read();
    ADD_FAILURE() << "accepted; expected an error mentioning " << needles.front();
  } catch (const InputError& e) {
    for (const std::string& needle : needles) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos)
          << "'" << e.what() << "' does not mention '" << needle << "'";
    }
  }
}

std::string ray_line(int64_t stamp_ns, int encoder, int bins = 3360) {
  std::ostringstream line;
  line << stamp_ns << ',' << encoder * 360.0 / 5600 << ',' << encoder << ",7";
  for (int j = 0; j < bins; ++j) line << ',' << (j % 50);
  return line.str() + "\n";
}

std::string ray_file(int lines, int bad_line = -1, int bad_bins = 3360) {
  std::string text;
  for (int i = 0; i < lines; ++i) {
    text += ray_line(1000 + 10 * i, 9 + 14 * i, i == bad_line ? bad_bins : 3360);
  }
  return text;
}

TEST(RadarMalformed, TruncatedPng) {
  RALL_REQUIRE_SHARED_DATA(scan, "robotcar-sample/radar/1547131046353776.png");
  rall::test::ScratchDir tmp;
  const std::vector<char> bytes = rall::test::read_bytes(scan);
  const auto cut = tmp / "cut.png";
  std::ofstream(cut, std::ios::binary).write(bytes.data(), bytes.size() / 2);
  expect_refused([&] { read_robotcar_scan(cut); }, {cut.string(), "truncated"});
  // Cut inside the header too.
  std::ofstream(cut, std::ios::binary).write(bytes.data(), 20);
  expect_refused([&] { read_robotcar_scan(cut); }, {cut.string(), "truncated"});
  expect_refused([&] { read_png_header(cut); }, {cut.string(), "truncated"});
}

TEST(RadarMalformed, NotAPng) {
  rall::test::ScratchDir tmp;
  rall::test::write_text(tmp / "text.png", "timestamp,azimuth\n1,2\n");
  expect_refused([&] { read_robotcar_scan(tmp / "text.png"); }, {"text.png", "not a PNG"});
  expect_refused([&] { read_mulran_polar_png(tmp / "text.png"); }, {"text.png", "not a PNG"});
  expect_refused([&] { read_robotcar_scan(tmp / "missing.png"); }, {"missing.png"});
}

TEST(RadarMalformed, WrongRowWidth) {
  rall::test::ScratchDir tmp;
  const auto path = tmp / "narrow.png";
  rall::core::write_png_atomically(path, rall::test::make_robotcar_raw(400, 3000, 1000, 625));
  expect_refused([&] { read_robotcar_scan(path); }, {"narrow.png", "3779", "400 x 3011"});
  expect_refused([&] { detect_radar_format(path); }, {"narrow.png", "3011 x 400"});
  expect_refused([&] { read_mulran_polar_png(path); }, {"narrow.png", "3360 rows"});
  rall::core::write_png_atomically(path, cv::Mat::zeros(400, 3779, CV_8UC3));
  expect_refused([&] { read_robotcar_scan(path); }, {"narrow.png", "8-bit single-channel"});
}

TEST(RadarMalformed, NonMonotonicTimestamps) {
  rall::test::ScratchDir tmp;
  cv::Mat raw = rall::test::make_robotcar_raw(400, 3768, 1547131046353776, 625);
  const cv::Mat row10 = raw.row(10).colRange(0, 8).clone();
  raw.row(11).colRange(0, 8).copyTo(raw.row(10).colRange(0, 8));
  row10.copyTo(raw.row(11).colRange(0, 8));
  const auto path = tmp / "swapped.png";
  rall::core::write_png_atomically(path, raw);
  expect_refused([&] { read_robotcar_scan(path); }, {"swapped.png", "row 11", "timestamp"});

  cv::Mat encoder = rall::test::make_robotcar_raw(400, 3768, 1547131046353776, 625);
  encoder.at<uint8_t>(5, 8) = 0xff;
  encoder.at<uint8_t>(5, 9) = 0xff;
  rall::core::write_png_atomically(path, encoder);
  expect_refused([&] { read_robotcar_scan(path); }, {"swapped.png", "row 5", "5600"});

  rall::test::write_text(tmp / "radar.timestamps", "100 1\n300 1\n200 1\n");
  expect_refused([&] { read_robotcar_timestamps(tmp / "radar.timestamps"); },
                 {"radar.timestamps:3", "does not increase"});
  rall::test::write_text(tmp / "radar.timestamps", "100 1\n300\n");
  expect_refused([&] { read_robotcar_timestamps(tmp / "radar.timestamps"); },
                 {"radar.timestamps:2", "two integers"});

  std::string ray = ray_file(400);
  const std::size_t line_5 = [&] {
    std::size_t at = 0;
    for (int k = 0; k < 5; ++k) at = ray.find('\n', at) + 1;
    return at;
  }();
  ray.replace(line_5, 4, "0999");  // line 6's stamp 1050 -> 0999..., earlier than line 5's
  rall::test::write_text(tmp / "ray.csv", ray);
  expect_refused([&] { read_mulran_ray_csv(tmp / "ray.csv"); }, {"ray.csv:6", "earlier"});
}

TEST(RadarMalformed, CsvWithMissingColumns) {
  rall::test::ScratchDir tmp;
  rall::test::write_text(tmp / "odo.csv",
                         "source_timestamp,destination_timestamp,x,y,z,roll,pitch,yaw\n"
                         "2,1,0.1,0,0,0,0,0\n");
  expect_refused([&] { read_robotcar_radar_odometry(tmp / "odo.csv"); },
                 {"odo.csv:1", "source_radar_timestamp", "destination_radar_timestamp"});
  rall::test::write_text(tmp / "odo.csv",
                         "x,y,yaw,source_radar_timestamp,destination_radar_timestamp\n"
                         "0.1,0,0,2,1\n"
                         "0.1,0,2,1\n");
  expect_refused([&] { read_robotcar_radar_odometry(tmp / "odo.csv"); },
                 {"odo.csv:3", "expected 5"});
  rall::test::write_text(tmp / "odo.csv",
                         "x,y,yaw,source_radar_timestamp,destination_radar_timestamp\n"
                         "0.1,zero,0,2,1\n");
  expect_refused([&] { read_robotcar_radar_odometry(tmp / "odo.csv"); }, {"odo.csv:2", "numbers"});

  rall::test::write_text(tmp / "ray.csv", ray_file(400, 17, 3000));
  expect_refused([&] { read_mulran_ray_csv(tmp / "ray.csv"); }, {"ray.csv:18", "3364", "3004"});
  rall::test::write_text(tmp / "ray.csv", ray_file(399));
  expect_refused([&] { read_mulran_ray_csv(tmp / "ray.csv"); }, {"ray.csv", "400", "399"});
  std::string ray = ray_file(400);
  ray.replace(ray.find(",23,", ray.find('\n')), 4, ",24,");  // encoder disagrees with azimuth_deg
  rall::test::write_text(tmp / "ray.csv", ray);
  expect_refused([&] { read_mulran_ray_csv(tmp / "ray.csv"); }, {"ray.csv:2", "disagrees"});
}

TEST(RadarMalformed, EmptyFolder) {
  rall::test::ScratchDir tmp;
  expect_refused([&] { list_robotcar_scans(tmp.path()); }, {tmp.path().string(), "no radar scans"});
  expect_refused([&] { list_robotcar_scans(tmp / "absent"); }, {"absent", "not a folder"});
  rall::test::write_text(tmp / "notes.png", "x");
  expect_refused([&] { list_robotcar_scans(tmp.path()); }, {"notes.png", "not a timestamp"});
  rall::test::write_text(tmp / "empty.timestamps", "");
  expect_refused([&] { read_robotcar_timestamps(tmp / "empty.timestamps"); },
                 {"empty.timestamps", "no timestamps"});
}

TEST(RadarMalformed, FormatNamesAreChecked) {
  EXPECT_EQ(parse_radar_format("robotcar"), RadarFormat::kRobotCar);
  EXPECT_EQ(parse_radar_format("mulran-polar"), RadarFormat::kMulRanPolar);
  EXPECT_EQ(parse_radar_format("mulran-ray"), RadarFormat::kMulRanRay);
  EXPECT_THROW(parse_radar_format("oxford"), std::invalid_argument);
  for (RadarFormat f :
       {RadarFormat::kRobotCar, RadarFormat::kMulRanPolar, RadarFormat::kMulRanRay}) {
    EXPECT_EQ(parse_radar_format(radar_format_name(f)), f);
  }
}

}  // namespace
