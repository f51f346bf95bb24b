// Training and tracking pieces on a synthetic map: model inputs, the trainer's checkpoints,
// resume and determinism, the Kalman tracker's NIS, and the MAD measurement's peak.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "block_map.hpp"
#include "rall/base/input_error.hpp"
#include "rall/core/filter/kalman_tracker.hpp"
#include "rall/core/model_inputs.hpp"
#include "rall/core/tracking/measurement_model.hpp"
#include "rall/core/training/trainer.hpp"

using namespace rall::core;
namespace fs = std::filesystem;

namespace {

// A 400 m square map with random blocks and bars (asymmetric structure).
struct SyntheticMap : rall::test::BlockMap {
  SyntheticMap() : BlockMap(800, 500, 12, 30, 11) {}
};

ModelConfig small_config() {
  ModelConfig c = preset_config("ablation-3");
  c.image_px = 64;
  c.patch_grid = 2;
  c.res_m_per_px = 1.0;
  c.offset_range_m = 3.0;
  c.offset_range_deg = 3.0;
  c.threads = 1;
  return c;
}

training::TrainingData synthetic_data(const SyntheticMap& m, const ModelConfig& c) {
  training::TrainingData d;
  d.description = "synthetic";
  for (int i = 0; i < 40; ++i) d.train_frames.push_back(i);
  for (int i = 40; i < 50; ++i) d.validation_frames.push_back(i);
  d.gt = [](int f) { return Pose2{-80.0 + 3.0 * f, 10.0 * std::sin(0.1 * f), 0.05 * f}; };
  d.scan = [&m, c, gt = d.gt](int f) { return model_map_crop(m.image, m.info, gt(f), c); };
  d.map_crop = [&m, c](const Pose2& p) { return model_map_crop(m.image, m.info, p, c); };
  d.odometry = [gt = d.gt](int f) { return between(gt(f), gt(f + 1)); };
  return d;
}

// An empty folder under the test temp dir.
fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  return dir;
}

std::vector<double> logged_losses(const fs::path& log) {
  std::vector<double> out;
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.contains("loss")) out.push_back(j["loss"].get<double>());
  }
  return out;
}

training::TrainingOptions few_steps(int64_t steps) {
  training::TrainingOptions o;
  o.steps = steps;
  o.batch = 2;
  o.learning_rate = 1e-3;
  o.checkpoint_every = 2;
  o.validate_every = 2;
  o.validation_samples = 4;
  o.threads = 1;
  o.seed = 5;
  return o;
}

}  // namespace

TEST(ModelInputs, PriorForOffsetIsUndoneByBoxplus) {
  const Pose2 truth{12.0, -4.0, 2.9};
  const Pose2 d{1.5, -2.5, 0.04};
  const Pose2 back = boxplus(prior_for_offset(truth, d), d);
  EXPECT_NEAR(back.x, truth.x, 1e-12);
  EXPECT_NEAR(back.y, truth.y, 1e-12);
  EXPECT_NEAR(wrap_angle(back.theta - truth.theta), 0.0, 1e-12);
}

