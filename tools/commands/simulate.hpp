#pragma once
// `rall simulate`, `rall dataset build` and `rall dataset info`: simulated sequences in the real
// RobotCar / MulRan layouts, the named benchmark sequences, and a summary of any sequence.
#include <cstdint>
#include <string>
#include <vector>

#include "rall/datasets/sequence_kinds.hpp"

namespace rall::tools {

struct SimulateArgs {
  std::string map, poses, odometry, sensor = "cts350x", frames, out, params;
  datasets::SequenceLayout layout = datasets::SequenceLayout::kRobotCar;
  std::string vegetation;
  std::string name;
  uint64_t seed = 1;
  int threads = 2;
  bool describe_only = false;
  bool quiet = false;
};
int run_simulate(const SimulateArgs& args);

struct DatasetBuildArgs {
  std::string name, data, out, frames, params;
  int threads = 2;
  bool describe_only = false;
  bool quiet = false;
};
int run_dataset_build(const DatasetBuildArgs& args);

struct DatasetInitArgs {
  std::string data, map, name, out;
  datasets::SequenceLayout layout = datasets::SequenceLayout::kRobotCar;
  std::vector<double> gt_to_map, utm_origin;
};
// Writes OUT/sequence.json (OUT defaults to DATA) describing a real download.
int run_dataset_init(const DatasetInitArgs& args);

struct DatasetInfoArgs {
  std::string dir;
  bool json = false;
};
int run_dataset_info(const DatasetInfoArgs& args);

}  // namespace rall::tools
