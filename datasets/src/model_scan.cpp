#include "rall/datasets/model_scan.hpp"

#include "rall/core/model_inputs.hpp"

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
  const cv::Mat fine = sequence.description().layout == "release"
                           ? sequence.cartesian(frame, converter_.grid())
                           : converter_.convert(sequence.scan(frame));
  return core::area_downsample(fine, config_.image_px, factor_);
}

cv::Mat ModelScanImages::operator()(const PolarScan& scan) {
  return core::area_downsample(converter_.convert(scan), config_.image_px, factor_);
}

}  // namespace rall::datasets