TEST(ModelInputs, AreaDownsampleAveragesBlocks) {
  cv::Mat fine = cv::Mat::zeros(8, 8, CV_8UC1);
  fine(cv::Rect(0, 0, 2, 2)).setTo(255);  // one full block
  fine.at<uint8_t>(2, 2) = 255;           // a quarter of the next diagonal block
  const cv::Mat out = area_downsample(fine, 4, 2);
  ASSERT_EQ(out.type(), CV_32FC1);
  EXPECT_FLOAT_EQ(out.at<float>(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(out.at<float>(1, 1), 0.25f);
  EXPECT_FLOAT_EQ(out.at<float>(0, 1), 0.0f);
  EXPECT_THROW(area_downsample(fine, 3, 2), std::invalid_argument);
  EXPECT_EQ(supersampling_factor(0.5, 0.25), 2);
  EXPECT_EQ(supersampling_factor(0.25, 0.25), 1);
}

TEST(TrainingOptions, RoundTripDefaultMissingKeysAndRefuseUnknownOnes) {
  training::TrainingOptions o;
  o.stage = training::TrainingStage::kL3;
  o.l3_form = L3Form::kNll;
  o.l3_covariance_gradient = false;
  o.max_grad_norm = 2.5;
  const auto back = training::training_options_from_json(training::to_json(o), "t.json");
  EXPECT_EQ(training::to_json(back), training::to_json(o));
  // A record from before these options: the defaults.
  const auto old = training::training_options_from_json({{"stage", "l3"}}, "old.json");
  EXPECT_EQ(old.l3_form, L3Form::kDet);
  EXPECT_TRUE(old.l3_covariance_gradient);
  EXPECT_EQ(old.max_grad_norm, 0.0);
  EXPECT_EQ(old.stage, training::TrainingStage::kL3);
  EXPECT_EQ(training::to_json(o).at("stage"), "l3");
  try {
    training::training_options_from_json({{"stage", "l4"}}, "stage.json");
    FAIL() << "an unknown stage was accepted";
  } catch (const rall::base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "stage.json: key 'stage': training stage must be identity, l12 or l3"),
              std::string::npos)
        << e.what();
  }
  try {
    training::training_options_from_json({{"l3_from", "nll"}}, "typo.json");
    FAIL() << "an unknown key was accepted";
  } catch (const rall::base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("typo.json: unknown key 'l3_from'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(training::training_options_from_json({{"max_grad_norm", "big"}}, "t.json"),
               rall::base::InputError);
}

TEST(Trainer, ResumedRunRepeatsTheUninterruptedLosses) {
  const SyntheticMap m;
  const ModelConfig c = small_config();
  const auto data = synthetic_data(m, c);
  const fs::path root = fresh_dir("rall_trainer_resume");
  training::TrainingRun straight{root / "straight", "", true, false, true};
  training::train(c, few_steps(4), data, straight);
  training::TrainingRun split{root / "split", "", true, false, true};
  training::train(c, few_steps(2), data, split);
  // A second run into the same folder without resume is refused.
  EXPECT_THROW(training::train(c, few_steps(4), data, split), std::runtime_error);
  split.resume = true;
  training::train(c, few_steps(4), data, split);
  const auto a = logged_losses(root / "straight" / "log.jsonl");
  const auto b = logged_losses(root / "split" / "log.jsonl");
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * std::abs(a[i]));
  for (const char* f : {"checkpoint.json", "checkpoint.safetensors", "checkpoint.optim.pt",
                        "best.safetensors", "model.safetensors", "config.json", "training.json"})
    EXPECT_TRUE(fs::exists(root / "split" / f)) << f;
  // Resuming with different sampling options is refused by name.
  auto other = few_steps(6);
  other.seed = 6;
  EXPECT_THROW(training::train(c, other, data, split), std::runtime_error);
}

TEST(Trainer, StageL3RunsThroughTheFilter) {
  const SyntheticMap m;
  ModelConfig c = small_config();
  c.l3_run_frames = 3;
  const auto data = synthetic_data(m, c);
  const fs::path out = fresh_dir("rall_trainer_l3");
  auto o = few_steps(2);
  o.stage = training::TrainingStage::kL3;
  auto run = [&](const std::string& name, const training::TrainingOptions& options) {
    training::train(c, options, data, {out / name, "", true, false, true});
    std::vector<nlohmann::json> steps;
    std::ifstream in(out / name / "log.jsonl");
    std::string line;
    while (std::getline(in, line)) {
      const auto j = nlohmann::json::parse(line);
      if (j.contains("loss")) steps.push_back(j);
    }
    return steps;
  };
  const auto through = run("through", o);
  ASSERT_EQ(through.size(), 2u);
  ASSERT_TRUE(through[1].contains("l3"));
  EXPECT_TRUE(std::isfinite(through[1]["l3"].get<double>()));
  EXPECT_GT(through[0]["grad_norm"].get<double>(), 0.0);
  // Detaching Σ_o leaves the first forward pass alone but changes the gradient, so the second.
  auto detached_options = o;
  detached_options.l3_covariance_gradient = false;
  const auto detached = run("detached", detached_options);
  EXPECT_DOUBLE_EQ(detached[0]["loss"].get<double>(), through[0]["loss"].get<double>());
  EXPECT_GT(std::abs(detached[1]["loss"].get<double>() - through[1]["loss"].get<double>()), 1e-9);
  // The nll form: log det of an updated covariance (below P0 = I) is negative, β det positive.
  auto nll_options = o;
  nll_options.l3_form = L3Form::kNll;
  const auto nll = run("nll", nll_options);
  EXPECT_LT(nll[0]["l3"].get<double>(), through[0]["l3"].get<double>());
  EXPECT_DOUBLE_EQ(nll[0]["l1"].get<double>(), through[0]["l1"].get<double>());
}

