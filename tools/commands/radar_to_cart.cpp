#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "rall/core/png_write.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/radar_file.hpp"

namespace rall::tools {

namespace {

core::Sampling parse_sampling(const std::string& name) {
  if (name == "bilinear") return core::Sampling::kBilinear;
  if (name == "nearest") return core::Sampling::kNearest;
  throw std::invalid_argument("unknown sampling '" + name + "' (expected bilinear or nearest)");
}

core::RadarSensor sensor_for(datasets::RadarFormat format, double range_res_m) {
  if (range_res_m <= 0.0) return datasets::default_sensor(format);
  return format == datasets::RadarFormat::kRobotCar ? core::cts350x(range_res_m)
                                                    : core::cir204h(range_res_m);
}

}  // namespace

int run_radar_to_cart(const RadarToCartArgs& args) {
  const datasets::RadarFormat format = args.format.empty()
                                           ? datasets::detect_radar_format(args.input)
                                           : datasets::parse_radar_format(args.format);
  const core::RadarSensor sensor = sensor_for(format, args.range_res);
  const core::PolarScan scan = datasets::read_radar_scan(args.input, format, sensor);

  datasets::CartesianGrid grid;
  grid.size_px = args.size;
  grid.res_m = args.res;
  grid.sampling = parse_sampling(args.sampling);
  cv::Mat image = datasets::polar_to_cartesian(scan, grid);
  if (args.gain != 1.0) image.convertTo(image, CV_8UC1, args.gain);
  core::write_png_atomically(args.out, image);

  std::cout << "rall radar-to-cart: " << datasets::radar_format_name(format) << " scan "
            << scan.stamp_ns << " ns, " << scan.azimuth_count() << " azimuths x "
            << scan.bin_count() << " bins at " << scan.range_res_m << " m -> " << grid.size_px
            << " x " << grid.size_px << " px at " << grid.res_m << " m/px (" << args.sampling
            << (args.gain != 1.0 ? ", gain " + std::to_string(args.gain) : std::string())
            << "): " << args.out << "\n";
  return 0;
}

}  // namespace rall::tools
