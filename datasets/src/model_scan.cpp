#include "rall/datasets/model_scan.hpp"

#include "rall/core/model_inputs.hpp"
#include "rall/datasets/scan_filter.hpp"

namespace rall::datasets {

namespace {

CartesianGrid fine_grid(const core::ModelConfig& config, int factor) {
  CartesianGrid grid;
  grid.size_px = config.image_px * factor;
  grid.res_m = config.res_m_per_px / factor;
  grid.sampling = core::Sampling::kBilinear;
  return grid;
}

}  // namespace

ModelScanImages::ModelScanImages(const core::ModelConfig& config, double source_res_m)
    : config_(config),
      factor_(core::supersampling_factor(config.res_m_per_px, source_res_m)),
      converter_(fine_grid(config, factor_)) {}

cv::Mat ModelScanImages::operator()(const Sequence& sequence, std::size_t frame) {
  if (sequence.description().layout != SequenceLayout::kRelease)
    return (*this)(sequence.scan(frame));
  if (config_.scan_filter.kind != core::ScanFilter::kNone)
    throw std::invalid_argument(sequence.dir().string() +
                                ": the release layout has no polar scans for the model's scan "
                                "filter '" +
                                core::scan_filter_name(config_.scan_filter.kind) + "'");
  return core::area_downsample(sequence.cartesian(frame, converter_.grid()), config_.image_px,
                               factor_);
}

cv::Mat ModelScanImages::operator()(const core::PolarScan& scan) {
  const core::PolarScan filtered =
      apply_scan_filter(scan, config_.scan_filter, converter_.grid().res_m);
  return core::area_downsample(converter_.convert(filtered), config_.image_px, factor_);
}

cv::Mat ModelScanImages::augmented(const Sequence& sequence, std::size_t frame,
                                   Augmentation augmentation, uint64_t key) {
  if (augmentation == Augmentation::kNone) return (*this)(sequence, frame);
  core::PolarScan scan =
      uses_sim_params(augmentation)
          ? sequence.scan_rendered_with(frame, randomize_sim_params(sequence.sim_params(), key))
          : sequence.scan(frame);
  if (uses_artefacts(augmentation)) scan = augment_artefacts(scan, key);
  return (*this)(scan);
}

}  // namespace rall::datasets
