#pragma once
// Where a real scan sits on a map: GT poses of the release and of the radar samples are a few
// metres and degrees apart (other drives, other clocks), so comparisons that score a scan
// against the map first refine the pose by a correlation search.
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "rall/core/radar/polar_scan.hpp"

namespace rall::datasets {

struct AlignmentSearch {
  double range_m = 4.0;  // +- in x and y (body frame)
  double step_m = 0.5;
  double range_deg = 6.0;  // +- in heading
  double step_deg = 1.5;
  int image_px = 256;  // cartesian comparison images
  double res_m = 0.25;
  int floor_level = 60;  // scan levels at or below this are dropped (the noise floor)
};

struct AlignmentResult {
  core::Pose2 pose;    // the refined pose: start ⊕ (dx, dy, dtheta)
  core::Pose2 offset;  // (dx, dy, dtheta) in the start pose's frame
  double zncc = 0.0;   // at the refined pose
  double zncc_start = 0.0;
};

// Zero-mean normalised cross-correlation of the scan (above its floor, blurred) with the map
// crop (blurred) over the search grid; returns the best.
AlignmentResult align_scan_to_map(const core::PolarScan& scan, const cv::Mat& map,
                                  const core::MapInfo& info, const core::Pose2& start,
                                  const AlignmentSearch& search = {});

// Several scans whose relative poses are known (a chain from odometry) placed as one rigid
// body: the offset d applied to chain[0] (chain[0] ⊕ d, the others keeping their poses relative
// to it) that maximises the mean correlation over all scans, on the search grid and then on a
// grid of a quarter of its steps around the best. pose is chain[0] moved; zncc the mean.
// Throws std::invalid_argument on an empty chain or a size mismatch.
AlignmentResult align_chain_to_map(const std::vector<core::PolarScan>& scans, const cv::Mat& map,
                                   const core::MapInfo& info, const std::vector<core::Pose2>& chain,
                                   const AlignmentSearch& search = {});
// The chain moved by the offset d of chain[0], as align_chain_to_map applies it.
std::vector<core::Pose2> move_chain(const std::vector<core::Pose2>& chain, const core::Pose2& d);

// The blurred cartesian images the search correlates, for pictures and tests.
cv::Mat alignment_scan_image(const core::PolarScan& scan, const AlignmentSearch& search);
cv::Mat alignment_map_image(const cv::Mat& map, const core::MapInfo& info, const core::Pose2& pose,
                            const AlignmentSearch& search);
double zncc(const cv::Mat& a, const cv::Mat& b);

}  // namespace rall::datasets
