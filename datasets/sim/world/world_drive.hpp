#pragma once
// Driving the loop at the radar rate: a speed profile (a cruise speed per straight, slower in the
// corners, limited accelerations, smoothed) scaled so that `laps` laps take exactly `frames`
// frames, then the poses at the frame times.
#include <vector>

#include "world_route.hpp"

namespace rall::sim::world {

struct Drive {
  std::vector<PathPose> poses;  // city frame, one per frame
  std::vector<double> speed_m_per_s;
};

// Throws std::invalid_argument when the loop is too short or too long for the frames within
// [speed_min, speed_max].
Drive drive_loop(const WorldParams& params, const LoopPath& path);

// The speed the target loop length assumes (what plan_loop is asked for first).
double typical_speed_m_per_s(const WorldParams& params);

// The quickest and the slowest lap the speed bounds allow on this loop [s].
struct LapTimes {
  double fastest_s = 0, slowest_s = 0;
};
LapTimes lap_time_range(const WorldParams& params, const LoopPath& path);

}  // namespace rall::sim::world
