#pragma once
// Large-offset search by subspace division (paper Sec. IV-F): a range far wider than one
// candidate volume (±18 m, ±18°) is covered by a lattice of sub-volumes, each the model's own
// candidate grid around a shifted prior; every sub-volume is scored, and the one whose best
// candidate has the smallest embedding distance wins. Its expected offset is the answer.
//
// Sub-volume centres are spaced by the grid's own span (steps x grid step), so their candidates
// continue the lattice without gaps; there are ceil((R - r) / span) centres each side of zero per
// axis (r: the model's range, R: the search range).
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "rall/core/model_config.hpp"
#include "rall/core/pose2.hpp"
#include "rall/core/tracking/measurement_model.hpp"

namespace rall::core {

struct OffsetSearchParams {
  double range_m = 18.0;
  double range_deg = 18.0;
};

struct OffsetSearchResult {
  Pose2 pose;                                          // the best sub-volume's measured pose
  Pose2 offset;                                        // boxminus(pose, prior)
  Eigen::Vector3d variance = Eigen::Vector3d::Zero();  // of the winning sub-volume's marginals
  Pose2 centre;  // of the winning sub-volume, relative to the prior
  double embedding_distance = 0.0;
  // The best candidate's distance in the sub-volume centred on the prior: what the search must
  // beat before a recovery moves the filter (pose_tracker.hpp, recovery_min_gain).
  double prior_embedding_distance = 0.0;
  int subvolumes = 0;
};

// Centres (dx, dy, dθ) relative to the prior, x slowest. Throws std::invalid_argument on a
// non-positive range.
std::vector<Pose2> subvolume_centres(const ModelConfig& config, const OffsetSearchParams& params);

using MapCropFn = std::function<cv::Mat(const Pose2& pose)>;

OffsetSearchResult search_offset(MeasurementModel& model, const cv::Mat& scan,
                                 const MapCropFn& crop, const Pose2& prior,
                                 const OffsetSearchParams& params);

}  // namespace rall::core
