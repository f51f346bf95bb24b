// `rall reproduce slurm`: one sbatch array per stage of a plan, chained with afterany.
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/tools/reproduce_plan.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

std::size_t count_lines(const fs::path& file) {
  std::ifstream in(file);
  std::size_t lines = 0;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) ++lines;
  return lines;
}

std::string stage_script(const fs::path& runs, int stage, std::size_t tasks, int cpus,
                         const SlurmOptions& o) {
  const std::string jobs = (runs / ("jobs-" + std::to_string(stage) + ".txt")).string();
  std::string s = "#!/usr/bin/env bash\n";
  s += "# Stage " + std::to_string(stage) + " of the plan in " + runs.string() +
       ": task i runs line i of jobs-" + std::to_string(stage) + ".txt.\n";
  s += "#SBATCH --job-name=rall-stage-" + std::to_string(stage) + "\n";
  s += "#SBATCH --array=1-" + std::to_string(tasks) +
       (o.max_parallel > 0 ? "%" + std::to_string(o.max_parallel) : "") + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(cpus) + "\n";
  s += "#SBATCH --mem=" + o.memory + "\n";
  s += "#SBATCH --time=" + o.time_limit + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  s += "#SBATCH --output=" + (runs / "logs" / "slurm-%A_%a.out").string() + "\n";
  s += "set -euo pipefail\n";
  s += "line=$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" '" + jobs + "')\n";
  s += "[ -n \"$line\" ] || { echo \"no line ${SLURM_ARRAY_TASK_ID} in " + jobs +
       "\" >&2; exit 2; }\n";
  s += "exec bash -c \"$line\"\n";
  return s;
}

}  // namespace

std::vector<fs::path> write_slurm_scripts(const fs::path& runs, const SlurmOptions& o) {
  const fs::path plan_file = runs / "plan.json";
  std::ifstream in(plan_file);
  if (!in)
    base::throw_input_error(plan_file.string(), 0,
                            "no plan here (run `rall reproduce plan --out RUNS` first)");
  const nlohmann::json plan = nlohmann::json::parse(in, nullptr, false);
  if (plan.is_discarded() || !plan.contains("stages"))
    base::throw_input_error(plan_file.string(), 0, "not a plan (no \"stages\")");
  const int stages = plan.at("stages").get<int>();
  const int cpus = o.cpus_per_task > 0 ? o.cpus_per_task : plan.value("threads_per_job", 1);
  const fs::path dir = runs / "slurm";
  std::vector<fs::path> written;
  std::string submit =
      "#!/usr/bin/env bash\n"
      "# Submits every stage of the plan that has jobs left, each after the one before has\n"
      "# ended (afterany: a failed task does not stall the next stage; `rall reproduce tables`\n"
      "# merges what finished and lists the rest). Rerun `rall reproduce plan` first to drop\n"
      "# finished jobs.\n"
      "# --wait: block until the last stage has ended (a 1-CPU job queued after it).\n"
      "set -euo pipefail\n"
      "cd \"$(dirname \"$0\")\"\n"
      "wait_for_end=0\n"
      "case \"${1:-}\" in --wait) wait_for_end=1 ;; \"\") ;; *) echo \"usage: $0 [--wait]\" >&2; "
      "exit 2 ;; esac\n";
  std::string submissions;
  std::size_t total_tasks = 0;
  for (int k = 0; k < stages; ++k) {
    const std::size_t tasks = count_lines(runs / ("jobs-" + std::to_string(k) + ".txt"));
    if (tasks == 0) continue;
    const std::string name = "stage-" + std::to_string(k) + ".sbatch";
    base::write_text_atomically(dir / name, stage_script(fs::absolute(runs), k, tasks, cpus, o));
    written.push_back(dir / name);
    total_tasks += tasks;
    submissions += "id=$(sbatch --parsable ${previous:+--dependency=afterany:$previous} " + name +
              ")\nprevious=${id%%;*}\necho \"stage " + std::to_string(k) + ": job $previous (" +
              std::to_string(tasks) + " tasks)\"\n";
  }
  if (total_tasks == 0) {
    submit += "echo \"nothing left to run: every job of the plan in " + fs::absolute(runs).string() +
              " has finished; merge with rall reproduce tables\"\nexit 0\n";
  } else {
    submit +=
        "command -v sbatch > /dev/null || { echo \"submit.sh: sbatch not found: no Slurm here "
        "(scripts/slurm_local.sh start brings up a one-node cluster; without Slurm run the "
        "stages with GNU parallel, see plan.json)\" >&2; exit 2; }\n"
        "previous=\"\"\n" +
        submissions +
        "if [ \"$wait_for_end\" = 1 ]; then\n"
        "  echo \"waiting for job $previous and the stages before it to end\"\n"
        "  sbatch --wait --quiet --job-name=rall-wait --dependency=afterany:$previous --ntasks=1 "
        "--mem=16M --time=00:01:00 --output=/dev/null --wrap=true\n"
        "fi\n";
  }
  base::write_text_atomically(dir / "submit.sh", submit);
  fs::permissions(dir / "submit.sh", fs::perms::owner_exec | fs::perms::group_exec,
                  fs::perm_options::add);
  written.push_back(dir / "submit.sh");
  return written;
}

}  // namespace rall::tools
