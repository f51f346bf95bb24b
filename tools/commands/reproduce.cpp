// `rall reproduce plan | tables | slurm`: thin wrappers over tools/lib's plan, merge and Slurm
// writers.
#include "commands/reproduce.hpp"
#include "rall/tools/data_home.hpp"

#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "rall/tools/reproduce_tables.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

int run_reproduce_plan(const ReproducePlanArgs& args) {
  PlanOptions o;
  o.profile = reproduce_profile_from_name(args.profile);
  o.data = fs::absolute(args.data).lexically_normal();
  o.runs = fs::absolute(args.out).lexically_normal();
  o.models = args.models.empty() ? results_file("models") : fs::path(args.models);
  o.rall = args.rall.empty() ? fs::canonical("/proc/self/exe").string() : args.rall;
  o.odometry = args.odometry;
  o.threads = args.threads;
  o.sequences = args.sequences;
  o.train_steps = args.train_steps;
  o.l3_steps = args.l3_steps;
  o.samples_per_job = args.samples_per_job;
  ReproducePlan plan = make_reproduce_plan(o);
  mark_finished_jobs(plan);
  write_reproduce_plan(plan);

  std::map<int, std::pair<int, int>> per_stage;  // stage -> (left, done)
  for (const PlannedJob& job : plan.jobs) {
    auto& [left, done] = per_stage[job.stage];
    (job.done ? done : left) += 1;
  }
  std::cout << "rall reproduce plan: profile " << args.profile << ", " << plan.jobs.size()
            << " jobs -> " << (o.runs / "plan.json").string() << "\n";
  for (const auto& [stage, counts] : per_stage)
    std::cout << "  stage " << stage << ": " << counts.first << " to run, " << counts.second
              << " finished -> jobs-" << stage << ".txt\n";
  std::cout << "run: for k in $(seq 0 " << (per_stage.empty() ? 0 : per_stage.rbegin()->first)
            << "); do parallel -j "
            << std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(o.threads))
            << " < " << (o.runs / "jobs-$k.txt").string() << "; done\n"
            << "then: rall reproduce tables --runs " << o.runs.string() << " --out DIR\n";
  return 0;
}

int run_reproduce_tables(const ReproduceTablesArgs& args) {
  const fs::path paper =
      args.paper.empty() ? results_file("paper_values.json") : fs::path(args.paper);
  const ReproduceTablesSummary s = reproduce_tables(args.runs, args.out, paper, !args.no_plots);
  std::cout << "rall reproduce tables: " << s.finished << " of " << s.planned << " runs finished; "
            << s.tables.size() << " tables -> " << args.out << "\n";
  for (const std::string& t : s.tables) std::cout << "  " << t << "\n";
  if (!s.missing.empty()) {
    std::cout << s.missing.size() << " runs missing (listed in "
              << (fs::path(args.out) / "missing_runs.json").string() << "):\n";
    for (std::size_t i = 0; i < s.missing.size() && i < 20; ++i)
      std::cout << "  " << s.missing[i] << "\n";
    if (s.missing.size() > 20) std::cout << "  ...\n";
  }
  return 0;
}

int run_reproduce_slurm(const ReproduceSlurmArgs& args) {
  const auto files = write_slurm_scripts(args.runs, args.options);
  std::cout << "rall reproduce slurm: " << files.size() << " files in "
            << (fs::path(args.runs) / "slurm").string() << "; submit with "
            << (fs::path(args.runs) / "slurm" / "submit.sh").string() << "\n";
  return 0;
}

}  // namespace rall::tools
