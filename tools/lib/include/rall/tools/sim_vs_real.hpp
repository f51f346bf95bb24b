#pragma once
// Simulated versus real radar, in numbers: the real MulRan frame against a simulated CIR204-H
// frame at the same place on the DCC map, and the eleven real Oxford scans against simulated
// CTS350-X frames at their places on the Oxford map, each also against the naive baseline (the
// map itself drawn as radar). Thresholds: datasets/radar_texture_stats.hpp.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rall/sim/sim_params.hpp"

namespace rall::tools {

struct SimVsRealOptions {
  std::filesystem::path data;  // ../shared/data: rall-official, mulran-sample, robotcar-sample
  sim::RadarSimParams params;
  uint64_t seed = 1;
};

struct SimVsRealResult {
  nlohmann::json report;  // without provenance
  cv::Mat picture;        // BGR: per dataset, map crop | real | simulated | naive
};

// Throws base::InputError naming a missing sample file.
SimVsRealResult compare_sim_with_real(const SimVsRealOptions& options);

}  // namespace rall::tools
