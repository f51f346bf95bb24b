#pragma once
// The odometry's own failure tests: a step it cannot trust is rejected before the filter sees it
// (radar_odometry.hpp: the constant-velocity step with the fallback covariance instead, never a
// keyframe, never the next ICP's start).
//   degenerate:  the scan cannot carry a match: most azimuths have their strongest return right
//                at the sensor (it sits inside structure), too few features, or ICP's own
//                covariance is no better than the fallback's;
//   implausible: the step changes the forward, lateral or heading motion of the last accepted
//                step by more than a vehicle can in the frames between.
#include "rall/core/pose2.hpp"
#include "rall/core/radar/polar_scan.hpp"

namespace rall::core {

struct OdometryGuardParams {
  bool enabled = true;
  // Degenerate scans.
  double near_range_m = 2.0;
  double max_near_fraction = 0.5;  // of azimuths whose strongest bin lies within near_range_m
  int min_features = 30;           // points after thinning
  double max_step_sigma_m = 1.0;   // ICP's translation σ beyond this: no better than the fallback
  // A match whose inliers are fewer than this fraction of the sweep's features failed (kFailed):
  // against a local map it does not overlap, ICP settles with few pairs on the wrong place.
  double min_inlier_fraction = 0.3;
  // A recovery searches only with a scan whose near-return fraction is at most this (a scan
  // half inside structure matches the wrong place as readily as the right one).
  double informative_near_fraction = 0.2;
  // After this many rejected steps in a row the local map no longer overlaps the sweeps (the
  // prediction has moved on without it): a sweep that passes the scan tests but not the match
  // becomes the whole local map, and the next sweep is matched against it. 0: never.
  int restart_after_rejections = 3;
  // Implausible steps: the change from the last accepted step allowed per frame since it (after
  // k rejected steps, (k + 1) times these). Set from the GT of the training drive
  // (oxford-sim-01): see core/README.md, "Odometry guards".
  // On that drive |Δ forward| reaches 0.64 m (99.9th percentile 0.36 m; a start from rest) and
  // |Δ lateral| 0.19 m: about 1.5 times the largest, so ICP's own noise on a true step never
  // trips them. Its |Δ yaw| stays within 2.1 deg (99.9th 1.6 deg), but the drives of the
  // generated worlds (`rall world`, the demo) turn in at once, 6.6 deg in one frame: 8 deg
  // covers both.
  double max_forward_change_m = 1.0;
  double max_lateral_change_m = 0.5;
  double max_yaw_change_rad = 0.1396;  // 8 deg
};

// Throws std::invalid_argument naming the field.
void validate(const OdometryGuardParams& params);

// Fraction of the sweep's azimuths whose strongest bin (the first, on ties) lies within
// near_range_m; azimuths without any return (all zero) count as near, since nothing comes back.
double near_return_fraction(const PolarScan& sweep, double near_range_m);

bool degenerate_scan(double near_fraction, int features, const OdometryGuardParams& params);
bool poor_match(int inliers, int features, const OdometryGuardParams& params);

// `frames` frames since the reference step was accepted (1: it was the previous frame's).
bool implausible_step(const Pose2& step, const Pose2& reference, int frames,
                      const OdometryGuardParams& params);

}  // namespace rall::core
