#include "rall/core/radar/polar_scan.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rall::core {
namespace {

RadarSensor make_sensor(const char* name, int azimuths, int bins, double range_res_m,
                        bool azimuth_ccw) {
  if (!std::isfinite(range_res_m) || range_res_m <= 0.0) {
    throw std::invalid_argument(std::string(name) + ": range resolution must be > 0 m, got " +
                                std::to_string(range_res_m));
  }
  RadarSensor sensor;
  sensor.name = name;
  sensor.azimuths = azimuths;
  sensor.bins = bins;
  sensor.range_res_m = range_res_m;
  sensor.max_range_m = bins * range_res_m;
  sensor.azimuth_ccw = azimuth_ccw;
  return sensor;
}

}  // namespace

RadarSensor cts350x(double range_res_m) {
  return make_sensor("cts350x", 400, 3768, range_res_m, false);
}

RadarSensor cir204h(double range_res_m) {
  return make_sensor("cir204h", 400, 3360, range_res_m, false);
}

double encoder_to_rad(int ticks, int encoder_size) {
  return static_cast<double>(ticks) / encoder_size * 2.0 * M_PI;
}

int first_azimuth_out_of_order(const std::vector<double>& azimuths_rad) {
  const auto& a = azimuths_rad;
  bool wrapped = false;
  for (std::size_t i = 1; i < a.size(); ++i) {
    if (a[i] >= a[i - 1]) {
      if (wrapped && a[i] > a.front()) return static_cast<int>(i);
      continue;
    }
    if (wrapped || a[i] > a.front()) return static_cast<int>(i);
    wrapped = true;
  }
  return -1;
}

}  // namespace rall::core
