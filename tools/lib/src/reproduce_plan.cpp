// plan.json and the job files of `rall reproduce plan`, and which jobs are finished already.
#include "rall/tools/reproduce_plan.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>

#include "rall/base/atomic_write.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::vector<std::string> split_on_spaces(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

// Single quotes unless the word is made of characters the shell leaves alone.
std::string shell_word(const std::string& word) {
  const bool plain = !word.empty() && word.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_./:=+-,@%") == std::string::npos;
  if (plain) return word;
  std::string out = "'";
  for (char c : word) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

int stage_count(const ReproducePlan& plan) {
  int stages = 0;
  for (const PlannedJob& job : plan.jobs) stages = std::max(stages, job.stage + 1);
  return stages;
}

}  // namespace

bool job_is_finished(const PlannedJob& job, const fs::path& runs, std::string* why,
                     InputCheck check) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  const fs::path report = runs / job.report;
  std::ifstream in(report);
  if (!in) return fail("no report");
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("provenance")) return fail("report without provenance");
  const json& provenance = j["provenance"];
  std::vector<std::string> recorded = split_on_spaces(provenance.value("command", ""));
  if (!recorded.empty()) recorded.erase(recorded.begin());  // the binary: any path to it
  // --resume says how a killed run continues, not what it computes.
  auto without_resume = [](std::vector<std::string> args) {
    args.erase(std::remove(args.begin(), args.end(), "--resume"), args.end());
    return args;
  };
  if (without_resume(recorded) != without_resume(job.args)) return fail("made by another command");
  const json inputs = provenance.value("inputs", json::object());
  for (const auto& [path, hash] : inputs.items()) {
    fs::path input(path);
    if (input.is_relative()) input = runs / input;
    if (!fs::exists(input)) {
      if (check == InputCheck::kWherePresent) continue;
      return fail("input " + path + " is gone");
    }
    if (sha256_file(input) != hash.get<std::string>()) return fail("input " + path + " changed");
  }
  // Later jobs read a train job's model, so its report alone does not finish it (a run killed
  // between the two, or a copy without model files, must train again).
  if (job.kind == JobKind::kTrain && check == InputCheck::kAll) {
    const std::string model = j.value("model", "");
    if (model.empty() || !fs::exists(runs / model))
      return fail("its model '" + model + "' is missing");
  }
  return true;
}

void mark_finished_jobs(ReproducePlan& plan) {
  for (PlannedJob& job : plan.jobs) job.done = job_is_finished(job, plan.options.runs, nullptr);
}

std::string job_command(const ReproducePlan& plan, const PlannedJob& job) {
  std::string line = "cd " +
                     shell_word(fs::absolute(plan.options.runs).lexically_normal().string()) +
                     " && " + shell_word(plan.options.rall);
  for (const std::string& arg : job.args) line += " " + shell_word(arg);
  return line + " > " + shell_word("logs/" + job.id + ".log") + " 2>&1";
}

json plan_to_json(const ReproducePlan& plan) {
  json jobs = json::array();
  for (const PlannedJob& job : plan.jobs) {
    jobs.push_back({{"id", job.id},
                    {"kind", job_kind_name(job.kind)},
                    {"stage", job.stage},
                    {"args", job.args},
                    {"command", job_command(plan, job)},
                    {"report", job.report},
                    {"depends_on", job.depends_on},
                    {"meta", job.meta},
                    {"done_when_planned", job.done}});
  }
  const PlanOptions& o = plan.options;
  return {{"profile", reproduce_profile_name(o.profile)},
          {"data", o.data.string()},
          {"runs", fs::absolute(o.runs).lexically_normal().string()},
          {"rall", o.rall},
          {"odometry", o.odometry},
          {"threads_per_job", o.threads},
          {"stages", stage_count(plan)},
          {"models", plan.models},
          {"profile_facts", plan.profile_facts},
          {"jobs", jobs},
          {"provenance", make_provenance({}, "none")}};
}

void write_reproduce_plan(const ReproducePlan& plan) {
  const fs::path& runs = plan.options.runs;
  fs::create_directories(runs / "logs");
  const int stages = stage_count(plan);
  std::vector<std::string> per_stage(static_cast<std::size_t>(stages));
  std::string all;
  for (int k = 0; k < stages; ++k) {
    for (const PlannedJob& job : plan.jobs) {
      if (job.stage != k || job.done) continue;
      per_stage[k] += job_command(plan, job) + "\n";
    }
    all += per_stage[k];
  }
  for (int k = 0; k < stages; ++k)
    base::write_text_atomically(runs / ("jobs-" + std::to_string(k) + ".txt"), per_stage[k]);
  base::write_text_atomically(runs / "jobs.txt", all);
  base::write_text_atomically(runs / "plan.json", plan_to_json(plan).dump(2) + "\n");
}

}  // namespace rall::tools
