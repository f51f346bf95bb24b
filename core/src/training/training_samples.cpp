#include "training_samples.hpp"

#include <stdexcept>

#include "rall/base/random.hpp"

namespace rall::core::training {

namespace {

constexpr uint64_t kTrainStream = 0x7472616e;  // distinct streams for training and validation
constexpr uint64_t kValidationStream = 0x76616c69;
constexpr uint64_t kAugmentStream = 0x61756720;

// The one derivation of every per-sample draw: engines and augmentation keys alike. Each
// base::splitmix64 call advances its own copy of the state (the argument), as a pure hash.
uint64_t stream_key(uint64_t seed, uint64_t stream, uint64_t index) {
  uint64_t s0 = seed;
  uint64_t s1 = base::splitmix64(s0) ^ stream;
  uint64_t s2 = base::splitmix64(s1) ^ index;
  return base::splitmix64(s2);
}

}  // namespace

SampleRandom::SampleRandom(uint64_t seed, uint64_t stream, uint64_t index)
    : engine_(stream_key(seed, stream, index)) {}

double SampleRandom::uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double SampleRandom::uniform(double lo, double hi) {
  return lo + (hi - lo) * uniform();
}

std::size_t SampleRandom::index(std::size_t count) {
  return std::min(count - 1, static_cast<std::size_t>(uniform() * static_cast<double>(count)));
}

Pose2 random_offset(SampleRandom& random, const ModelConfig& config, double fraction) {
  const double r = config.offset_range_m * fraction;
  const double rt = config.offset_range_deg * fraction * M_PI / 180.0;
  Pose2 d;
  d.x = random.uniform(-r, r);
  d.y = random.uniform(-r, r);
  d.theta = random.uniform(-rt, rt);
  return d;
}

OffsetSample training_sample(uint64_t seed, int64_t step, int slot, const std::vector<int>& frames,
                             const ModelConfig& config) {
  if (frames.empty()) throw std::invalid_argument("training_sample: no training frames");
  SampleRandom random(seed, kTrainStream, static_cast<uint64_t>(step) * 1024 + slot);
  OffsetSample s;
  s.frame = frames[random.index(frames.size())];
  s.offset = random_offset(random, config);
  s.key = stream_key(seed, kAugmentStream, static_cast<uint64_t>(step) * 1024 + slot);
  return s;
}

uint64_t run_frame_key(uint64_t seed, int64_t step, int run, int t) {
  return stream_key(seed, kAugmentStream ^ 0x6c33,
                    (static_cast<uint64_t>(step) * 1024 + run) * 64 + t);
}

std::vector<OffsetSample> validation_samples(uint64_t seed, int count,
                                             const std::vector<int>& frames,
                                             const ModelConfig& config) {
  if (frames.empty()) throw std::invalid_argument("validation_samples: no validation frames");
  std::vector<OffsetSample> out;
  for (int i = 0; i < count; ++i) {
    SampleRandom random(seed, kValidationStream, i);
    OffsetSample s;
    s.frame = frames[random.index(frames.size())];
    s.offset = random_offset(random, config);
    out.push_back(s);
  }
  return out;
}

}  // namespace rall::core::training