nlohmann::json logged_entry(const fs::path& log, int64_t step) {
  std::ifstream in(log);
  std::string line;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.at("step").get<int64_t>() == step && j.contains("val_error")) return j;
  }
  return {};
}

// A rate far too high makes every step worse than the start: best.safetensors must then be the
// starting model, step 0.
TEST(Trainer, BestModelIncludesTheStartingModel) {
  const SyntheticMap m;
  const ModelConfig c = small_config();
  const auto data = synthetic_data(m, c);
  const fs::path out = fresh_dir("rall_trainer_best");
  auto o = few_steps(2);
  o.learning_rate = 10.0;  // Adam moves each weight by about this: the network is wrecked
  o.patch_lr_scale = 1.0;
  const training::TrainingResult r = training::train(c, o, data, {out, "", true, false, true});
  const auto start = logged_entry(out / "log.jsonl", 0), end = logged_entry(out / "log.jsonl", 2);
  ASSERT_TRUE(start.contains("val_error"));
  ASSERT_TRUE(end.contains("val_error"));
  const bool start_is_best = start["val_error"].get<double>() <= end["val_error"].get<double>();
  EXPECT_TRUE(start_is_best) << "the fixture no longer makes step 2 worse; raise the rate";
  EXPECT_EQ(r.best_step, start_is_best ? 0 : 2);
  EXPECT_DOUBLE_EQ(r.best_validation_error,
                   std::min(start["val_error"].get<double>(), end["val_error"].get<double>()));
  EXPECT_TRUE(fs::exists(out / "best.safetensors"));
}

// A plateau test that every validation passes (any change under 1000 %) stops the run at its
// first chance, but never before early_stop_min_steps.
TEST(Trainer, EarlyStopWaitsForItsMinimumStep) {
  const SyntheticMap m;
  const ModelConfig c = small_config();
  const auto data = synthetic_data(m, c);
  const fs::path out = fresh_dir("rall_trainer_early_stop");
  auto o = few_steps(8);
  o.early_stop_change = 10.0;
  o.early_stop_window = 2;
  const training::TrainingResult at_once =
      training::train(c, o, data, {out / "a", "", true, false, true});
  EXPECT_TRUE(at_once.early_stopped);
  EXPECT_EQ(at_once.steps_done, 2);
  o.early_stop_min_steps = 6;
  const training::TrainingResult later =
      training::train(c, o, data, {out / "b", "", true, false, true});
  EXPECT_TRUE(later.early_stopped);
  EXPECT_EQ(later.steps_done, 6);
}

TEST(Trainer, IdentityStageLowersTheReconstructionError) {
  const SyntheticMap m;
  const ModelConfig c = small_config();
  const auto data = synthetic_data(m, c);
  const fs::path out = fresh_dir("rall_trainer_identity");
  auto o = few_steps(12);
  o.stage = training::TrainingStage::kIdentity;
  o.validate_every = 12;
  training::train(c, o, data, {out, "", true, false, true});
  const auto first = logged_entry(out / "log.jsonl", 0), last = logged_entry(out / "log.jsonl", 12);
  ASSERT_TRUE(first.contains("val_reconstruction_mse"));
  ASSERT_TRUE(last.contains("val_reconstruction_mse"));
  EXPECT_LT(last["val_reconstruction_mse"].get<double>(),
            0.8 * first["val_reconstruction_mse"].get<double>());
}

