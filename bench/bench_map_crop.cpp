// The network's map crop (core::model_map_crop) at a preset's size on the demo world, walking
// its loop, against the kept first crop (crop_map_reference) in the same run.
#include <benchmark/benchmark.h>

#include <string>

#include "demo_world.hpp"
#include "rall/core/map_crop_reference.hpp"
#include "rall/core/model_config.hpp"
#include "rall/core/model_inputs.hpp"

namespace {

using namespace rall::core;

void map_crops(benchmark::State& state, const std::string& preset, bool reference) {
  const rall::sim::GeneratedWorld& w = rall::bench::demo_world();
  const ModelConfig config = preset_config(preset);
  const int factor = supersampling_factor(config.res_m_per_px, w.info.res_m);
  const int fine_px = config.image_px * factor;
  std::size_t frame = 0;
  for (auto _ : state) {
    const Pose2& pose = w.gt[frame++ % w.gt.size()];
    if (reference) {
      const CropResult fine = crop_map_reference(w.map, w.info, pose, fine_px, fine_px,
                                                 config.res_m_per_px / factor, config.sampling);
      benchmark::DoNotOptimize(area_downsample(fine.image, config.image_px, factor));
    } else {
      benchmark::DoNotOptimize(model_map_crop(w.map, w.info, pose, config));
    }
  }
  state.SetLabel(std::to_string(fine_px) + " px sampled, " + std::to_string(config.image_px) +
                 " px out");
}

void BM_MapCrop(benchmark::State& state, const std::string& preset) {
  map_crops(state, preset, false);
}
void BM_MapCrop_Reference(benchmark::State& state, const std::string& preset) {
  map_crops(state, preset, true);
}
BENCHMARK_CAPTURE(BM_MapCrop_Reference, quick, std::string("quick"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_MapCrop, quick, std::string("quick"))->Unit(benchmark::kMillisecond);

}  // namespace
