#pragma once
// What a tracked sequence leaves behind, frame by frame (track_sequence.hpp makes it; the
// reports of tools/commands/track_outputs.hpp are made from it).
#include <vector>

#include <Eigen/Core>

#include "rall/core/pose2.hpp"

namespace rall::core {

struct FrameTiming {
  double io_ms = 0;           // reading (or rendering) the radar frame: not part of the pipeline
  double odometry_ms = 0;     // ICP radar odometry
  double inputs_ms = 0;       // scan to cartesian + map crop at the model's size
  double measurement_ms = 0;  // the measurement model (networks or MAD)
  double filter_ms = 0;       // predict + update
  double search_ms = 0;       // large-offset search of a recovery (0 on most frames)
  // The loop's elapsed time for this frame, from the previous frame's estimate to this one's:
  // everything above, io included, less what ran on the second thread while the loop measured.
  double wall_ms = 0;
  double pipeline_ms() const {
    return odometry_ms + inputs_ms + measurement_ms + filter_ms + search_ms;
  }
};

struct TrackRecord {
  std::vector<Pose2> estimates, gt;  // per frame, map frame
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<double> nis;      // Kalman updates only
  std::vector<int> recoveries;  // frames where the large-offset search restarted the filter
  std::vector<FrameTiming> timings;
};

}  // namespace rall::core
