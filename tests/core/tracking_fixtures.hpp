#pragma once
// A synthetic sequence for the tracking tests: a 600 m map of random blocks, a route across
// it, and the map seen from the route as the scans (test_pose_tracker.cpp, test_track_resume.cpp).
#include <cmath>

#include "block_map.hpp"
#include "rall/core/model_inputs.hpp"
#include "rall/core/tracking/track_sequence.hpp"

namespace rall::test::tracking {

using namespace rall::core;

constexpr double kDeg = M_PI / 180.0;

// 600 m square: random blocks, so every place looks different.
struct BlockMap : rall::test::BlockMap {
  BlockMap() : rall::test::BlockMap(1200, 1800, 14, 24, 21) {}
};

inline ModelConfig tracking_config() {
  ModelConfig c = preset_config("quick");  // 5^3 over ±4 m / ±4°
  c.image_px = 128;
  c.patch_grid = 4;
  c.threads = 1;
  return c;
}

inline Pose2 route(int frame) {
  return {-100.0 + 2.5 * frame, 20.0 * std::sin(0.02 * frame), 0.3 + 0.01 * frame};
}

inline double distance(const Pose2& a, const Pose2& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// The block map as a sequence: frame f's scan is the map seen from route(f) (its stamp carries
// the frame), the recorded odometry is the route's own steps.
class BlockMapSource : public TrackingSource {
 public:
  BlockMapSource(const BlockMap& map, const ModelConfig& config) : map_(map), config_(config) {}
  PolarScan scan(int frame) override {
    PolarScan s;
    s.stamp_ns = frame;
    return s;
  }
  Pose2 ground_truth(int frame) const override { return route(frame); }
  Pose2 recorded_step(int frame) const override { return between(route(frame - 1), route(frame)); }
  cv::Mat model_scan(const PolarScan& scan) override {
    return map_crop(route(static_cast<int>(scan.stamp_ns)));
  }
  cv::Mat map_crop(const Pose2& pose) const override {
    return model_map_crop(map_.image, map_.info, pose, config_);
  }

 private:
  const BlockMap& map_;
  ModelConfig config_;
};

inline TrackSequenceOptions kidnapped_run() {
  TrackSequenceOptions options;
  options.first_frame = 2;
  options.end_frame = 26;
  options.odometry = OdometrySource::kRecorded;
  options.tracker.lost_std_fraction = 0.8;
  options.kidnap_frame = 10;
  options.kidnap = {15.0, 0.0, 10.0 * kDeg};
  return options;
}

}  // namespace rall::test::tracking
