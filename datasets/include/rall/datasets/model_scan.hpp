#pragma once
// A sequence's radar frames as the measurement model's scan input: the cartesian image rendered
// at the map's resolution (supersampled) and area-averaged to the model's size, exactly as
// core::model_map_crop makes the map input (see rall/core/model_inputs.hpp). The model's scan
// filter (core::ScanFilterConfig) is applied to the polar scan first.
#include <cstddef>

#include <opencv2/core.hpp>

#include "rall/core/model_config.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"
#include "rall/datasets/scan_augmentation.hpp"
#include "rall/datasets/sequence.hpp"

namespace rall::datasets {

class ModelScanImages {
 public:
  // source_res_m: the resolution the radar is rendered at before averaging (the map's).
  ModelScanImages(const core::ModelConfig& config, double source_res_m);

  // CV_32F, config.image_px square, [0, 1]. Not thread-safe (one per thread).
  cv::Mat operator()(const Sequence& sequence, std::size_t frame);
  // A polar scan already read (so a tracker reads each frame once for odometry and model).
  cv::Mat operator()(const core::PolarScan& scan);
  // A training sample's scan: frame `frame` with the augmentation drawn from `key`
  // (rall/datasets/scan_augmentation.hpp), then the model's filter. sim_params needs a
  // simulated sequence (std::invalid_argument otherwise).
  cv::Mat augmented(const Sequence& sequence, std::size_t frame, Augmentation augmentation,
                    uint64_t key);

  int factor() const { return factor_; }

 private:
  core::ModelConfig config_;
  int factor_;
  PolarToCartesian converter_;
};

}  // namespace rall::datasets
