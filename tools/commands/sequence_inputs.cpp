#include "commands/sequence_inputs.hpp"

#include "rall/core/model_inputs.hpp"

namespace rall::tools {

SequenceInputs::SequenceInputs(const std::filesystem::path& sequence_dir,
                               const core::ModelConfig& config)
    : sequence_(datasets::Sequence::open(sequence_dir)), config_(config) {
  info_ = core::read_map_json(sequence_.map_json());
  map_ = core::load_map_image(info_);
  gt_ = sequence_.gt_poses();
  scans_ = std::make_unique<datasets::ModelScanImages>(config_, info_.res_m);
}

cv::Mat SequenceInputs::scan(int frame) {
  return (*scans_)(sequence_, static_cast<std::size_t>(frame));
}

cv::Mat SequenceInputs::scan(const core::PolarScan& polar) {
  return (*scans_)(polar);
}

cv::Mat SequenceInputs::augmented_scan(int frame, datasets::Augmentation augmentation,
                                       uint64_t key) {
  return scans_->augmented(sequence_, static_cast<std::size_t>(frame), augmentation, key);
}

cv::Mat SequenceInputs::map_crop(const core::Pose2& pose) const {
  return core::model_map_crop(map_, info_, pose, config_);
}

}  // namespace rall::tools
