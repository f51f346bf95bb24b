#pragma once
// What `rall track` writes: est.txt (release format, x y theta per frame), cov.txt (9 numbers
// per frame), timings.csv, track.png (estimate and GT on the map), error.png (error along the
// distance travelled), track_error.png (the estimate coloured by its error), errors.csv (per
// frame: distance, errors, GT pose) and report.json (the metrics module's evaluation plus method,
// timings, divergence, NIS and provenance), odometry.csv and the robustness blocks
// (track_diagnostics.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands/sequence_inputs.hpp"
#include "rall/core/model_config.hpp"
#include "rall/core/tracking/track_sequence.hpp"

namespace rall::tools {

struct TrackMethod {
  core::ModelConfig config;  // of the measurement (its offset range bounds the divergence test)
  std::string filter, measurement, training, label, odometry, weights;
  int particles = 0;
  int threads = 0;           // torch threads of the measurement
  std::string pipeline;      // sequential | overlap
  std::string precision;     // of the network measurement (fp32 | bf16); "" without one
  std::string conv_kernels;  // its U-Nets' kernels that ran (libtorch | onednn); "" without one
  bool recovery = false;
  double lost_std_fraction = 1.0;
  double recovery_min_gain = 0.0;
  bool recovery_confirmation = false;
  std::string process_noise;  // odometry | fixed
  double odom_sigma_m = 0, odom_sigma_deg = 0;
  std::vector<core::ScanFault> faults;
};

// Writes every output and returns report.json's content.
nlohmann::json write_track_outputs(const std::filesystem::path& out, const SequenceInputs& inputs,
                                   const TrackMethod& method, const core::TrackRecord& record,
                                   int first, int end, double diverge_frames);

}  // namespace rall::tools
