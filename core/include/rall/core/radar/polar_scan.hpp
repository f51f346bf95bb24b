#pragma once
// One sweep of a rotating (Navtech) radar in polar form, and the two sensors of the paper.
//
// Conventions (see datasets/README.md for the evidence; the readers and the simulator fill it, the
// odometry reads it):
// - Row i of `intensities` is one azimuth; column j is range bin j, whose centre lies at
//   (j + 0.5) * range_res_m from the sensor (the Oxford SDK's convention).
// - azimuths_rad[i] in [0, 2*pi) is measured from the body's forward axis (+x), increasing
//   clockwise seen from above (towards body right) unless azimuth_ccw is true.
// - Timestamps are nanoseconds since the UNIX epoch for every dataset (RobotCar's
//   microseconds are multiplied by 1000).
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rall::core {

struct PolarScan {
  int64_t stamp_ns = 0;  // the stamp the file is named by (RobotCar: first azimuth, MulRan: last)
  std::vector<int64_t> azimuth_stamps_ns;  // one per row, or empty where the format has none
  std::vector<double> azimuths_rad;        // one per row
  std::vector<uint8_t> valid;              // one per row: 1 = sensor reading, 0 = interpolated
  cv::Mat intensities;                     // CV_8UC1, rows = azimuths, cols = range bins
  double range_res_m = 0.0;
  bool azimuth_ccw = false;

  int azimuth_count() const { return intensities.rows; }
  int bin_count() const { return intensities.cols; }
};

struct RadarSensor {
  std::string name;
  int azimuths = 0;          // rows per sweep
  int bins = 0;              // range bins per azimuth
  double range_res_m = 0.0;  // metres per bin
  double max_range_m = 0.0;  // bins * range_res_m: the far edge of the last bin
  bool azimuth_ccw = false;  // see the header comment
  int encoder_size = 5600;   // encoder ticks per revolution
};

// Oxford Radar RobotCar, Navtech CTS350-X. The dataset documentation gives 4.38 cm per bin,
// the dataset's SDK (python/radar.py) uses 0.0432 m; the SDK's value is the default.
RadarSensor cts350x(double range_res_m = 0.0432);
// MulRan, Navtech CIR204-H: 3360 bins, 0.05952 m per bin (the value MulRan radar loaders
// use; 200 m / 3360 bins).
RadarSensor cir204h(double range_res_m = 0.05952);

// Encoder ticks to radians: ticks / encoder_size * 2 pi.
double encoder_to_rad(int ticks, int encoder_size);

// Azimuths must run once around the circle without going back: non-decreasing, except for one
// wrap from near 2 pi to near 0 after which they stay below the first. Returns the first row
// that breaks this, or -1 when the order is fine.
int first_azimuth_out_of_order(const std::vector<double>& azimuths_rad);

}  // namespace rall::core
