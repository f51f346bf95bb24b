#pragma once
// A sequence opened with what the measurement model needs from it: its map (loaded once) and
// the model's scan and map-crop images (rall/core/model_inputs.hpp), for train and track.
#include <filesystem>
#include <memory>

#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/model_config.hpp"
#include "rall/datasets/model_scan.hpp"
#include "rall/datasets/sequence.hpp"

namespace rall::tools {

class SequenceInputs {
 public:
  SequenceInputs(const std::filesystem::path& sequence_dir, const core::ModelConfig& config);

  const datasets::Sequence& sequence() const { return sequence_; }
  const core::MapInfo& map_info() const { return info_; }
  const cv::Mat& map() const { return map_; }
  const std::vector<core::Pose2>& gt() const { return gt_; }

  // Not thread-safe (the radar converter and on-demand rendering keep state).
  cv::Mat scan(int frame);
  cv::Mat scan(const core::PolarScan& polar);
  cv::Mat augmented_scan(int frame, datasets::Augmentation augmentation, uint64_t key);
  cv::Mat map_crop(const core::Pose2& pose) const;

 private:
  datasets::Sequence sequence_;
  core::ModelConfig config_;
  core::MapInfo info_;
  cv::Mat map_;
  std::vector<core::Pose2> gt_;
  std::unique_ptr<datasets::ModelScanImages> scans_;
};

}  // namespace rall::tools
