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
  // Such a sweep may still hold far structure (canopy close around the sensor, walls beyond it):
  // its match is kept when at least this fraction of its features are inliers.
  double near_blind_inlier_fraction = 0.45;
  int min_features = 30;          // points after thinning
  double max_step_sigma_m = 1.0;  // ICP's translation σ beyond this: no better than the fallback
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
  // k rejected steps, (k + 1) times these). A vehicle's own motion changes little in a frame (on
  // the training drive, oxford-sim-01, |Δ forward| reaches 0.64 m, |Δ lateral| 0.19 m, |Δ yaw|
  // 2.1 deg), but the recorded frames do not come at even intervals: RobotCar's GT holds frames
  // whose step is 0 beside frames whose step is double (oxford-sim-04 frames 684-699: 3.5,
  // 2.4, 0.9, 0.0, 2.6 m), and the simulator renders them as recorded. So the bounds are what no
  // true step can change by: a whole step at 16 m/s at 4 Hz (4 m), a lateral metre, and 8 deg
  // (the generated worlds' drives turn in at 6.6 deg in one frame). A stall against a wall the
  // scan test catches (degenerate), a match gone wrong the inlier test (failed).
  double max_forward_change_m = 4.0;
  double max_lateral_change_m = 1.0;
  double max_yaw_change_rad = 0.1396;  // 8 deg
};

// Throws std::invalid_argument naming the field.
void validate(const OdometryGuardParams& params);

// Fraction of the sweep's azimuths whose strongest bin (the first, on ties) lies within
// near_range_m; azimuths without any return (all zero) count as near, since nothing comes back.
double near_return_fraction(const PolarScan& sweep, double near_range_m);

bool degenerate_scan(double near_fraction, int features, const OdometryGuardParams& params);
// Whether the sweep returns mostly at the sensor (near_fraction above max_near_fraction).
bool near_blinded(double near_fraction, const OdometryGuardParams& params);
bool poor_match(int inliers, int features, const OdometryGuardParams& params);
// Whether a recovery may search with a sweep of this near-return fraction.
bool informative_scan(double near_fraction, const OdometryGuardParams& params);

// `frames` frames since the reference step was accepted (1: it was the previous frame's).
bool implausible_step(const Pose2& step, const Pose2& reference, int frames,
                      const OdometryGuardParams& params);

}  // namespace rall::core
