#pragma once
// Scoring the fixed validation set, and the calibration of a new similarity network before the
// first step.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "training_steps.hpp"

namespace rall::core::training {

struct Validation {
  nlohmann::json fields;  // log entries, units in the names
  double error = 0.0;     // what best.safetensors and the plateau stop compare
  std::string text;       // for the progress output
};

// Stages l12 and l3: the mean absolute error per axis of the offset estimates.
Validation validate_offsets(nn::RallNet& net, const std::vector<OffsetBatch>& chunks);
// Stage identity: the mean of the two reconstruction errors.
Validation validate_identity(nn::RallNet& net, const std::vector<OffsetBatch>& chunks);
// "frozen" batch norm: the similarity network's running statistics set once from a few
// training samples (see validation.cpp).
void calibrate_batch_norm(nn::RallNet& net, const std::vector<OffsetBatch>& batches);
// After a mismatch initialisation: the scores scaled to a fixed spread over the candidates.
void calibrate_mismatch_temperature(nn::RallNet& net, const std::vector<OffsetBatch>& batches);

}  // namespace rall::core::training
