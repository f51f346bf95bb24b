#pragma once
// Training of the measurement model (no LibTorch in this interface):
//   stage identity: a warm start for the embedding networks (not in the paper): the radar and
//              the lidar branch each learn to reproduce their own input, standardized per image
//              with negatives cut, so that with a mismatch-initialised patch network
//              (patch_init "mismatch") training starts from the mean-difference baseline
//              instead of from noise;
//   stage l12: single frames, the map cropped at a random offset from GT within the candidate
//              range (uniform per axis), loss L1 + L2 (paper Sec. III-B);
//   stage l3:  runs of config.l3_run_frames consecutive frames through the differentiable
//              Kalman filter from a random start offset, loss L1 + L2 of every update plus L3.
// Adam with a step-decayed learning rate. A fixed validation set (offsets drawn once from the
// seed, on validation frames) is scored by the mean absolute error per axis.
//
// OUT holds config.json, training.json, log.jsonl (one JSON object per step), checkpoint.* (the
// model, the optimiser state and checkpoint.json, each written to a temporary file and renamed;
// checkpoint.json last, so it names a complete checkpoint), best.safetensors (lowest validation
// error) and model.safetensors (the last step). Every step's samples derive from (seed, step)
// alone, so a resumed run repeats the uninterrupted run's losses for the same thread count.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "rall/core/filter/l3_form.hpp"
#include "rall/core/model_config.hpp"
#include "rall/core/pose2.hpp"

namespace rall::core::training {

// The stages of the header comment; the names are those of the CLI and of training.json.
enum class TrainingStage { kIdentity, kL12, kL3 };
// Throws std::invalid_argument naming the expected names.
TrainingStage training_stage_from_name(const std::string& name);
std::string training_stage_name(TrainingStage stage);

// How a patch network that does not come from the init weights starts.
enum class PatchInit {
  kMismatch,  // "mismatch": PatchNetImpl::init_as_mismatch_detector (needs patch_norm frozen)
  kRandom,    // "random": LibTorch's default initialisation
};
// Throws std::invalid_argument naming the expected names.
PatchInit patch_init_from_name(const std::string& name);
const char* patch_init_name(PatchInit init);

struct TrainingOptions {
  TrainingStage stage = TrainingStage::kL12;
  int64_t steps = 20000;  // total, counting steps done before a resume
  int batch = 1;
  double learning_rate = 1e-4;
  double patch_lr_scale = 0.01;  // the similarity network's rate relative to the embeddings'
  double lr_decay = 0.5;         // the rate is multiplied by this every lr_decay_every steps
  int64_t lr_decay_every = 8000;
  int64_t checkpoint_every = 100;
  int64_t validate_every = 500;
  int validation_samples = 48;
  // Stop once the validation error changed by less than this fraction over the last
  // early_stop_window steps (0 disables).
  double early_stop_change = 0.05;
  int64_t early_stop_window = 2000;
  // Never before this step: one validation set of 48 samples is noisy (quick-l12-cont went
  // 0.325 -> 0.409 -> 0.293 over 2 000 steps).
  int64_t early_stop_min_steps = 0;
  double l12_weight_in_l3 = 1.0;  // stage l3: weight of the per-update L1 + L2 next to L3
  // Stage l3: whether L3's gradient reaches the network through the update's covariance Σ_o
  // (the marginals' variances) as well as through its mean. The release stops it there.
  bool l3_covariance_gradient = true;
  // Stage l3: the paper's L3 (with config.l3_det_weight) or Mahalanobis + log det (l3_loss).
  L3Form l3_form = L3Form::kDet;
  // The gradient's global L2 norm is clipped to this before each step (0: no clipping).
  double max_grad_norm = 0.0;
  PatchInit patch_init = PatchInit::kMismatch;
  // The radar branch's (F_m, F_r and its head) learning rate relative to the embeddings'
  // (0 freezes it): adapting to new inputs in the lidar and similarity networks only.
  double radar_lr_scale = 1.0;
  // The training inputs' augmentation, as TrainingData::training_scan implements it (recorded
  // here so that a resume with another one is refused): none | artefacts | sim_params | both.
  std::string augmentation = "none";
  uint64_t seed = 1;
  int threads = 2;
};

nlohmann::json to_json(const TrainingOptions& options);
// Unknown keys are rejected by name.
TrainingOptions training_options_from_json(const nlohmann::json& j, const std::string& source);

// What the trainer reads: frames to draw from and the model's two inputs of a sample
// (CV_32F, image_px square, [0, 1]; see rall/core/model_inputs.hpp).
struct TrainingData {
  std::string description;   // e.g. the sequence name, for training.json
  std::string radar_source;  // "real" | "simulated", for training.json
  std::vector<int> train_frames, validation_frames;
  std::function<Pose2(int frame)> gt;
  std::function<cv::Mat(int frame)> scan;
  // Optional: a training sample's scan, augmented as drawn from `key` (which derives from the
  // seed, step and slot alone). Validation always uses `scan`.
  std::function<cv::Mat(int frame, uint64_t key)> training_scan;
  std::function<cv::Mat(const Pose2& pose)> map_crop;
  // Stage l3: odometry step from frame i to i + 1 (release convention), for i in the frames.
  std::function<Pose2(int frame)> odometry;
};

struct TrainingRun {
  std::filesystem::path out_dir;
  std::filesystem::path init_weights;  // "" : random init (only when not resuming)
  bool init_is_embedding_only = true;  // init holds only the embedding networks
  bool resume = false;
  bool quiet = false;  // no progress line
};

struct TrainingResult {
  int64_t steps_done = 0;
  bool early_stopped = false;
  double best_validation_error = 0.0;  // mean of the per-axis errors (m, m, deg)
  int64_t best_step = 0;
};

// Throws std::invalid_argument on bad options or data, std::runtime_error on an OUT that
// already holds a checkpoint without `resume`, or one whose options differ from these.
TrainingResult train(const ModelConfig& config, const TrainingOptions& options,
                     const TrainingData& data, const TrainingRun& run);

}  // namespace rall::core::training
