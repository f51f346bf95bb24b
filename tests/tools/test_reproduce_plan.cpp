// `rall reproduce plan`: profiles, stages, the finished-job rule and the Slurm scripts.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>

#include "rall/base/atomic_write.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/reproduce_plan.hpp"
#include "shared_data.hpp"

namespace rall::tools {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rall_reproduce_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Two stand-in model files: the plan only copies and hashes them.
fs::path fake_models(const fs::path& root) {
  for (const char* name : {"quick-l12", "quick-l12-l3"}) {
    fs::create_directories(root / name);
    base::write_text_atomically(root / name / "model.safetensors",
                                std::string("weights of ") + name);
  }
  return root;
}

PlanOptions options_for(ReproduceProfile profile, const fs::path& data, const fs::path& dir) {
  PlanOptions o;
  o.profile = profile;
  o.data = data;
  o.runs = dir / "runs";
  o.models = fake_models(dir / "models");
  o.rall = "/opt/rall dir/rall";  // a space: the job line must quote it
  return o;
}

std::size_t count_kind(const ReproducePlan& plan, JobKind kind) {
  std::size_t n = 0;
  for (const PlannedJob& j : plan.jobs) n += j.kind == kind;
  return n;
}

void expect_stages_consistent(const ReproducePlan& plan) {
  std::map<std::string, int> stage_of;
  for (const PlannedJob& j : plan.jobs) EXPECT_TRUE(stage_of.emplace(j.id, j.stage).second) << j.id;
  for (const PlannedJob& j : plan.jobs)
    for (const std::string& d : j.depends_on) {
      ASSERT_TRUE(stage_of.count(d)) << j.id << " depends on unknown " << d;
      EXPECT_LT(stage_of[d], j.stage) << j.id << " and " << d;
    }
}

TEST(ReproducePlan, ProfilesHaveTheirJobsInConsistentStages) {
  RALL_REQUIRE_SHARED_DATA(data, "");
  const fs::path dir = fresh_dir("profiles");
  const ReproducePlan smoke = make_reproduce_plan(options_for(ReproduceProfile::kSmoke, data, dir));
  EXPECT_EQ(count_kind(smoke, JobKind::kDataset), 2u);
  EXPECT_EQ(count_kind(smoke, JobKind::kTrack), 4u);
  expect_stages_consistent(smoke);

  const ReproducePlan short_plan =
      make_reproduce_plan(options_for(ReproduceProfile::kShort, data, dir));
  EXPECT_EQ(count_kind(short_plan, JobKind::kDataset), 13u);
  EXPECT_EQ(count_kind(short_plan, JobKind::kTrack), 65u);
  EXPECT_EQ(count_kind(short_plan, JobKind::kRealTable), 1u);
  expect_stages_consistent(short_plan);
  for (const PlannedJob& j : short_plan.jobs)
    if (j.kind == JobKind::kTrack) {
      const auto odometry = std::find(j.args.begin(), j.args.end(), "--odometry");
      ASSERT_NE(odometry, j.args.end()) << j.id;
      EXPECT_EQ(*(odometry + 1), "icp");
    }

  const ReproducePlan offsets =
      make_reproduce_plan(options_for(ReproduceProfile::kOffsets, data, dir));
  expect_stages_consistent(offsets);
  for (const json& group : offsets.profile_facts["offsets"]["groups"])
    EXPECT_GT(group["samples_planned"].get<int>(), group["paper_samples_at_least"].get<int>());

  PlanOptions ablation_options = options_for(ReproduceProfile::kAblation, data, dir);
  ablation_options.train_steps = 40;
  const ReproducePlan ablation = make_reproduce_plan(ablation_options);
  expect_stages_consistent(ablation);
  // The warm start, A, B, C, D and the models of the grids 3^3, 7^3, 9^3.
  EXPECT_EQ(count_kind(ablation, JobKind::kTrain), 8u);
  EXPECT_EQ(count_kind(ablation, JobKind::kRealTable), 5u);  // A-D, and one per grid
  EXPECT_TRUE(fs::exists(ablation_options.runs / "configs" / "grid-9-6.json"));
  EXPECT_EQ(ablation.profile_facts["training"]["l12_steps_per_variant"], 40);
  EXPECT_TRUE(fs::exists(ablation_options.runs / "configs" / "ablation-B.json"));
}

TEST(ReproducePlan, PinsModelsByHashAndQuotesTheBinary) {
  RALL_REQUIRE_SHARED_DATA(data, "");
  const fs::path dir = fresh_dir("pins");
  const PlanOptions o = options_for(ReproduceProfile::kSmoke, data, dir);
  const ReproducePlan plan = make_reproduce_plan(o);
  ASSERT_TRUE(plan.models.contains("quick-l12"));
  EXPECT_EQ(plan.models["quick-l12"]["sha256"],
            sha256_file(o.models / "quick-l12" / "model.safetensors"));
  EXPECT_EQ(sha256_file(o.runs / "models" / "quick-l12" / "model.safetensors"),
            plan.models["quick-l12"]["sha256"].get<std::string>());
  const std::string line = job_command(plan, plan.jobs.back());
  EXPECT_NE(line.find("'/opt/rall dir/rall' track "), std::string::npos) << line;
  EXPECT_NE(line.find("> logs/" + plan.jobs.back().id + ".log 2>&1"), std::string::npos) << line;
}

// A report as the job would write it, hashing `input`.
void write_report(const fs::path& runs, const PlannedJob& job, const std::string& binary,
                  const fs::path& input) {
  std::string command = binary;
  for (const std::string& a : job.args) command += " " + a;
  const json report = {
      {"provenance",
       {{"command", command},
        {"inputs", {{input.lexically_relative(runs).string(), sha256_file(input)}}}}}};
  base::write_text_atomically(runs / job.report, report.dump());
}

TEST(ReproducePlan, AJobIsFinishedOnlyWithItsCommandAndUnchangedInputs) {
  const fs::path runs = fresh_dir("finished");
  const fs::path input = runs / "sequences" / "s" / "sequence.json";
  base::write_text_atomically(input, "{\"name\": \"s\"}");
  PlannedJob job;
  job.id = "track-s-ro";
  job.args = {"track", "--sequence", "sequences/s", "--filter", "ro", "--out", "track/s-ro"};
  job.report = "track/s-ro/report.json";
  std::string why;
  EXPECT_FALSE(job_is_finished(job, runs, &why));
  EXPECT_EQ(why, "no report");

  write_report(runs, job, "/another/path/to/rall", input);  // the binary's path does not matter
  EXPECT_TRUE(job_is_finished(job, runs, &why)) << why;

  PlannedJob other = job;
  other.args.back() = "track/s-ro2";
  EXPECT_FALSE(job_is_finished(other, runs, &why));
  EXPECT_EQ(why, "made by another command");

  base::write_text_atomically(input, "{\"name\": \"changed\"}");
  EXPECT_FALSE(job_is_finished(job, runs, &why));
  EXPECT_NE(why.find("changed"), std::string::npos) << why;

  fs::remove(input);
  EXPECT_FALSE(job_is_finished(job, runs, &why, InputCheck::kAll));
  EXPECT_TRUE(job_is_finished(job, runs, &why, InputCheck::kWherePresent)) << why;
}

TEST(ReproducePlan, ATrainJobIsFinishedOnlyWithItsModel) {
  const fs::path runs = fresh_dir("train-finished");
  const fs::path input = runs / "sequences" / "s" / "sequence.json";
  base::write_text_atomically(input, "{\"name\": \"s\"}");
  PlannedJob job;
  job.id = "train-x";
  job.kind = JobKind::kTrain;
  job.args = {"train", "--stage", "l12", "--train", "sequences/s", "--out", "train/x"};
  job.report = "train/x/train_report.json";
  write_report(runs, job, "rall", input);
  json report = json::parse(std::ifstream(runs / job.report));
  report["model"] = "train/x/model.safetensors";
  base::write_text_atomically(runs / job.report, report.dump());
  std::string why;
  EXPECT_FALSE(job_is_finished(job, runs, &why));
  EXPECT_EQ(why, "its model 'train/x/model.safetensors' is missing");
  // Tables merge from copies without model files: there the report is enough.
  EXPECT_TRUE(job_is_finished(job, runs, &why, InputCheck::kWherePresent)) << why;
  base::write_text_atomically(runs / "train/x/model.safetensors", "weights");
  EXPECT_TRUE(job_is_finished(job, runs, &why)) << why;
}

TEST(ReproducePlan, JobFilesLeaveFinishedJobsOutAndSlurmScriptsParse) {
  RALL_REQUIRE_SHARED_DATA(data, "");
  const fs::path dir = fresh_dir("files");
  ReproducePlan plan = make_reproduce_plan(options_for(ReproduceProfile::kSmoke, data, dir));
  const fs::path runs = plan.options.runs;
  // Pretend both dataset builds finished.
  for (PlannedJob& job : plan.jobs)
    if (job.kind == JobKind::kDataset) job.done = true;
  write_reproduce_plan(plan);
  auto lines = [](const fs::path& file) {
    std::ifstream in(file);
    std::vector<std::string> out;
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  EXPECT_TRUE(lines(runs / "jobs-0.txt").empty());
  EXPECT_EQ(lines(runs / "jobs-1.txt").size(), 4u);
  EXPECT_EQ(lines(runs / "jobs.txt").size(), 4u);
  EXPECT_TRUE(fs::is_directory(runs / "logs"));

  const auto files = write_slurm_scripts(runs, SlurmOptions{});
  ASSERT_EQ(files.size(), 2u);  // stage 1 only (stage 0 has nothing left), and submit.sh
  std::ifstream submit(runs / "slurm" / "submit.sh");
  const std::string text((std::istreambuf_iterator<char>(submit)), {});
  EXPECT_NE(text.find("--dependency=afterany:"), std::string::npos);
  EXPECT_EQ(text.find("stage-0.sbatch"), std::string::npos);
  std::ifstream stage(runs / "slurm" / "stage-1.sbatch");
  const std::string stage_text((std::istreambuf_iterator<char>(stage)), {});
  EXPECT_NE(stage_text.find("#SBATCH --array=1-4"), std::string::npos) << stage_text;
  for (const fs::path& f : files)
    EXPECT_EQ(std::system(("bash -n '" + f.string() + "'").c_str()), 0) << f;
  SlurmOptions throttled;
  throttled.max_parallel = 1;  // one task of a stage at a time (the array's %1)
  write_slurm_scripts(runs, throttled);
  std::ifstream again(runs / "slurm" / "stage-1.sbatch");
  const std::string again_text((std::istreambuf_iterator<char>(again)), {});
  EXPECT_NE(again_text.find("#SBATCH --array=1-4%1\n"), std::string::npos) << again_text;
}

TEST(ReproducePlan, UnknownProfileAndSequenceAreClearErrors) {
  EXPECT_THROW(reproduce_profile_from_name("huge"), std::invalid_argument);
  EXPECT_EQ(reproduce_profile_from_name("short"), ReproduceProfile::kShort);
  RALL_REQUIRE_SHARED_DATA(data, "");
  PlanOptions o = options_for(ReproduceProfile::kShort, data, fresh_dir("unknown"));
  o.sequences = {"oxford-sim-01"};  // training only, not a test sequence
  EXPECT_THROW(make_reproduce_plan(o), std::invalid_argument);
}

}  // namespace
}  // namespace rall::tools
