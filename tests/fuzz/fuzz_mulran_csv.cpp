// MulRan radar ray CSV files (datasets/mulran_radar).
#include "fuzz_input.hpp"
#include "rall/datasets/mulran_radar.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace rall::datasets;
  const auto path = rall::fuzz::write_input(data, size, ".csv");
  rall::core::RadarSensor small =
      rall::core::cir204h();  // a 4-azimuth, 6-bin sensor, so short inputs reach the end
  small.azimuths = 4;
  small.bins = 6;
  rall::fuzz::refused_is_fine([&] { read_mulran_ray_csv(path, small); });
  rall::fuzz::refused_is_fine([&] { read_mulran_ray_csv(path, rall::core::cir204h()); });
  return 0;
}
