#include "rall/datasets/robotcar_radar.hpp"
#include "rall/core/png_write.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include "rall/base/input_error.hpp"
#include "rall/datasets/png_file.hpp"

namespace rall::datasets {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line,
                       const std::string& what) {
  base::throw_input_error(path.string(), line, what);
}

int64_t read_le_int64(const uint8_t* p) {
  uint64_t v = 0;
  for (int k = 7; k >= 0; --k) v = (v << 8) | p[k];
  return static_cast<int64_t>(v);
}

int read_le_uint16(const uint8_t* p) {
  return p[0] | (p[1] << 8);
}

bool parse_int64(const std::string& text, int64_t& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

void write_le(uint8_t* p, uint64_t value, int bytes) {
  for (int k = 0; k < bytes; ++k) p[k] = static_cast<uint8_t>(value >> (8 * k));
}

}  // namespace

void write_robotcar_scan(const std::filesystem::path& png, const core::PolarScan& scan,
                         int encoder_size) {
  const int rows = scan.azimuth_count();
  if (scan.intensities.type() != CV_8UC1 || static_cast<int>(scan.azimuths_rad.size()) != rows ||
      (!scan.azimuth_stamps_ns.empty() &&
       static_cast<int>(scan.azimuth_stamps_ns.size()) != rows) ||
      (!scan.valid.empty() && static_cast<int>(scan.valid.size()) != rows))
    throw std::invalid_argument("write_robotcar_scan: " + png.string() +
                                ": per-row azimuths, stamps and flags must match the rows of an "
                                "8-bit scan");
  cv::Mat raw(rows, kRobotCarMetaBytes + scan.bin_count(), CV_8UC1);
  for (int i = 0; i < rows; ++i) {
    uint8_t* row = raw.ptr<uint8_t>(i);
    const int64_t stamp_ns =
        scan.azimuth_stamps_ns.empty() ? scan.stamp_ns : scan.azimuth_stamps_ns[i];
    write_le(row, static_cast<uint64_t>(stamp_ns / 1000), 8);
    const long ticks =
        std::lround(scan.azimuths_rad[i] / (2.0 * M_PI) * encoder_size) % encoder_size;
    write_le(row + 8, static_cast<uint64_t>(ticks), 2);
    row[10] = scan.valid.empty() || scan.valid[i] ? 255 : 0;
    std::copy(scan.intensities.ptr<uint8_t>(i), scan.intensities.ptr<uint8_t>(i) + scan.bin_count(),
              row + kRobotCarMetaBytes);
  }
  core::write_png_atomically(png, raw);
}

core::PolarScan read_robotcar_scan(const std::filesystem::path& png,
                                   const core::RadarSensor& sensor) {
  const cv::Mat raw = read_png(png);
  if (raw.type() != CV_8UC1) {
    fail(png, 0,
         "expected an 8-bit single-channel PNG (RobotCar polar scan), got " +
             std::to_string(raw.channels()) + " channel(s) of depth code " +
             std::to_string(raw.depth()));
  }
  const int width = kRobotCarMetaBytes + sensor.bins;
  if (raw.cols != width || raw.rows != sensor.azimuths) {
    fail(png, 0,
         "expected " + std::to_string(sensor.azimuths) + " rows x " + std::to_string(width) +
             " columns (" + std::to_string(kRobotCarMetaBytes) + " metadata bytes + " +
             std::to_string(sensor.bins) + " " + sensor.name + " bins), got " +
             std::to_string(raw.rows) + " x " + std::to_string(raw.cols));
  }

  core::PolarScan scan;
  scan.range_res_m = sensor.range_res_m;
  scan.azimuth_ccw = sensor.azimuth_ccw;
  scan.azimuth_stamps_ns.resize(raw.rows);
  scan.azimuths_rad.resize(raw.rows);
  scan.valid.resize(raw.rows);
  for (int i = 0; i < raw.rows; ++i) {
    const uint8_t* row = raw.ptr<uint8_t>(i);
    const int64_t stamp_us = read_le_int64(row);
    const int encoder = read_le_uint16(row + 8);
    if (encoder >= sensor.encoder_size) {
      fail(png, 0,
           "row " + std::to_string(i) + ": encoder count " + std::to_string(encoder) +
               " is not below " + std::to_string(sensor.encoder_size));
    }
    if (i > 0 && stamp_us * 1000 < scan.azimuth_stamps_ns[i - 1]) {
      fail(png, 0,
           "row " + std::to_string(i) + ": azimuth timestamp " + std::to_string(stamp_us) +
               " us is earlier than the previous row's (timestamps must not decrease)");
    }
    scan.azimuth_stamps_ns[i] = stamp_us * 1000;
    scan.azimuths_rad[i] = core::encoder_to_rad(encoder, sensor.encoder_size);
    scan.valid[i] = row[10] == 255 ? 1 : 0;
  }
  if (const int bad = core::first_azimuth_out_of_order(scan.azimuths_rad); bad >= 0) {
    fail(png, 0,
         "row " + std::to_string(bad) + ": encoder azimuths must increase once around the circle");
  }
  scan.stamp_ns = scan.azimuth_stamps_ns.front();
  scan.intensities = raw.colRange(kRobotCarMetaBytes, width).clone();
  return scan;
}

std::vector<RobotCarStamp> read_robotcar_timestamps(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open (expected '<timestamp_us> <flag>' per line)");
  std::vector<RobotCarStamp> stamps;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::size_t space = line.find_first_of(" \t");
    const std::size_t second = line.find_first_not_of(" \t", space);
    RobotCarStamp stamp;
    int64_t flag = 0;
    if (space == std::string::npos || second == std::string::npos ||
        !parse_int64(line.substr(0, space), stamp.stamp_us) ||
        !parse_int64(line.substr(second, line.find_last_not_of(" \t") + 1 - second), flag)) {
      fail(path, number, "expected two integers '<timestamp_us> <flag>', got '" + line + "'");
    }
    if (!stamps.empty() && stamp.stamp_us <= stamps.back().stamp_us) {
      fail(path, number,
           "timestamp " + std::to_string(stamp.stamp_us) +
               " does not increase on the previous line's " +
               std::to_string(stamps.back().stamp_us));
    }
    stamp.flag = static_cast<int>(flag);
    stamps.push_back(stamp);
  }
  if (stamps.empty()) fail(path, 0, "no timestamps (expected '<timestamp_us> <flag>' per line)");
  return stamps;
}

std::vector<RobotCarScanFile> list_robotcar_scans(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) {
    fail(folder, 0, "not a folder (expected RobotCar radar scans <timestamp_us>.png)");
  }
  std::vector<RobotCarScanFile> scans;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".png") continue;
    RobotCarScanFile scan;
    if (!parse_int64(entry.path().stem().string(), scan.stamp_us)) {
      fail(entry.path(), 0, "the file name is not a timestamp (expected <timestamp_us>.png)");
    }
    scan.path = entry.path();
    scans.push_back(scan);
  }
  if (scans.empty()) fail(folder, 0, "no radar scans (expected <timestamp_us>.png files)");
  std::sort(scans.begin(), scans.end(), [](const RobotCarScanFile& a, const RobotCarScanFile& b) {
    return a.stamp_us < b.stamp_us;
  });
  return scans;
}

}  // namespace rall::datasets
