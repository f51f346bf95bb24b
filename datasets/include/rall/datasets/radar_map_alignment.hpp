#pragma once
// Where a real scan sits on a map: GT poses of the release and of the radar samples are a few
// metres and degrees apart (other drives, other clocks), so comparisons that score a scan
// against the map first refine the pose by a correlation search.
#include <opencv2/core.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "rall/datasets/radar_scan.hpp"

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
AlignmentResult align_scan_to_map(const PolarScan& scan, const cv::Mat& map,
                                  const core::MapInfo& info, const core::Pose2& start,
                                  const AlignmentSearch& search = {});

// The blurred cartesian images the search correlates, for pictures and tests.
cv::Mat alignment_scan_image(const PolarScan& scan, const AlignmentSearch& search);
cv::Mat alignment_map_image(const cv::Mat& map, const core::MapInfo& info, const core::Pose2& pose,
                            const AlignmentSearch& search);
double zncc(const cv::Mat& a, const cv::Mat& b);

}  // namespace rall::datasets
