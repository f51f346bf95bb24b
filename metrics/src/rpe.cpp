#include "rall/metrics/rpe.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "rall/metrics/stats.hpp"

namespace rall::metrics {

const base::NamedChoices<RpeUnit>& rpe_units() {
  static const base::NamedChoices<RpeUnit> choices = {{"frames", RpeUnit::kFrames},
                                                      {"m", RpeUnit::kMetres}};
  return choices;
}

RpeUnit parse_rpe_unit(const std::string& name) {
  if (name == "f") return RpeUnit::kFrames;  // evo's spelling
  if (const RpeUnit* unit = base::value_in(rpe_units(), name)) return *unit;
  throw std::invalid_argument("RPE unit '" + name + "' (expected frames or m)");
}

std::string rpe_unit_name(RpeUnit unit) {
  return base::name_in(rpe_units(), unit);
}

std::vector<std::pair<std::size_t, std::size_t>> rpe_pairs(const Trajectory& gt, std::size_t n,
                                                           const RpeOptions& o) {
  if (!(o.delta > 0.0)) throw std::invalid_argument("RPE delta must be positive");
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (o.unit == RpeUnit::kFrames) {
    const auto d = static_cast<std::size_t>(std::llround(o.delta));
    if (d == 0) throw std::invalid_argument("RPE delta in frames must be at least 1");
    for (std::size_t i = 0; i + d < n; i += o.all_pairs ? 1 : d) pairs.emplace_back(i, i + d);
    return pairs;
  }
  std::vector<double> path(n, 0.0);
  for (std::size_t i = 1; i < n; ++i)
    path[i] = path[i - 1] + (gt.poses[i].translation() - gt.poses[i - 1].translation()).norm();
  if (o.all_pairs) {
    const double tol = o.rel_delta_tol * o.delta;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      std::size_t best = i + 1;
      for (std::size_t j = i + 1; j < n; ++j)
        if (std::abs(path[j] - path[i] - o.delta) < std::abs(path[best] - path[i] - o.delta))
          best = j;
      if (std::abs(path[best] - path[i] - o.delta) <= tol) pairs.emplace_back(i, best);
    }
    return pairs;
  }
  std::vector<std::size_t> ids;
  double since = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) since += path[i] - path[i - 1];
    if (since >= o.delta) {
      ids.push_back(i);
      since = 0.0;
    }
  }
  for (std::size_t k = 0; k + 1 < ids.size(); ++k) pairs.emplace_back(ids[k], ids[k + 1]);
  return pairs;
}

RpeResult compute_rpe(const Trajectory& gt, const Trajectory& est, const RpeOptions& options) {
  std::vector<double> trans, rot;
  for (const auto& [i, j] : rpe_pairs(gt, common_length(gt, est), options)) {
    const Eigen::Matrix4d error =
        relative_motion_error(gt.poses[i], gt.poses[j], est.poses[i], est.poses[j]);
    trans.push_back(error.topRightCorner<3, 1>().norm());
    rot.push_back(rotation_angle(error.topLeftCorner<3, 3>()) * 180.0 / M_PI);
  }
  RpeResult r;
  r.options = options;
  r.pairs = trans.size();
  r.trans_mean_m = mean_of(trans);
  r.trans_std_m = std_of(trans);
  r.trans_rmse_m = rmse_of(trans);
  r.rot_mean_deg = mean_of(rot);
  r.rot_std_deg = std_of(rot);
  r.rot_rmse_deg = rmse_of(rot);
  return r;
}

}  // namespace rall::metrics
