#pragma once
// A rotating FMCW radar (Navtech CTS350-X or CIR204-H) rendered from a SimWorld at a pose.
//
// Per frame: rays are traced through the world's material raster (subrays_per_azimuth per
// azimuth step, half a map cell per step); each step returns power from what it meets
// (structure, vegetation, cars; a weak ground clutter elsewhere), attenuated with range, and
// passes on only a share of it, so there are returns behind the first hit. Rays are combined
// into azimuths by a Gaussian beam with a sidelobe pedestal; multipath copies strong returns
// further out; speckle and thermal noise enter as a complex field blurred by the range PSF;
// range sidelobes, radial streaks behind strong returns and random interference streaks follow;
// the receiver quantises 20 log10 of integer amplitude counts, as Navtech data are, and
// saturates.
//
// Deterministic: the bytes of frame i depend only on (world, sensor, params, seed, i, pose,
// time) — never on which frames were rendered before.
#include <cstdint>

#include "rall/core/radar/polar_scan.hpp"
#include "rall/sim/sim_params.hpp"
#include "rall/sim/sim_world.hpp"

namespace rall::sim {

// The encoder tick of azimuth 0 in the real data: 13 (RobotCar sample), 9 (MulRan sample);
// azimuth i is at first + 14 i of 5600 for both.
int first_encoder_tick(const core::RadarSensor& sensor);

class RadarSimulator {
 public:
  RadarSimulator(const SimWorld& world, const core::RadarSensor& sensor,
                 const RadarSimParams& params, uint64_t seed);
  // The scan of frame `frame` at `pose` (world frame), t_s seconds after the first frame.
  // stamp_ns is the first azimuth's time; per-azimuth stamps follow at the sweep's rate.
  // Throws std::invalid_argument on a non-finite pose.
  core::PolarScan render(int frame, const core::Pose2& pose, double t_s, int64_t stamp_ns) const;

  const core::RadarSensor& sensor() const { return sensor_; }

 private:
  const SimWorld& world_;
  core::RadarSensor sensor_;
  RadarSimParams params_;
  uint64_t seed_;
};

// The naive baseline: the map itself as a radar image (255 on structure, 0 elsewhere, no
// physics), on the same polar grid.
core::PolarScan render_map_as_radar(const cv::Mat& map, const core::MapInfo& info,
                                    const core::RadarSensor& sensor, const core::Pose2& pose);

}  // namespace rall::sim
