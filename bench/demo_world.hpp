#pragma once
// The default procedural world (rall demo's), generated once per rall_bench process and shared
// by the simulator and map-crop benchmarks.
#include "rall/sim/world_generator.hpp"

namespace rall::bench {

inline const sim::GeneratedWorld& demo_world() {
  static const sim::GeneratedWorld world = sim::generate_world(sim::WorldParams{});
  return world;
}

}  // namespace rall::bench
