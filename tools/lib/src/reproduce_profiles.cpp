// The jobs of each reproduce profile: which sequences, frames, methods, models and budgets.
#include <algorithm>
#include <set>
#include <stdexcept>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/model_config.hpp"
#include "rall/datasets/named_sequences.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/reproduce_plan.hpp"

namespace rall::tools {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::pair<ReproduceProfile, const char*>> kProfiles = {
    {ReproduceProfile::kSmoke, "smoke"},
    {ReproduceProfile::kShort, "short"},
    {ReproduceProfile::kFull, "full"},
    {ReproduceProfile::kAblation, "ablation"},
    {ReproduceProfile::kOffsets, "offsets"}};

// Measured on the 2-core VM: a simulated frame is about 0.45 MB of PNG and renders at about
// 7 frames/s per thread.
constexpr double kMbPerFrame = 0.45;

// The tracking methods of the global table, each a `rall track` run.
struct TrackMethod {
  const char* suffix;  // run folder: <sequence>-<suffix>
  const char* column;  // the table's column (tracking_column of the report decides; this is for
                       // plan.json readers)
  std::vector<std::string> args;
  const char* model;  // "" : none
};

std::vector<TrackMethod> track_methods(bool smoke) {
  std::vector<TrackMethod> all = {
      {"ro", "Our RO", {"--filter", "ro"}, ""},
      {"mad-kf", "MAD-KF", {"--filter", "kf", "--measurement", "mad"}, ""},
      {"l12-mcl", "MCL(F_L1+L2)", {"--filter", "mcl"}, "quick-l12"},
      {"l12-kf", "RaLL(F_L1+L2)", {"--filter", "kf"}, "quick-l12"},
      {"l12-l3-kf", "RaLL(F_L1+L2,L3)", {"--filter", "kf"}, "quick-l12-l3"}};
  if (!smoke) return all;
  return {all[0], all[3]};
}

std::vector<std::string> test_sequences(const PlanOptions& o, std::vector<std::string> defaults) {
  std::vector<std::string> known;
  for (const auto& s : datasets::named_sim_sequences())
    if (!s.release.training_only) known.push_back(s.name);
  if (defaults.empty()) defaults = known;
  if (o.sequences.empty()) return defaults;
  for (const std::string& s : o.sequences)
    if (std::find(known.begin(), known.end(), s) == known.end())
      throw std::invalid_argument("--sequences: '" + s + "' is not a test sequence (known: " + [&] {
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        return list;
      }() + ")");
  return o.sequences;
}

class PlanBuilder {
 public:
  explicit PlanBuilder(const PlanOptions& options) { plan_.options = options; }

  ReproducePlan take() { return std::move(plan_); }
  ReproducePlan& plan() { return plan_; }
  std::string threads() const { return std::to_string(plan_.options.threads); }

  // models/<name>/ in RUNS: the committed model file, pinned by hash, with the records beside
  // it that name its training stage (training.json) and config (config.json).
  std::string pin_model(const std::string& name) {
    const fs::path source_dir = plan_.options.models / name;
    const fs::path source = source_dir / "model.safetensors";
    if (!fs::exists(source))
      base::throw_input_error(source.string(), 0,
                              "model file missing (the plan pins the committed models)");
    const std::string relative = "models/" + name + "/model.safetensors";
    const std::string hash = sha256_file(source);
    for (const char* file : {"training.json", "config.json", "model.safetensors"}) {
      const fs::path from = source_dir / file, to = plan_.options.runs / "models" / name / file;
      if (!fs::exists(from)) continue;
      if (fs::exists(to) && sha256_file(to) == sha256_file(from)) continue;
      base::copy_file_atomically(from, to);
    }
    plan_.models[name] = {{"path", relative}, {"sha256", hash}, {"source", source.string()}};
    return relative;
  }

  std::string add_dataset(const std::string& sequence, const std::string& frames,
                          bool describe_only) {
    const std::string out = "sequences/" + sequence;
    std::vector<std::string> args = {"dataset", "build", sequence, "--data",
                                     (plan_.options.data / "rall-official").string()};
    if (!frames.empty()) args.insert(args.end(), {"--frames", frames});
    if (describe_only) args.push_back("--describe-only");
    args.insert(args.end(), {"--threads", threads(), "--out", out});
    add({"dataset-" + sequence,
         JobKind::kDataset,
         0,
         args,
         out + "/build_report.json",
         {},
         {{"sequence", sequence}, {"frames", frames}, {"rendered", !describe_only}}});
    return out;
  }

