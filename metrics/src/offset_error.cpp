#include "rall/metrics/offset_error.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "rall/metrics/trajectory.hpp"

namespace rall::metrics {

OffsetErrorResult compute_offset_error(const std::vector<Offset>& estimated,
                                       const std::vector<Offset>& truth) {
  if (estimated.size() != truth.size()) {
    throw std::invalid_argument("offset error: " + std::to_string(estimated.size()) +
                                " estimates but " + std::to_string(truth.size()) + " truths");
  }
  OffsetErrorResult r;
  r.samples = estimated.size();
  if (r.samples == 0) return r;
  for (std::size_t i = 0; i < r.samples; ++i) {
    r.x_mean_abs_m += std::abs(estimated[i].x_m - truth[i].x_m);
    r.y_mean_abs_m += std::abs(estimated[i].y_m - truth[i].y_m);
    r.theta_mean_abs_deg +=
        std::abs(wrap_angle(estimated[i].theta_rad - truth[i].theta_rad)) * 180.0 / M_PI;
  }
  const double n = static_cast<double>(r.samples);
  r.x_mean_abs_m /= n;
  r.y_mean_abs_m /= n;
  r.theta_mean_abs_deg /= n;
  return r;
}

}  // namespace rall::metrics
