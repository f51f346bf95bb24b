#include "rall/core/tracking/offset_search.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace rall::core {

namespace {

std::vector<double> axis_centres(double model_range, int steps, double search_range) {
  const double grid_step = steps > 1 ? 2.0 * model_range / (steps - 1) : 2.0 * model_range;
  const double span = steps * grid_step;
  const int each_side = search_range > model_range
                            ? static_cast<int>(std::ceil((search_range - model_range) / span))
                            : 0;
  std::vector<double> out;
  for (int k = -each_side; k <= each_side; ++k) out.push_back(k * span);
  return out;
}

}  // namespace

std::vector<Pose2> subvolume_centres(const ModelConfig& config, const OffsetSearchParams& p) {
  if (!(p.range_m > 0.0) || !(p.range_deg > 0.0))
    throw std::invalid_argument("offset search: ranges must be positive");
  const auto xy = axis_centres(config.offset_range_m, config.offset_steps, p.range_m);
  const auto th = axis_centres(config.offset_range_deg, config.offset_steps, p.range_deg);
  std::vector<Pose2> out;
  for (double x : xy)
    for (double y : xy)
      for (double t : th) out.push_back({x, y, t * M_PI / 180.0});
  return out;
}

OffsetSearchResult search_offset(MeasurementModel& model, const cv::Mat& scan,
                                 const MapCropFn& crop, const Pose2& prior,
                                 const OffsetSearchParams& params) {
  OffsetSearchResult best;
  best.embedding_distance = std::numeric_limits<double>::infinity();
  const auto centres = subvolume_centres(model.config(), params);
  std::vector<Pose2> at;
  std::vector<cv::Mat> crops;
  for (const Pose2& c : centres) {
    at.push_back(boxplus(prior, c));
    crops.push_back(crop(at.back()));
  }
  const std::vector<OffsetMeasurement> measured = model.measure_crops(scan, crops, at, true);
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const OffsetMeasurement& m = measured[i];
    const Pose2& c = centres[i];
    if (c.x == 0.0 && c.y == 0.0 && c.theta == 0.0)
      best.prior_embedding_distance = m.embedding_distance;
    if (m.embedding_distance < best.embedding_distance) {
      best.embedding_distance = m.embedding_distance;
      best.pose = boxplus(at[i], m.mean);
      best.variance = m.variance;
      best.centre = c;
    }
  }
  best.offset = boxminus(best.pose, prior);
  best.subvolumes = static_cast<int>(centres.size());
  return best;
}

}  // namespace rall::core