  void add_track(const std::string& sequence, const TrackMethod& m, int stage) {
    const std::string out = "track/" + sequence + "-" + m.suffix;
    std::vector<std::string> args = {"track", "--sequence", "sequences/" + sequence};
    args.insert(args.end(), m.args.begin(), m.args.end());
    if (*m.model) args.insert(args.end(), {"--weights", pin_model(m.model)});
    args.insert(args.end(), {"--odometry", plan_.options.odometry, "--threads", threads(),
                             "--quiet", "--resume", "--out", out});
    add({"track-" + sequence + "-" + m.suffix,
         JobKind::kTrack,
         stage,
         args,
         out + "/report.json",
         {"dataset-" + sequence},
         {{"sequence", sequence}, {"method", m.column}, {"model", m.model}}});
  }

  void add(PlannedJob job) { plan_.jobs.push_back(std::move(job)); }

 private:
  ReproducePlan plan_;
};

void plan_tracking(PlanBuilder& b, const std::vector<std::string>& sequences,
                   const std::string& frames, bool smoke) {
  for (const std::string& s : sequences) b.add_dataset(s, frames, false);
  for (const std::string& s : sequences)
    for (const TrackMethod& m : track_methods(smoke)) b.add_track(s, m, 1);
}

// `rall table real` over models: the real-radar figures that stand beside the simulated ones.
void plan_real_table(PlanBuilder& b, const std::string& id, int stage,
                     const std::vector<std::string>& weights,
                     const std::vector<std::string>& depends_on, const json& meta) {
  std::vector<std::string> args = {"table", "real", "--data", b.plan().options.data.string(),
                                   "--weights"};
  args.insert(args.end(), weights.begin(), weights.end());
  args.insert(args.end(), {"--threads", b.threads(), "--quiet", "--out", "real/" + id});
  b.add({"real-" + id, JobKind::kRealTable, stage, args, "real/" + id + "/real_radar.json",
         depends_on, meta});
}

void plan_ablation(PlanBuilder& b, int l12_steps, int l3_steps) {
  ReproducePlan& plan = b.plan();
  const std::string train_seq = b.add_dataset("oxford-sim-01", "", true);
  const std::vector<std::string> common = {"--train", train_seq, "--threads", b.threads(),
                                           "--resume"};
  auto train = [&](const std::string& id, int stage, std::vector<std::string> args,
                   std::vector<std::string> depends_on, const json& meta) {
    const std::string out = "train/" + id;
    std::vector<std::string> full = {"train"};
    full.insert(full.end(), args.begin(), args.end());
    full.insert(full.end(), common.begin(), common.end());
    full.insert(full.end(), {"--out", out});
    b.add({"train-" + id, JobKind::kTrain, stage, full, out + "/train_report.json",
           std::move(depends_on), meta});
    return out + "/model.safetensors";
  };
  const std::string identity =
      train("identity", 1,
            {"--stage", "identity", "--preset", "quick", "--steps", "300", "--lr", "1e-3",
             "--validate-every", "100", "--validation-samples", "16"},
            {"dataset-oxford-sim-01"}, {{"variant", "warm start"}});
  // The paper's variants: A without the masking network, B without the patch network (the
  // whole-image network), C both, D = C trained on with the differentiable KF (L3).
  struct Variant {
    const char* name;
    bool mask, patch;
  };
  std::vector<std::string> weights;
  for (const Variant v :
       {Variant{"A", false, true}, Variant{"B", true, false}, Variant{"C", true, true}}) {
    core::ModelConfig config = core::load_config("quick");
    config.use_mask_net = v.mask;
    config.use_patch_net = v.patch;
    const std::string config_file = std::string("configs/ablation-") + v.name + ".json";
    plan.files_to_write.push_back(config_file);
    base::write_text_atomically(plan.options.runs / config_file,
                                core::to_json(config).dump(2) + "\n");
    std::vector<std::string> args = {
        "--stage",          "l12",    "--preset", config_file,
        "--init",           identity, "--steps",  std::to_string(l12_steps),
        "--validate-every", "250"};
    if (!v.patch) args.insert(args.end(), {"--patch-init", "random"});
    weights.push_back(train(std::string("ablation-") + v.name, 2, args, {"train-identity"},
                            {{"variant", v.name},
                             {"F_m", v.mask},
                             {"F_p", v.patch},
                             {"DKF", false},
                             {"steps", l12_steps}}));
  }
  weights.push_back(
      train("ablation-D", 3,
            {"--stage", "l3", "--preset", "quick", "--init", weights[2], "--init-full-model",
             "--steps", std::to_string(l3_steps), "--lr", "1e-5", "--validate-every", "50"},
            {"train-ablation-C"},
            {{"variant", "D"},
             {"F_m", true},
             {"F_p", true},
             {"DKF", true},
             {"steps", l12_steps},
             {"l3_steps", l3_steps}}));
  // The configuration ablation: the paper's grids (3^3 at +-2 m / deg; 7^3 and 9^3 at +-6), each
  // a model of its own (the patch network's layers are as wide as the grid has candidates),
  // trained like C; C itself is the quick 5^3 at +-4. The image size stays quick's 256 px at
  // 0.5 m/px (the paper also varied it).
  json grids = json::array();
  for (const auto& [steps, range] : std::vector<std::pair<int, double>>{{3, 2}, {7, 6}, {9, 6}}) {
    core::ModelConfig config = core::load_config("quick");
    config.offset_steps = steps;
    config.offset_range_m = range;
    config.offset_range_deg = range;
    const std::string name =
        "grid-" + std::to_string(steps) + "-" + std::to_string(static_cast<int>(range));
    const std::string config_file = "configs/" + name + ".json";
    plan.files_to_write.push_back(config_file);
    base::write_text_atomically(plan.options.runs / config_file,
                                core::to_json(config).dump(2) + "\n");
    const std::string model = train(
        name, 2,
        {"--stage", "l12", "--preset", config_file, "--init", identity, "--steps",
         std::to_string(l12_steps), "--validate-every", "250"},
        {"train-identity"}, {{"grid_steps", steps}, {"grid_range_m", range}, {"steps", l12_steps}});
    plan_real_table(
        b, name, 3, {model}, {"train-" + name},
        {{"table", kConfigurationAblation}, {"grid_steps", steps}, {"grid_range_m", range}});
    grids.push_back({{"steps", steps}, {"range_m", range}});
  }
  plan_real_table(b, "grid-5-4", 3, {weights[2]}, {"train-ablation-C"},
                  {{"table", kConfigurationAblation}, {"grid_steps", 5}, {"grid_range_m", 4}});
  grids.push_back({{"steps", 5}, {"range_m", 4}, {"model", "variant C"}});
  plan.profile_facts["configuration_ablation"] = grids;
  plan_real_table(b, "ablation", 4, weights,
                  {"train-ablation-A", "train-ablation-B", "train-ablation-C", "train-ablation-D"},
                  {{"table", kArchitectureAblation}});
  plan.profile_facts["training"] = {
      {"sequence", "oxford-sim-01"},
      {"identity_steps", 300},
      {"l12_steps_per_variant", l12_steps},
      {"l3_steps_variant_D", l3_steps},
      {"warm_start", "train/identity"},
      {"preset", "quick"},
      {"frames_render", "on demand (describe-only): training reads frames at random"}};
}

void plan_offsets(PlanBuilder& b, int samples_per_job) {
  // The paper's sample counts: more than 200 on Oxford-02, more than 500 on KAIST-02.
  const std::vector<std::pair<std::string, int>> groups = {{"oxford-sim-02", 201},
                                                           {"kaist-sim-02", 501}};
  json facts = json::array();
  int most_jobs = 0;
  for (const auto& [sequence, samples] : groups) {
    b.add_dataset(sequence, "", true);
    const int jobs = (samples + samples_per_job - 1) / samples_per_job;
    most_jobs = std::max(most_jobs, jobs);
    facts.push_back({{"sequence", sequence},
                     {"samples_planned", jobs * samples_per_job},
                     {"paper_samples_at_least", samples - 1}});
  }
  // Chunk by chunk across the groups, so a profile stopped early has samples of each.
  for (int k = 0; k < most_jobs; ++k)
    for (const auto& [sequence, samples] : groups) {
      if (k * samples_per_job >= samples) continue;
      for (const char* measurement : {"net", "mad"}) {
        const std::string id = sequence + "-" + measurement + "-" + std::to_string(k + 1);
        std::vector<std::string> args = {"search", "--sequence", "sequences/" + sequence,
                                         "--measurement", measurement};
        if (std::string(measurement) == "net")
          args.insert(args.end(), {"--weights", b.pin_model("quick-l12-l3")});
        args.insert(args.end(),
                    {"--samples", std::to_string(samples_per_job), "--seed", std::to_string(k + 1),
                     "--range-m", "18", "--range-deg", "18", "--threads", b.threads(), "--out",
                     "search/" + id + "/report.json"});
        b.add({"search-" + id,
               JobKind::kSearch,
               1,
               args,
               "search/" + id + "/report.json",
               {"dataset-" + sequence},
               {{"sequence", sequence}, {"measurement", measurement}, {"chunk", k + 1}}});
      }
    }
  plan_real_table(b, "offsets-model", 0, {b.pin_model("quick-l12-l3")}, {},
                  {{"table", kRealBesideOffsets}});
  b.plan().profile_facts["offsets"] = {{"range_m", 18},
                                       {"range_deg", 18},
                                       {"samples_per_job", samples_per_job},
                                       {"groups", facts},
                                       {"model", "quick-l12-l3"}};
}

}  // namespace

