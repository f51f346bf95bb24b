#pragma once
// What `rall track` writes: est.txt (release format, x y theta per frame), cov.txt (9 numbers
// per frame), timings.csv, track.png (estimate and GT on the map), error.png (error along the
// distance travelled), track_error.png (the estimate coloured by its error), errors.csv (per
// frame: distance, errors, GT pose) and report.json (the metrics module's evaluation plus method,
// timings, divergence, NIS and provenance).
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "commands/sequence_inputs.hpp"
#include "rall/core/model_config.hpp"
#include "rall/core/pose2.hpp"

namespace rall::tools {

struct FrameTiming {
  double io_ms = 0;           // reading (or rendering) the radar frame: not part of the pipeline
  double odometry_ms = 0;     // ICP radar odometry
  double inputs_ms = 0;       // scan to cartesian + map crop at the model's size
  double measurement_ms = 0;  // the measurement model (networks or MAD)
  double filter_ms = 0;       // predict + update
  double search_ms = 0;       // large-offset search of a recovery (0 on most frames)
  double pipeline_ms() const {
    return odometry_ms + inputs_ms + measurement_ms + filter_ms + search_ms;
  }
};

struct TrackRecord {
  core::ModelConfig config;
  std::vector<core::Pose2> estimates, gt;
  std::vector<Eigen::Matrix3d> covariances;
  std::vector<double> nis;      // Kalman updates only
  std::vector<int> recoveries;  // frames where the large-offset search restarted the filter
  std::vector<FrameTiming> timings;
};

struct TrackMethod {
  std::string filter, measurement, training, label, odometry, weights;
  int particles = 0;
  int threads = 0;        // torch threads of the measurement
  std::string precision;  // of the network measurement (fp32 | bf16); "" without one
  bool recovery = false;
  double odom_sigma_m = 0, odom_sigma_deg = 0;
};

void write_track_outputs(const std::filesystem::path& out, const SequenceInputs& inputs,
                         const TrackMethod& method, const TrackRecord& record, int first, int end,
                         double diverge_frames);

}  // namespace rall::tools
