#pragma once
// One configuration for the measurement model, its losses and its training, JSON in and out.
// Keys carry their units; unknown keys are rejected by name. Presets:
//   paper    512 px, 0.25 m/px, 7x7x7 candidates over +-6 m / +-6 deg, k = 16 patches per side,
//            L2 = dx^2 + dy^2 + 5 dtheta_deg^2 (as the paper writes it)
//   release  as paper with the release's training weights: L2 = 5 (dx^2 + dy^2) + dtheta_deg^2,
//            L3 det weight 10, odometry sigma 1 m / 5 deg, runs of 5 frames, P0 = I
//   quick    256 px, 0.5 m/px, 5x5x5 over +-4 m / +-4 deg, k = 8 (real time on a CPU)
//   ablation-3 / ablation-9   the paper's ablation grids: 3^3 over +-2 m / +-2 deg and 9^3 over
//            +-6 m / +-6 deg (512 px, 0.25 m/px)
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "rall/core/map_crop.hpp"

namespace rall::core {

// What every radar scan goes through before the network, in training and at inference alike,
// in the polar domain (datasets/scan_filter.hpp):
//   none         the scan as read;
//   k_strongest  per azimuth, the k strongest bins at or above min_intensity and beyond
//                min_range_m keep their value, every other bin becomes 0 (CFEAR's filter; its
//                Oxford settings k = 12, z_min = 60 are the defaults). Real and simulated radar
//                then both show only their strongest returns: clutter, speckle, range streaks
//                and the near-range ring go, and so do most of the simulator's own artefacts.
enum class ScanFilter { kNone, kKStrongest };

struct ScanFilterConfig {
  ScanFilter kind = ScanFilter::kNone;
  int k = 12;              // bins kept per azimuth
  int min_intensity = 60;  // of 255
  double min_range_m = 2.5;
};

std::string scan_filter_name(ScanFilter kind);
// Throws std::invalid_argument naming the known filters.
ScanFilter scan_filter_from_name(const std::string& name);

struct ModelConfig {
  std::string preset = "paper";
  int image_px = 512;
  double res_m_per_px = 0.25;
  double offset_range_m = 6.0;
  double offset_range_deg = 6.0;
  int offset_steps = 7;
  int patch_grid = 16;
  Sampling sampling = Sampling::kNearest;
  bool use_mask_net = true;   // false: ablation A (no F_m)
  bool use_patch_net = true;  // false: ablation B (whole-image network)
  // Batch norm of the similarity network while training: "frozen" (running statistics, set once
  // from a few training samples before the first step, then kept), "sample" (statistics over one
  // sample's patches) or "batch" (over all patches of the batch). At inference it always uses the
  // running statistics. Statistics over a sample's patches standardise every candidate channel
  // within the sample, erasing the per-candidate level the softmin needs (core/README.md).
  std::string patch_norm = "frozen";
  double l1_weight = 1.0;
  double l2_trans_weight = 1.0;
  double l2_rot_weight_per_deg2 = 5.0;
  double l3_det_weight = 10.0;
  double odom_sigma_m = 1.0;
  double odom_sigma_deg = 5.0;
  int l3_run_frames = 5;
  int threads = 2;
  std::string device = "cpu";
  ScanFilterConfig scan_filter;

  int candidates() const { return offset_steps * offset_steps * offset_steps; }
  int patch_px() const { return image_px / patch_grid; }
};

ModelConfig preset_config(const std::string& name);  // throws naming the known presets
std::vector<std::string> preset_names();

// Throws std::invalid_argument naming the key and what is expected.
void validate(const ModelConfig& config);

nlohmann::json to_json(const ModelConfig& config);
// A "preset" key (default "paper") is applied first, the other keys override it. Throws
// base::InputError naming `source` and the key (unknown, wrong type or invalid value).
ModelConfig config_from_json(const nlohmann::json& j, const std::string& source = "config");
// A preset name, or the path of a JSON file.
ModelConfig load_config(const std::string& preset_or_path);

// The config stored in a model file's safetensors metadata (what the trainer writes). Throws
// std::invalid_argument naming the file when it has none.
ModelConfig model_file_config(const std::filesystem::path& model);

}  // namespace rall::core
