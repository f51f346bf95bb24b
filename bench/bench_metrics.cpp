// Metrics and the RO table end to end. Figures: wall time per run; items = poses evaluated.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "rall/metrics/report.hpp"
#include "rall/sim/world_generator.hpp"
#include "rall/tools/ro_table.hpp"

namespace {

std::filesystem::path release_dir() {
  if (const char* env = std::getenv("RALL_DATA_DIR"))
    return std::filesystem::path(env) / "rall-official";
  return std::filesystem::path(RALL_SHARED_DATA_DIR) / "rall-official";
}

struct ExampleRun {
  rall::metrics::Trajectory gt, est;
  std::vector<rall::metrics::Cov3> covariances;
};

// A generated drive of about 9 000 poses (one Oxford sequence) with its drifting odometry.
const ExampleRun& example() {
  static const ExampleRun run = [] {
    rall::sim::WorldParams params;
    params.frames = 9000;
    const auto world = rall::sim::generate_world(params);
    ExampleRun r;
    rall::core::Pose2 pose = world.gt.front();
    for (std::size_t i = 0; i < world.gt.size(); ++i) {
      r.gt.poses.push_back(rall::core::to_isometry3d(world.gt[i]));
      r.est.poses.push_back(rall::core::to_isometry3d(pose));
      if (i < world.odometry.size()) pose = rall::core::compose(pose, world.odometry[i]);
      r.covariances.push_back(rall::metrics::Cov3::Identity() * 0.5);
    }
    return r;
  }();
  return run;
}

void BM_Ate(benchmark::State& state) {
  const auto& loop = example();
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        rall::metrics::compute_ate(loop.gt, loop.est, rall::metrics::Alignment::kNone));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(loop.gt.size()));
}
BENCHMARK(BM_Ate)->Unit(benchmark::kMillisecond);

void BM_KittiDrift(benchmark::State& state) {
  const auto& loop = example();
  for (auto _ : state)
    benchmark::DoNotOptimize(rall::metrics::compute_kitti_drift(loop.gt, loop.est));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(loop.gt.size()));
}
BENCHMARK(BM_KittiDrift)->Unit(benchmark::kMillisecond);

void BM_RpgRelative(benchmark::State& state) {
  const auto& loop = example();
  for (auto _ : state)
    benchmark::DoNotOptimize(rall::metrics::compute_rpg_relative(loop.gt, loop.est));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(loop.gt.size()));
}
BENCHMARK(BM_RpgRelative)->Unit(benchmark::kMillisecond);

void BM_EvaluateAll(benchmark::State& state) {
  const auto& loop = example();
  for (auto _ : state) {
    benchmark::DoNotOptimize(rall::metrics::evaluate_trajectory(
        loop.gt, loop.est, loop.covariances, rall::metrics::EvaluationOptions{}));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(loop.gt.size()));
}
BENCHMARK(BM_EvaluateAll)->Unit(benchmark::kMillisecond);

// `rall table ro` without its file writes: 13 sequences, ~66 000 poses, every metric.
void BM_TableRo(benchmark::State& state) {
  rall::tools::RoTableOptions options;
  options.release_root = release_dir();
  options.threads = static_cast<int>(state.range(0));
  if (!std::filesystem::exists(options.release_root)) {
    state.SkipWithError("release data not found (set RALL_DATA_DIR)");
    return;
  }
  int64_t frames = 0;
  for (auto _ : state) {
    const auto table = rall::tools::build_ro_table(options);
    frames = table["rows"]["All"]["frames"].get<int64_t>();
  }
  state.SetItemsProcessed(state.iterations() * frames);
  state.counters["frames"] = static_cast<double>(frames);
}
BENCHMARK(BM_TableRo)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
