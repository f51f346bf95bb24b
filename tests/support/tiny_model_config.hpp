#pragma once
// A small valid model configuration for the network tests: 128 px at 1 m/px, four 32 px patches
// per side, 3^3 candidates, one thread.
#include "rall/core/model_config.hpp"

namespace rall::test {

inline core::ModelConfig tiny_model_config() {
  core::ModelConfig c = core::preset_config("ablation-3");
  c.image_px = 128;
  c.patch_grid = 4;
  c.res_m_per_px = 1.0;
  c.threads = 1;
  return c;
}

}  // namespace rall::test
