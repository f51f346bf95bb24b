#pragma once
// The trainer's optimiser and model set-up: Adam's parameter groups and their rates, gradient
// clipping, and a whole model loaded to train on under another config.
#include <torch/torch.h>

#include <filesystem>

#include "rall/core/model_config.hpp"
#include "rall/core/nn/rall_net.hpp"
#include "rall/core/training/trainer.hpp"

namespace rall::core::training {

double learning_rate_at(const TrainingOptions& o, int64_t step);
void set_learning_rate(torch::optim::Adam& optimizer, double lr, const TrainingOptions& o);
double clip_gradient(nn::RallNet& net, double max_norm);
torch::optim::Adam make_optimizer(nn::RallNet& net, const TrainingOptions& o);
nn::RallNet load_full_model_as(const std::filesystem::path& weights, const ModelConfig& config);

}  // namespace rall::core::training
