#pragma once
// The named benchmark sequences: the release's real maps, GT and odometry, with simulated
// radar of the dataset's own sensor. oxford-sim-01 (Oxford-01) is for training only.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "rall/datasets/release_catalog.hpp"
#include "rall/datasets/sequence_kinds.hpp"

namespace rall::datasets {

struct NamedSimSequence {
  std::string name;  // e.g. "oxford-sim-02"
  ReleaseSequence release;
  std::string sensor;     // cts350x (RobotCar) | cir204h (MulRan)
  SequenceLayout layout;  // robotcar or mulran
  uint64_t seed;          // fixed per name, so every user renders the same benchmark
};

const std::vector<NamedSimSequence>& named_sim_sequences();
std::optional<NamedSimSequence> find_named_sim_sequence(const std::string& name);
std::string named_sim_sequence_list();  // "oxford-sim-01, ..., riverside-sim-02"

}  // namespace rall::datasets
