// CLI11 wiring of `rall reproduce plan | tables | slurm`.
#include <memory>

#include "cli_registry.hpp"
#include "commands/reproduce.hpp"
#include "rall/tools/reproduce_plan.hpp"

namespace rall::tools {

std::vector<RegisteredCommand> register_reproduce_commands(CLI::App& app) {
  auto* reproduce = app.add_subcommand(
      "reproduce", "Plan every run of the paper's tables, merge what finished, scale out");
  reproduce->require_subcommand(1);

  auto pa = std::make_shared<ReproducePlanArgs>();
  auto* plan = reproduce->add_subcommand(
      "plan", "Write RUNS/plan.json, jobs.txt and jobs-<stage>.txt (finished jobs left out)");
  plan->add_option("--data", pa->data, "The shared data folder (rall-official/, samples)")
      ->required()
      ->check(CLI::ExistingDirectory);
  plan->add_option("--profile", pa->profile, reproduce_profile_names())
      ->required()
      ->check(CLI::IsMember({"smoke", "short", "full", "ablation", "offsets"}));
  plan->add_option("--out", pa->out, "RUNS: the folder every job writes under")->required();
  plan->add_option("--rall", pa->rall, "The binary the jobs call (default: this one)");
  plan->add_option("--models", pa->models, "Folder of the models to pin (default: results/models)");
  plan->add_option("--odometry", pa->odometry, "What drives the filter: icp (ours) | file")
      ->check(CLI::IsMember({"icp", "file"}))
      ->capture_default_str();
  plan->add_option("--threads", pa->threads, "Threads of each job")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  plan->add_option("--sequences", pa->sequences, "Only these test sequences (comma separated)")
      ->delimiter(',');
  plan->add_option("--train-steps", pa->train_steps, "ablation: l12 steps per variant");
  plan->add_option("--l3-steps", pa->l3_steps, "ablation: l3 steps of variant D");
  plan->add_option("--samples-per-job", pa->samples_per_job, "offsets: search samples per job");

  auto ta = std::make_shared<ReproduceTablesArgs>();
  auto* tables = reproduce->add_subcommand(
      "tables", "Merge the finished runs of RUNS into every table (json, md, tex) and plots");
  tables->add_option("--runs", ta->runs, "RUNS (with plan.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  tables->add_option("--out", ta->out, "Folder for the tables")->required();
  tables->add_option("--paper", ta->paper, "paper_values.json (default: results/ of the source)");
  tables->add_flag("--no-plots", ta->no_plots, "Tables only");

  auto sa = std::make_shared<ReproduceSlurmArgs>();
  auto* slurm = reproduce->add_subcommand(
      "slurm", "RUNS/slurm/stage-<k>.sbatch arrays and submit.sh (stages chained, afterany)");
  slurm->add_option("--runs", sa->runs, "RUNS (with plan.json and jobs-<k>.txt)")
      ->required()
      ->check(CLI::ExistingDirectory);
  slurm->add_option("--partition", sa->options.partition, "Slurm partition");
  slurm->add_option("--time", sa->options.time_limit, "Time limit per task")->capture_default_str();
  slurm->add_option("--cpus-per-task", sa->options.cpus_per_task, "Default: the plan's threads");
  slurm->add_option("--mem", sa->options.memory, "Memory per task")->capture_default_str();
  slurm->add_option("--max-parallel", sa->options.max_parallel,
                    "At most this many tasks of a stage at once (0: as many as fit)")
      ->check(CLI::NonNegativeNumber);

  return {{plan, [pa] { return run_reproduce_plan(*pa); }},
          {tables, [ta] { return run_reproduce_tables(*ta); }},
          {slurm, [sa] { return run_reproduce_slurm(*sa); }}};
}

}  // namespace rall::tools
