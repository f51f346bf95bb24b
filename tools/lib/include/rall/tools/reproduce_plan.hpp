#pragma once
// `rall reproduce plan`: every run the paper's tables need, as self-contained shell commands in
// dependency stages, for any engine that runs a list of commands (GNU parallel, Slurm arrays,
// a plain loop). The plan is data (plan.json); the job files are one command per line.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rall::tools {

enum class ReproduceProfile { kSmoke, kShort, kFull, kAblation, kOffsets };
ReproduceProfile reproduce_profile_from_name(const std::string& name);  // throws on unknown
std::string reproduce_profile_name(ReproduceProfile profile);
std::string reproduce_profile_names();  // "smoke|short|full|ablation|offsets"

enum class JobKind { kDataset, kTrain, kTrack, kSearch, kRealTable };
std::string job_kind_name(JobKind kind);  // "dataset", "train", "track", "search", "real"

// The tables a `rall table real` job is for (its meta.table), so the merge finds each report.
inline constexpr char kRealBesideTracking[] = "real beside the tracking models";
inline constexpr char kRealBesideOffsets[] = "real beside the large offsets";
inline constexpr char kArchitectureAblation[] = "architecture_ablation";
inline constexpr char kConfigurationAblation[] = "configuration_ablation";

struct PlanOptions {
  ReproduceProfile profile = ReproduceProfile::kSmoke;
  std::filesystem::path data;    // the shared data folder: rall-official/, robotcar-sample/ ...
  std::filesystem::path runs;    // RUNS: every job writes under it
  std::filesystem::path models;  // folder of the committed models (results/models)
  std::string rall;              // the binary the jobs call (absolute path or a name on PATH)
  std::string odometry = "icp";  // what drives the filter: ours (icp) or the release's (file)
  int threads = 1;               // torch / render threads of each job
  std::vector<std::string> sequences;  // restrict the profile's sequences (empty: all of them)
  int train_steps = 0;                 // ablation: l12 steps per variant (0: the profile's default)
  int l3_steps = 0;                    // ablation: l3 steps of variant D (0: the profile's default)
  int samples_per_job = 0;             // offsets: search samples per job (0: the profile's default)
};

struct PlannedJob {
  std::string id;  // unique, also the log name: logs/<id>.log
  JobKind kind = JobKind::kTrack;
  int stage = 0;                  // depends only on jobs of lower stages
  std::vector<std::string> args;  // the rall arguments, without the binary
  std::string report;             // relative to RUNS: the file whose provenance proves it done
  std::vector<std::string> depends_on;  // job ids
  nlohmann::json meta;                  // sequence, method, group, variant ... for the tables
  bool done = false;                    // set by mark_finished_jobs
};

struct ReproducePlan {
  PlanOptions options;
  std::vector<PlannedJob> jobs;
  nlohmann::json models = nlohmann::json::object();  // name -> {path (in RUNS), sha256, source}
  nlohmann::json profile_facts = nlohmann::json::object();  // frames, budgets, disk, timing
  std::vector<std::filesystem::path> files_to_write;  // configs the jobs read (written by plan)
};

// The jobs of a profile. Copies the models it pins into RUNS/models/<name>/ (the model file,
// training.json and config.json, when absent or changed)
// and writes the model configs of the ablation variants into RUNS/configs. Throws
// base::InputError naming what is missing (a model file, the release folder).
ReproducePlan make_reproduce_plan(const PlanOptions& options);

// Whether a job's report exists with provenance.command equal to the job's arguments (the
// binary's path aside) and every hashed input unchanged; `why` says what differs. kAll: an
// input that is gone makes the job unfinished (the plan reruns it); kWherePresent: only inputs
// present here are checked (merging a copy of the reports without the sequences).
enum class InputCheck { kAll, kWherePresent };
bool job_is_finished(const PlannedJob& job, const std::filesystem::path& runs, std::string* why,
                     InputCheck check = InputCheck::kAll);
void mark_finished_jobs(ReproducePlan& plan);

// The shell line of a job: cd RUNS && RALL ARGS > logs/ID.log 2>&1.
std::string job_command(const ReproducePlan& plan, const PlannedJob& job);

// RUNS/plan.json (every job, done or not), RUNS/jobs.txt (the jobs left, by stage) and
// RUNS/jobs-<k>.txt for every stage k (possibly empty), each atomically; RUNS/logs/.
void write_reproduce_plan(const ReproducePlan& plan);
nlohmann::json plan_to_json(const ReproducePlan& plan);

// RUNS/slurm/stage-<k>.sbatch (an array over jobs-<k>.txt) and RUNS/slurm/submit.sh, which
// submits the stages chained with --dependency=afterany (a failed task does not stall the next
// stage). Stages with no job left are left out of submit.sh. Returns the files written.
struct SlurmOptions {
  std::string partition;  // empty: the cluster's default
  std::string time_limit = "04:00:00";
  int cpus_per_task = 0;  // 0: the plan's threads per job
  std::string memory = "8G";
  int max_parallel = 0;  // > 0: at most this many tasks of a stage at once (the array's %N)
};
std::vector<std::filesystem::path> write_slurm_scripts(const std::filesystem::path& runs,
                                                       const SlurmOptions& options);

}  // namespace rall::tools
