// Trajectory, odometry-step, covariance and stamps files (metrics/trajectory_io).
#include "fuzz_input.hpp"
#include "rall/metrics/trajectory_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace rall::metrics;
  const auto path = rall::fuzz::write_input(data, size, ".txt");
  for (TrajectoryFormat f :
       {TrajectoryFormat::kRall, TrajectoryFormat::kKitti, TrajectoryFormat::kTum})
    rall::fuzz::refused_is_fine([&] { read_trajectory(path, f); });
  rall::fuzz::refused_is_fine([&] { detect_trajectory_format(path); });
  rall::fuzz::refused_is_fine([&] { read_odometry_steps(path); });
  rall::fuzz::refused_is_fine([&] { read_covariances(path); });
  rall::fuzz::refused_is_fine([&] { read_stamps_file(path, 1e-6); });
  return 0;
}
