#pragma once
// One radar scan file of any supported format, by name or detected from the file.
#include <filesystem>
#include <string>

#include "rall/core/radar/polar_scan.hpp"

namespace rall::datasets {

enum class RadarFormat { kRobotCar, kMulRanPolar, kMulRanRay };

// "robotcar" | "mulran-polar" | "mulran-ray"; throws std::invalid_argument otherwise.
RadarFormat parse_radar_format(const std::string& name);
std::string radar_format_name(RadarFormat format);

// A .csv file is a MulRan ray file; a PNG 11 + 3768 px wide is a RobotCar scan; a PNG 400 px
// wide and 3360 px high is a MulRan polar image. Throws base::InputError naming the file
// and its size otherwise.
RadarFormat detect_radar_format(const std::filesystem::path& path);

// core::cts350x() for RobotCar, core::cir204h() for both MulRan formats.
core::RadarSensor default_sensor(RadarFormat format);

core::PolarScan read_radar_scan(const std::filesystem::path& path, RadarFormat format,
                                const core::RadarSensor& sensor);

}  // namespace rall::datasets
