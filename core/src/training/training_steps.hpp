#pragma once
// One training step of each stage, and the batches they consume: the samples' images as
// tensors (l12 and identity: single offsets; l3: runs through the differentiable filter).
#include <torch/torch.h>

#include <vector>

#include "rall/core/nn/rall_net.hpp"
#include "rall/core/training/trainer.hpp"
#include "training_samples.hpp"

namespace rall::core::training {

struct OffsetBatch {
  torch::Tensor scan, map, truth;
};

// Stage l3: the start frames and offsets of a step's runs, and their scans (prefetchable).
struct RunBatch {
  std::vector<int> start_frames;
  std::vector<Pose2> start_offsets;
  std::vector<torch::Tensor> scans;  // per run step: (B, 1, H, W)
};

struct StepLosses {
  torch::Tensor total;
  double l1 = 0, l2 = 0, l3 = 0;
};

torch::Tensor images_to_tensor(const std::vector<cv::Mat>& images);
torch::Tensor poses_to_tensor(const std::vector<Pose2>& poses);
// augment: training samples through data.training_scan when it is set (never validation).
OffsetBatch make_offset_batch(const std::vector<OffsetSample>& samples, const TrainingData& data,
                              bool augment = false);
RunBatch make_run_batch(uint64_t seed, int64_t step, int batch, const ModelConfig& config,
                        const TrainingData& data);
// Each image scaled to zero mean and unit deviation, negatives cut: what a feature head
// (instance norm without affine, then ReLU) can reproduce.
torch::Tensor standardized_positive(const torch::Tensor& images);
// Stage identity: the radar branch (mask, radar U-Net, head) and the lidar branch each
// reproduce their own standardized input; l1 and l2 carry the two mean squared errors.
StepLosses identity_step(nn::RallNet& net, const OffsetBatch& batch);
StepLosses l12_step(nn::RallNet& net, const OffsetBatch& batch);
StepLosses l3_step(nn::RallNet& net, const RunBatch& runs, const TrainingData& data,
                   const TrainingOptions& o);

}  // namespace rall::core::training
