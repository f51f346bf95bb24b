// ICP radar odometry on the eleven real RobotCar sample scans, one thread: salient points of one
// sweep, one ICP between consecutive sweeps, and the whole per-frame step of RadarOdometry (in
// steady state, and the first step with its search over forward starts). Decoding the PNGs is
// not counted (bench_datasets.cpp measures it).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "rall/core/odometry/icp.hpp"
#include "rall/core/odometry/radar_features.hpp"
#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"

namespace {

using namespace rall;

std::filesystem::path radar_dir() {
  const char* env = std::getenv("RALL_DATA_DIR");
  return std::filesystem::path(env != nullptr ? env : RALL_SHARED_DATA_DIR) /
         "robotcar-sample/radar";
}

const std::vector<core::PolarScan>& scans() {
  static const std::vector<core::PolarScan> loaded = [] {
    std::vector<core::PolarScan> s;
    if (!std::filesystem::exists(radar_dir())) return s;
    for (const auto& f : datasets::list_robotcar_scans(radar_dir()))
      s.push_back(datasets::read_robotcar_scan(f.path));
    return s;
  }();
  return loaded;
}

bool have_data(benchmark::State& state) {
  if (scans().size() >= 3) return true;
  state.SkipWithError(("reference data not found: " + radar_dir().string()).c_str());
  return false;
}

void BM_RadarFeatures(benchmark::State& state) {
  if (!have_data(state)) return;
  const core::RadarFeatureParams params;
  std::size_t i = 0, points = 0;
  for (auto _ : state) {
    const auto f = core::extract_radar_features(scans()[i], params);
    points += f.points.size();
    benchmark::DoNotOptimize(f.points.data());
    i = (i + 1) % scans().size();
  }
  state.counters["points"] = double(points) / double(state.iterations());
}
BENCHMARK(BM_RadarFeatures)->Unit(benchmark::kMillisecond);

// Target (k-d tree and normals) built from sweep k, sweep k + 1 aligned to it from the previous
// pair's estimate: what one scan-to-scan step costs after feature extraction.
void BM_IcpPair(benchmark::State& state) {
  if (!have_data(state)) return;
  const core::IcpParams params;
  std::vector<std::vector<Eigen::Vector2d>> points;
  for (const auto& s : scans()) points.push_back(core::extract_radar_features(s).points);
  std::vector<core::Pose2> estimate(points.size() - 1);
  estimate[0] =
      core::align(core::IcpTarget(points[0], params), points[1], {2.0, 0.0, 0.0}).transform;
  for (std::size_t k = 1; k + 1 < points.size(); ++k)
    estimate[k] =
        core::align(core::IcpTarget(points[k], params), points[k + 1], estimate[k - 1]).transform;
  std::size_t k = 1;
  int iterations = 0;
  for (auto _ : state) {
    const core::IcpTarget target(points[k], params);
    const auto r = core::align(target, points[k + 1], estimate[k - 1], params);
    iterations += r.iterations;
    benchmark::DoNotOptimize(r.transform);
    k = k + 2 < points.size() ? k + 1 : 1;
  }
  state.counters["icp_iterations"] = double(iterations) / double(state.iterations());
}
BENCHMARK(BM_IcpPair)->Unit(benchmark::kMillisecond);

// RadarOdometry::process per frame. steady: frames 2.. of the sample (constant-velocity start);
// first_step: frame 1, which searches forward starts. Restarts are not timed.
void BM_OdometryStep(benchmark::State& state, bool first_step) {
  if (!have_data(state)) return;
  core::RadarOdometry odometry;
  std::size_t next = 0;
  for (auto _ : state) {
    const std::size_t end = first_step ? 2 : scans().size();
    if (next == 0 || next >= end) {
      state.PauseTiming();
      odometry.reset();
      odometry.process(scans()[0]);
      if (!first_step) odometry.process(scans()[1]);
      next = first_step ? 1 : 2;
      state.ResumeTiming();
    }
    benchmark::DoNotOptimize(odometry.process(scans()[next++]));
  }
}
BENCHMARK_CAPTURE(BM_OdometryStep, steady, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_OdometryStep, first_step, true)->Unit(benchmark::kMillisecond);

}  // namespace
