#include "rall/datasets/radar_file.hpp"

#include <stdexcept>

#include "rall/base/input_error.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/datasets/robotcar_radar.hpp"

namespace rall::datasets {

RadarFormat parse_radar_format(const std::string& name) {
  if (name == "robotcar") return RadarFormat::kRobotCar;
  if (name == "mulran-polar") return RadarFormat::kMulRanPolar;
  if (name == "mulran-ray") return RadarFormat::kMulRanRay;
  throw std::invalid_argument("unknown radar format '" + name +
                              "' (expected robotcar, mulran-polar or mulran-ray)");
}

std::string radar_format_name(RadarFormat format) {
  switch (format) {
    case RadarFormat::kRobotCar:
      return "robotcar";
    case RadarFormat::kMulRanPolar:
      return "mulran-polar";
    case RadarFormat::kMulRanRay:
      return "mulran-ray";
  }
  return "unknown";
}

RadarFormat detect_radar_format(const std::filesystem::path& path) {
  if (path.extension() == ".csv") return RadarFormat::kMulRanRay;
  const PngHeader header = read_png_header(path);
  const core::RadarSensor robotcar = core::cts350x();
  const core::RadarSensor mulran = core::cir204h();
  if (header.width == kRobotCarMetaBytes + robotcar.bins) return RadarFormat::kRobotCar;
  if (header.width == mulran.azimuths && header.height == mulran.bins) {
    return RadarFormat::kMulRanPolar;
  }
  base::throw_input_error(path.string(), 0,
                          "cannot tell the radar format of a " + std::to_string(header.width) +
                              " x " + std::to_string(header.height) + " PNG (expected " +
                              std::to_string(kRobotCarMetaBytes + robotcar.bins) +
                              " wide for RobotCar or " + std::to_string(mulran.azimuths) + " x " +
                              std::to_string(mulran.bins) +
                              " for a MulRan polar image); give the format explicitly");
}

core::RadarSensor default_sensor(RadarFormat format) {
  return format == RadarFormat::kRobotCar ? core::cts350x() : core::cir204h();
}

core::PolarScan read_radar_scan(const std::filesystem::path& path, RadarFormat format,
                                const core::RadarSensor& sensor) {
  switch (format) {
    case RadarFormat::kRobotCar:
      return read_robotcar_scan(path, sensor);
    case RadarFormat::kMulRanPolar:
      return read_mulran_polar_png(path, sensor);
    case RadarFormat::kMulRanRay:
      return read_mulran_ray_csv(path, sensor);
  }
  throw std::invalid_argument("read_radar_scan: unknown format");
}

}  // namespace rall::datasets
