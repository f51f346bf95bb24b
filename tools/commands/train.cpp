// `rall train`: stage 1 (L1 + L2) or stage 2 (L3 through the differentiable Kalman filter) on a
// sequence folder, resumable.
#include <fstream>
#include <iostream>
#include <numeric>

#include "commands/frame_span.hpp"
#include "commands/localization.hpp"
#include "commands/sequence_inputs.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/core/training/trainer.hpp"
#include "rall/tools/line_plot.hpp"
#include "rall/tools/provenance.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

std::vector<int> frame_range(int first, int end) {
  std::vector<int> frames(end - first);
  std::iota(frames.begin(), frames.end(), first);
  return frames;
}

core::training::TrainingData data_from(SequenceInputs& inputs, const TrainArgs& args) {
  core::training::TrainingData data;
  const int n = static_cast<int>(inputs.sequence().size());
  const auto [first, end] = parse_frame_span(args.train_frames, n);
  data.train_frames = frame_range(first, end);
  if (!args.val_frames.empty()) {
    const auto [vf, ve] = parse_frame_span(args.val_frames, n);
    data.validation_frames = frame_range(vf, ve);
  } else {
    for (int i = 0; i < n; ++i)
      if (i < first || i >= end) data.validation_frames.push_back(i);
  }
  for (int v : data.validation_frames)
    if (v >= first && v < end)
      throw std::invalid_argument("validation frame " + std::to_string(v) +
                                  " is also a training frame (" + args.train_frames + ")");
  data.description = inputs.sequence().description().name + " (" +
                     datasets::name_of(inputs.sequence().description().radar_source) +
                     " radar), frames " + std::to_string(first) + ":" + std::to_string(end);
  data.radar_source = datasets::name_of(inputs.sequence().description().radar_source);
  SequenceInputs* in = &inputs;
  data.gt = [in](int frame) { return in->gt().at(frame); };
  data.scan = [in](int frame) { return in->scan(frame); };
  const datasets::Augmentation augmentation =
      datasets::augmentation_from_name(args.options.augmentation);
  if (datasets::uses_sim_params(augmentation) && !inputs.sequence().is_simulated())
    throw std::invalid_argument(args.train + ": --augment " + args.options.augmentation +
                                " re-renders frames and needs a simulated sequence");
  if (augmentation != datasets::Augmentation::kNone)
    data.training_scan = [in, augmentation](int frame, uint64_t key) {
      return in->augmented_scan(frame, augmentation, key);
    };
  data.map_crop = [in](const core::Pose2& pose) { return in->map_crop(pose); };
  if (!inputs.sequence().odometry().empty())
    data.odometry = [in](int frame) { return in->sequence().odometry().at(frame); };
  return data;
}

// loss_curve.png from log.jsonl: the training loss (mean over 50 steps) and the validation error.
void plot_loss_curve(const fs::path& out) {
  std::ifstream in(out / "log.jsonl");
  LineSeries loss{"training loss (mean of 50 steps)", {}, {}, {200, 80, 0}};
  LineSeries val{"validation error (mean of m, m, deg)", {}, {}, {0, 0, 220}};
  double sum = 0;
  int count = 0;
  std::string line;
  while (std::getline(in, line)) {
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) break;
    const double step = j.at("step").get<double>();
    if (j.contains("loss")) {
      sum += j["loss"].get<double>();
      if (++count == 50) {
        loss.x.push_back(step);
        loss.y.push_back(sum / count);
        sum = 0;
        count = 0;
      }
    }
    if (j.contains("val_error")) {
      val.x.push_back(step);
      val.y.push_back(j["val_error"].get<double>());
    }
  }
  if (loss.x.empty() && val.x.empty()) return;
  plot_lines(out / "loss_curve.png", {loss, val},
             {"rall train: " + out.filename().string(), "step", "loss / error", true, 1000, 450});
}

}  // namespace

int run_train(const TrainArgs& args) {
  const core::ModelConfig config = core::load_config(args.preset);
  core::training::TrainingOptions o = args.options;
  o.l3_covariance_gradient = !args.l3_detach_covariance;
  SequenceInputs inputs(args.train, config);
  const core::training::TrainingData data = data_from(inputs, args);
  if (o.stage == core::training::TrainingStage::kL3 && !data.odometry)
    throw std::invalid_argument(args.train + ": stage l3 needs the sequence's odometry file");
  core::training::TrainingRun run;
  run.out_dir = args.out;
  run.init_weights = args.init;
  run.init_is_embedding_only = !args.init_full_model;
  run.resume = args.resume;
  run.quiet = args.quiet;
  std::cout << "rall train: stage " << core::training::training_stage_name(o.stage) << ", preset "
            << config.preset << ", " << data.description << " (" << data.train_frames.size()
            << " training, " << data.validation_frames.size() << " validation frames), " << o.steps
            << " steps, batch " << o.batch << ", " << o.threads << " threads -> " << args.out
            << "\n";
  const auto result = core::training::train(config, o, data, run);
  plot_loss_curve(args.out);
  // The proof for `rall reproduce plan` that this run finished, with what it read.
  std::vector<fs::path> hashed = {fs::path(args.train) / "sequence.json"};
  if (!args.init.empty()) hashed.emplace_back(args.init);
  if (fs::exists(args.preset)) hashed.emplace_back(args.preset);
  const nlohmann::json report = {{"stage", core::training::training_stage_name(o.stage)},
                                 {"steps_done", result.steps_done},
                                 {"early_stopped", result.early_stopped},
                                 {"best_validation_error", result.best_validation_error},
                                 {"best_step", result.best_step},
                                 {"model", (fs::path(args.out) / "model.safetensors").string()},
                                 {"provenance", make_provenance(hashed, data.radar_source)}};
  base::write_text_atomically(fs::path(args.out) / "train_report.json", report.dump(2) + "\n");
  std::cout << "rall train: " << result.steps_done << " steps"
            << (result.early_stopped ? " (stopped: validation error plateaued)" : "")
            << ", best validation error " << result.best_validation_error << " at step "
            << result.best_step << "; " << (fs::path(args.out) / "model.safetensors").string()
            << "\n";
  return 0;
}

}  // namespace rall::tools
