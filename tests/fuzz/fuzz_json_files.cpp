// JSON inputs: sequence.json, map.json, the model, odometry, simulator and world configs, and
// the track checkpoint (CBOR, and its content as JSON).
#include <nlohmann/json.hpp>

#include "fuzz_input.hpp"
#include "rall/core/map_info.hpp"
#include "rall/core/model_config.hpp"
#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/core/tracking/track_checkpoint.hpp"
#include "rall/datasets/sequence.hpp"
#include "rall/sim/sim_params.hpp"
#include "rall/sim/world_generator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace rall;
  const auto path = fuzz::write_input(data, size, ".json");
  fuzz::refused_is_fine([&] { datasets::read_sequence_json(path); });
  fuzz::refused_is_fine([&] { core::read_map_json(path); });
  fuzz::refused_is_fine([&] { core::read_track_checkpoint(path); });
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(data, data + size);
  } catch (const std::exception&) {
    return 0;
  }
  fuzz::refused_is_fine([&] { core::config_from_json(j, "fuzz"); });
  fuzz::refused_is_fine([&] { core::radar_odometry_params_from_json(j, "fuzz"); });
  fuzz::refused_is_fine([&] { sim::sim_params_from_json(j); });
  fuzz::refused_is_fine([&] { sim::world_params_from_json(j, "fuzz"); });
  fuzz::refused_is_fine([&] { core::track_checkpoint_from_json(j, "fuzz"); });
  return 0;
}
