#pragma once
// `rall world`: a procedural city and a loop driven through it (datasets/world_generator.hpp),
// written as a world folder: map.png, map.json, gt.txt, odom.txt, stamps.txt, world.json,
// vegetation.png, parked_cars.png.
#include <cstdint>
#include <optional>
#include <string>

namespace rall::tools {

struct WorldArgs {
  std::string out;                    // --out DIR
  std::string params;                 // --params FILE: world.json (missing keys keep defaults)
  std::optional<std::uint64_t> seed;  // --seed S: overrides the params' seed (default 1)
  std::optional<int> frames;          // --frames N: overrides the params' frames (default 400)
};

// Throws std::invalid_argument on bad params (naming the key) or a drive that cannot fit.
int run_world(const WorldArgs& args);

}  // namespace rall::tools
