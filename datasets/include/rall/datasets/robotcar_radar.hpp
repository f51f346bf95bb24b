#pragma once
// Oxford Radar RobotCar radar files (layout from the dataset's SDK, python/radar.py):
//
//   radar/<timestamp_us>.png  8-bit gray, one row per azimuth, 11 + bins columns:
//     bytes 0..7   int64 little-endian timestamp of the azimuth [us since the UNIX epoch]
//     bytes 8..9   uint16 little-endian encoder count; azimuth = count / 5600 * 2 pi
//     byte  10     255 = a sensor reading, 0 = interpolated from its neighbours
//     bytes 11..   the range bins
//   radar.timestamps           "<timestamp_us> <flag>" per line, one line per scan
//
// A scan's file is named by the timestamp of its first azimuth.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "rall/core/radar/polar_scan.hpp"

namespace rall::datasets {

constexpr int kRobotCarMetaBytes = 11;

// Throws base::InputError naming the file when it is not a complete 8-bit gray PNG, its
// size is not sensor.azimuths x (11 + sensor.bins), an encoder count is >= encoder_size, or
// the azimuth timestamps decrease.
core::PolarScan read_robotcar_scan(const std::filesystem::path& png,
                                   const core::RadarSensor& sensor = core::cts350x());

// Writes a scan in the same layout, atomically: per row the azimuth's timestamp (us; from
// azimuth_stamps_ns, or stamp_ns for every row when there are none), its encoder count
// (round(azimuth / 2 pi * encoder_size)), 255 or 0 from `valid` (255 when empty), then the bins.
// Throws std::invalid_argument when the per-row vectors do not match the rows.
void write_robotcar_scan(const std::filesystem::path& png, const core::PolarScan& scan,
                         int encoder_size = 5600);

struct RobotCarStamp {
  int64_t stamp_us = 0;
  int flag = 0;  // the second column (1 throughout the sample)
};

// Two integer columns per line, timestamps strictly increasing; an empty file is an error.
std::vector<RobotCarStamp> read_robotcar_timestamps(const std::filesystem::path& path);

struct RobotCarScanFile {
  int64_t stamp_us = 0;
  std::filesystem::path path;
};

// The <timestamp_us>.png files of a radar folder, in time order. Throws base::InputError
// naming the folder when it is missing or holds no scan, or naming a .png whose name is not
// a timestamp.
std::vector<RobotCarScanFile> list_robotcar_scans(const std::filesystem::path& folder);

}  // namespace rall::datasets