TEST(Trainer, MismatchInitNeedsFrozenBatchNormAndBeatsRandomInitAtStepZero) {
  const SyntheticMap m;
  ModelConfig c = small_config();
  const auto data = synthetic_data(m, c);
  const fs::path root = fresh_dir("rall_trainer_mismatch");
  // The embeddings of a short identity stage, then step-0 validation of both patch inits.
  auto warm = few_steps(40);
  warm.stage = training::TrainingStage::kIdentity;
  warm.batch = 4;
  training::train(c, warm, data, {root / "identity", "", true, false, true});
  auto error_at_zero = [&](const std::string& init) {
    auto o = few_steps(1);
    o.patch_init = training::patch_init_from_name(init);
    o.validation_samples = 16;
    training::train(c, o, data,
                    {root / init, root / "identity" / "model.safetensors", true, false, true});
    return logged_entry(root / init / "log.jsonl", 0).at("val_error").get<double>();
  };
  const double mismatch = error_at_zero("mismatch"), random = error_at_zero("random");
  EXPECT_LT(mismatch, 0.7 * random) << "mismatch " << mismatch << ", random " << random;
  auto o = few_steps(1);
  o.patch_init = training::PatchInit::kMismatch;
  c.patch_norm = "sample";
  EXPECT_THROW(training::train(c, o, data, {root / "bad", "", true, false, true}),
               std::invalid_argument);
}

TEST(Trainer, StageL3FromAFullModelStartsFromThatModel) {
  const SyntheticMap m;
  ModelConfig c = small_config();
  c.l3_run_frames = 3;
  const auto data = synthetic_data(m, c);
  const fs::path root = fresh_dir("rall_trainer_l3_from_l12");
  training::train(c, few_steps(2), data, {root / "l12", "", true, false, true});
  auto o = few_steps(1);
  o.stage = training::TrainingStage::kL3;
  training::train(c, o, data,
                  {root / "l3", root / "l12" / "model.safetensors", false, false, true});
  // Same validation set (same seed and frames), same weights: the same error, so nothing (such as
  // a batch-norm recalibration) changed the model before the first step.
  EXPECT_NEAR(logged_entry(root / "l3" / "log.jsonl", 0).at("val_error").get<double>(),
              logged_entry(root / "l12" / "log.jsonl", 2).at("val_error").get<double>(), 1e-6);
}

TEST(KalmanTracker, NisOfAConsistentMeasurementIsItsMahalanobisDistance) {
  KalmanTracker kf;
  kf.initialize({1.0, 2.0, 0.3}, Eigen::Matrix3d::Identity());
  const Pose2 offset{0.5, -1.0, 0.1};
  const Eigen::Vector3d var(1.0, 1.0, 1.0);
  kf.update(offset, var);
  // z - x̄ for Eq. 1 at x̄ = (1, 2, 0.3): translation rotated by 0.4, heading 0.1; S = 2 I.
  const double c = std::cos(0.4), s = std::sin(0.4);
  const Eigen::Vector3d nu(c * 0.5 + s * 1.0, s * 0.5 - c * 1.0, 0.1);
  EXPECT_NEAR(kf.last_nis(), nu.squaredNorm() / 2.0, 1e-9);
  // Equal covariances: the estimate lands halfway.
  EXPECT_NEAR(kf.mean().x, 1.0 + nu.x() / 2, 1e-9);
  EXPECT_NEAR(kf.covariance()(0, 0), 0.5, 1e-9);
}

TEST(MadMeasurement, PeaksAtTheOffsetThatUndoesThePerturbation) {
  const SyntheticMap m;
  ModelConfig c = preset_config("quick");
  c.image_px = 128;
  c.patch_grid = 4;
  c.threads = 1;
  const auto mad = make_mad_measurement(c, 1);
  const Pose2 truth{10.0, -20.0, 0.6};
  const Pose2 d{2.0, -4.0, 2.0 * M_PI / 180.0};  // grid values of the quick 5^3 grid
  const Pose2 prior = prior_for_offset(truth, d);
  const OffsetMeasurement r = mad->measure(model_map_crop(m.image, m.info, truth, c),
                                           model_map_crop(m.image, m.info, prior, c), prior);
  const auto best = std::max_element(r.volume.probability.begin(), r.volume.probability.end()) -
                    r.volume.probability.begin();
  const int n = c.offset_steps;
  EXPECT_EQ(best / (n * n), 3);  // dx = +2 of {-4, -2, 0, 2, 4}
  EXPECT_EQ((best / n) % n, 0);  // dy = -4
  EXPECT_EQ(best % n, 3);        // dtheta = +2 deg
  EXPECT_EQ(r.volume.probability.size(), static_cast<std::size_t>(n * n * n));
}
