#pragma once
// Training checkpoints in OUT: checkpoint.safetensors (the model), checkpoint.optim.pt (Adam's
// state), checkpoint.json (step, best validation, history). Each file is written to a temporary
// name and renamed, checkpoint.json last: a checkpoint.json always names complete files.
#include <torch/torch.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "rall/core/nn/rall_net.hpp"

namespace rall::core::training {

struct CheckpointState {
  int64_t step = 0;  // steps done
  double best_validation_error = 1e300;
  int64_t best_step = -1;
  nlohmann::json validation_history = nlohmann::json::array();  // [{step, error}]
  nlohmann::json options;  // the training options it was made with
};

bool has_checkpoint(const std::filesystem::path& out_dir);
void save_checkpoint(const std::filesystem::path& out_dir, nn::RallNet& net,
                     torch::optim::Optimizer& optimizer, const CheckpointState& state);
// Loads the model's parameters and buffers and the optimiser's state in place.
CheckpointState load_checkpoint(const std::filesystem::path& out_dir, nn::RallNet& net,
                                torch::optim::Optimizer& optimizer);

// Keeps the log's lines up to and including `step` (a resumed run rewrites what follows).
void truncate_log(const std::filesystem::path& log, int64_t step);

}  // namespace rall::core::training
