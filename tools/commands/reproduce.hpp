#pragma once
// `rall reproduce`: plan, tables, slurm.
#include <string>
#include <vector>

#include "rall/tools/reproduce_plan.hpp"

namespace rall::tools {

struct ReproducePlanArgs {
  std::string data, profile, out, rall, models, odometry = "icp";
  int threads = 1, train_steps = 0, l3_steps = 0, samples_per_job = 0;
  std::vector<std::string> sequences;
};
int run_reproduce_plan(const ReproducePlanArgs& args);

struct ReproduceTablesArgs {
  std::string runs, out, paper;
  bool no_plots = false;
};
int run_reproduce_tables(const ReproduceTablesArgs& args);

struct ReproduceSlurmArgs {
  std::string runs;
  SlurmOptions options;
};
int run_reproduce_slurm(const ReproduceSlurmArgs& args);

}  // namespace rall::tools
