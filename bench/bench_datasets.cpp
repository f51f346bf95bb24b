// One real radar frame decoded and converted to a 512 px cartesian image at 0.25 m/px with the
// cached lookup: the per-frame cost a 4 Hz radar (250 ms per sweep) must stay well ahead of.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/png_file.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/radar_file.hpp"

namespace {

using namespace rall::datasets;

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("RALL_DATA_DIR")) return env;
  return RALL_SHARED_DATA_DIR;
}

std::filesystem::path robotcar_scan() {
  return data_dir() / "robotcar-sample/radar/1547131046353776.png";
}
std::filesystem::path mulran_ray() {
  return data_dir() / "mulran-sample/ray/1564718976161407002.csv";
}

// The MulRan polar layout, built once from the ray sample (no polar PNG is published with it).
std::filesystem::path mulran_polar() {
  static const std::filesystem::path path = [] {
    const auto out = std::filesystem::temp_directory_path() / "rall_bench_1564718976161407002.png";
    if (std::filesystem::exists(mulran_ray()))
      write_mulran_polar_png(out, read_mulran_ray_csv(mulran_ray()));
    return out;
  }();
  return path;
}

CartesianGrid bench_grid(rall::core::Sampling sampling = rall::core::Sampling::kBilinear) {
  CartesianGrid grid;
  grid.size_px = 512;
  grid.res_m = 0.25;
  grid.sampling = sampling;
  return grid;
}

void BM_ReadRadarFrame(benchmark::State& state, RadarFormat format) {
  const std::filesystem::path path = format == RadarFormat::kRobotCar    ? robotcar_scan()
                                     : format == RadarFormat::kMulRanRay ? mulran_ray()
                                                                         : mulran_polar();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("reference data not found: " + path.string()).c_str());
    return;
  }
  const rall::core::RadarSensor sensor = default_sensor(format);
  PolarToCartesian converter(bench_grid());
  for (auto _ : state) {
    const rall::core::PolarScan scan = read_radar_scan(path, format, sensor);
    benchmark::DoNotOptimize(converter.convert(scan));
  }
}
BENCHMARK_CAPTURE(BM_ReadRadarFrame, robotcar, RadarFormat::kRobotCar)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadRadarFrame, mulran, RadarFormat::kMulRanRay)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadRadarFrame, mulran_polar, RadarFormat::kMulRanPolar)
    ->Unit(benchmark::kMillisecond);

// The PNG decode alone, OpenCV's (libpng + zlib) as the reference beside the default path.
void BM_DecodePng(benchmark::State& state, RadarFormat format, PngDecoder decoder) {
  const std::filesystem::path path =
      format == RadarFormat::kRobotCar ? robotcar_scan() : mulran_polar();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("reference data not found: " + path.string()).c_str());
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(read_png(path, decoder));
}
BENCHMARK_CAPTURE(BM_DecodePng, robotcar_reference, RadarFormat::kRobotCar, PngDecoder::kOpenCv)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DecodePng, robotcar, RadarFormat::kRobotCar, PngDecoder::kLibdeflate)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DecodePng, mulran_polar_reference, RadarFormat::kMulRanPolar,
                  PngDecoder::kOpenCv)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DecodePng, mulran_polar, RadarFormat::kMulRanPolar, PngDecoder::kLibdeflate)
    ->Unit(benchmark::kMillisecond);

// The conversion alone: with the cached lookup (a stream of frames), with frames whose encoder
// azimuths alternate (the remap tables are rebuilt each frame), and built per call.
enum class Lookup { kCached, kChangingAzimuths, kPerCall };

void BM_PolarToCartesian(benchmark::State& state, Lookup lookup, rall::core::Sampling sampling) {
  if (!std::filesystem::exists(robotcar_scan())) {
    state.SkipWithError("reference data not found: robotcar-sample");
    return;
  }
  const rall::core::PolarScan scan =
      read_radar_scan(robotcar_scan(), RadarFormat::kRobotCar, rall::core::cts350x());
  rall::core::PolarScan shifted = scan;  // one encoder tick later (the last row wraps to 0)
  for (double& a : shifted.azimuths_rad) a = std::fmod(a + 2.0 * M_PI / 5600, 2.0 * M_PI);
  PolarToCartesian converter(bench_grid(sampling));
  bool odd = false;
  for (auto _ : state) {
    if (lookup == Lookup::kPerCall) {
      benchmark::DoNotOptimize(polar_to_cartesian(scan, bench_grid(sampling)));
    } else {
      odd = lookup == Lookup::kChangingAzimuths && !odd;
      benchmark::DoNotOptimize(converter.convert(odd ? shifted : scan));
    }
  }
}
BENCHMARK_CAPTURE(BM_PolarToCartesian, cached_bilinear, Lookup::kCached,
                  rall::core::Sampling::kBilinear)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolarToCartesian, cached_nearest, Lookup::kCached,
                  rall::core::Sampling::kNearest)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolarToCartesian, changing_azimuths_bilinear, Lookup::kChangingAzimuths,
                  rall::core::Sampling::kBilinear)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PolarToCartesian, per_call_bilinear, Lookup::kPerCall,
                  rall::core::Sampling::kBilinear)
    ->Unit(benchmark::kMillisecond);

}  // namespace
