#pragma once
// The random draws of training, each from (seed, step, slot) alone so that a resumed run and an
// uninterrupted one see the same samples.
#include <cstdint>
#include <random>
#include <vector>

#include "rall/core/model_config.hpp"
#include "rall/core/pose2.hpp"

namespace rall::core::training {

class SampleRandom {
 public:
  SampleRandom(uint64_t seed, uint64_t stream, uint64_t index);
  double uniform();                      // [0, 1)
  double uniform(double lo, double hi);  // [lo, hi)
  std::size_t index(std::size_t count);  // [0, count)

 private:
  std::mt19937_64 engine_;
};

// Uniform per axis over the config's candidate range (theta in rad), scaled by `fraction`.
Pose2 random_offset(SampleRandom& random, const ModelConfig& config, double fraction = 1.0);

struct OffsetSample {
  int frame = 0;
  Pose2 offset;      // the d with prior ⊞ d = GT
  uint64_t key = 0;  // the sample's augmentation draw (training samples only)
};

// The augmentation key of run `run`'s frame t in step `step` (stage l3).
uint64_t run_frame_key(uint64_t seed, int64_t step, int run, int t);

// Stage l12: sample `slot` of step `step`.
OffsetSample training_sample(uint64_t seed, int64_t step, int slot, const std::vector<int>& frames,
                             const ModelConfig& config);
// The fixed validation set: `count` samples on `frames`.
std::vector<OffsetSample> validation_samples(uint64_t seed, int count,
                                             const std::vector<int>& frames,
                                             const ModelConfig& config);

}  // namespace rall::core::training