ReproduceProfile reproduce_profile_from_name(const std::string& name) {
  for (const auto& [profile, text] : kProfiles)
    if (name == text) return profile;
  throw std::invalid_argument("unknown profile '" + name + "' (expected " +
                              reproduce_profile_names() + ")");
}

std::string reproduce_profile_name(ReproduceProfile profile) {
  for (const auto& [p, text] : kProfiles)
    if (p == profile) return text;
  return "?";
}

std::string reproduce_profile_names() {
  std::string names;
  for (const auto& [p, text] : kProfiles) names += (names.empty() ? "" : "|") + std::string(text);
  return names;
}

std::string job_kind_name(JobKind kind) {
  switch (kind) {
    case JobKind::kDataset:
      return "dataset";
    case JobKind::kTrain:
      return "train";
    case JobKind::kTrack:
      return "track";
    case JobKind::kSearch:
      return "search";
    case JobKind::kRealTable:
      return "real";
  }
  return "?";
}

ReproducePlan make_reproduce_plan(const PlanOptions& options) {
  if (options.odometry != "icp" && options.odometry != "file")
    throw std::invalid_argument("--odometry must be icp (ours) or file (the release's), got '" +
                                options.odometry + "'");
  if (options.threads < 1) throw std::invalid_argument("--threads must be at least 1");
  datasets::check_release_folder(options.data / "rall-official", datasets::release_sequences());
  fs::create_directories(options.runs);
  PlanBuilder b(options);
  json& facts = b.plan().profile_facts;
  facts["odometry"] = options.odometry;
  facts["threads_per_job"] = options.threads;
  switch (options.profile) {
    case ReproduceProfile::kSmoke: {
      const auto sequences = test_sequences(options, {"oxford-sim-02", "dcc-sim-02"});
      plan_tracking(b, sequences, "0:50", true);
      facts["frames"] = "0:50";
      facts["render"] = "stored";
      break;
    }
    case ReproduceProfile::kShort:
    case ReproduceProfile::kFull: {
      const bool full = options.profile == ReproduceProfile::kFull;
      const auto sequences = test_sequences(options, {});
      plan_tracking(b, sequences, full ? "" : "0:1000", false);
      plan_real_table(b, "models", 0, {b.pin_model("quick-l12"), b.pin_model("quick-l12-l3")}, {},
                      {{"table", kRealBesideTracking}});
      facts["frames"] = full ? "all" : "0:1000";
      facts["render"] = "stored";
      if (full)
        // Every sequence is read by five methods: rendering once and storing costs disk, on
        // demand would cost five renders of each frame.
        facts["render_choice"] =
            "stored: about 0.45 MB per frame (about 30 GB for all 13 sequences) against five "
            "renders per frame (one per method, about 0.7 s of CPU per frame) on demand";
      else
        facts["disk_mb_estimate"] = static_cast<int>(sequences.size() * 1000 * kMbPerFrame);
      break;
    }
    case ReproduceProfile::kAblation:
      plan_ablation(b, options.train_steps > 0 ? options.train_steps : 1000,
                    options.l3_steps > 0 ? options.l3_steps : 200);
      break;
    case ReproduceProfile::kOffsets:
      plan_offsets(b, options.samples_per_job > 0 ? options.samples_per_job : 26);
      break;
  }
  return b.take();
}

}  // namespace rall::tools
