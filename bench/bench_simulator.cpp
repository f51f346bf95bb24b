// The radar simulator: rendering one frame, and reading a simulated frame back (decode + polar
// to cartesian at 512 px), for both sensors, on a generated world. Single-threaded.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "demo_world.hpp"
#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "rall/sim/radar_simulator.hpp"

namespace {

using namespace rall::datasets;

rall::core::RadarSensor sensor_for(bool robotcar) {
  return robotcar ? rall::core::cts350x() : rall::core::cir204h();
}

void simulate_frames(benchmark::State& state, bool robotcar, rall::sim::SpeckleKernel speckle) {
  const rall::sim::GeneratedWorld& w = rall::bench::demo_world();
  rall::sim::RadarSimParams params;
  params.speckle_kernel = speckle;
  const rall::sim::SimWorld world(w.map, w.info, w.gt, params, 1);
  const rall::sim::RadarSimulator sim(world, sensor_for(robotcar), params, 1);
  int frame = 0;
  for (auto _ : state) {
    const int i = frame++ % static_cast<int>(w.gt.size());
    benchmark::DoNotOptimize(sim.render(i, w.gt[i], 0.25 * i, 0));
  }
  state.SetLabel("ms per frame; one thread");
}

void BM_SimulateFrame(benchmark::State& state, bool robotcar) {
  simulate_frames(state, robotcar, rall::sim::SpeckleKernel::kVectorised);
}
BENCHMARK_CAPTURE(BM_SimulateFrame, cts350x, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateFrame, cir204h, false)->Unit(benchmark::kMillisecond);

// The speckle drawn per bin through libm, as before 2026-12-18; the rest of the frame is the
// same code (and gives the same bytes) as BM_SimulateFrame.
void BM_SimulateFrame_Reference(benchmark::State& state, bool robotcar) {
  simulate_frames(state, robotcar, rall::sim::SpeckleKernel::kReference);
}
BENCHMARK_CAPTURE(BM_SimulateFrame_Reference, cts350x, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SimulateFrame_Reference, cir204h, false)->Unit(benchmark::kMillisecond);

void BM_ReadSimulatedFrame(benchmark::State& state, bool robotcar) {
  const rall::sim::GeneratedWorld& w = rall::bench::demo_world();
  const rall::sim::RadarSimParams params;
  const rall::sim::SimWorld world(w.map, w.info, w.gt, params, 1);
  const rall::sim::RadarSimulator sim(world, sensor_for(robotcar), params, 1);
  const auto path = std::filesystem::temp_directory_path() /
                    (robotcar ? "rall_bench_sim_robotcar.png" : "rall_bench_sim_mulran.png");
  const rall::core::PolarScan scan = sim.render(10, w.gt[10], 2.5, 0);
  if (robotcar)
    write_robotcar_scan(path, scan);
  else
    write_mulran_polar_png(path, scan);
  PolarToCartesian converter(CartesianGrid{512, 0.25, rall::core::Sampling::kBilinear, 0.0});
  for (auto _ : state) {
    const rall::core::PolarScan read =
        robotcar ? read_robotcar_scan(path) : read_mulran_polar_png(path);
    benchmark::DoNotOptimize(converter.convert(read));
  }
  state.SetLabel("decode + polar to cartesian 512 px at 0.25 m");
}
BENCHMARK_CAPTURE(BM_ReadSimulatedFrame, cts350x, true)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadSimulatedFrame, cir204h, false)->Unit(benchmark::kMillisecond);

}  // namespace
