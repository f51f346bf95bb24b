// CLI11 wiring of the localization subcommands: train, track and search.
#include <map>
#include <memory>

#include "cli_registry.hpp"
#include "commands/localization.hpp"

namespace rall::tools {

namespace {

const std::vector<std::pair<std::string, core::MeasurementKind>> kMeasurements = {
    {"net", core::MeasurementKind::kNetwork}, {"mad", core::MeasurementKind::kMad}};

}  // namespace

std::vector<RegisteredCommand> register_localization_commands(CLI::App& app) {
  std::vector<RegisteredCommand> out;

  auto ta = std::make_shared<TrainArgs>();
  auto* train = app.add_subcommand("train", "Train the measurement model (stage l12 or l3)");
  core::training::TrainingOptions& o = ta->options;
  add_choice<core::training::TrainingStage>(
      train, "--stage", o.stage,
      {{"identity", core::training::TrainingStage::kIdentity},
       {"l12", core::training::TrainingStage::kL12},
       {"l3", core::training::TrainingStage::kL3}},
      "identity (embedding warm start) | l12 (L1 + L2) | l3 (through the Kalman filter)");
  train->add_option("--preset", ta->preset, "quick | paper | release | ... | CONFIG.json")
      ->capture_default_str();
  train->add_option("--train", ta->train, "Training sequence folder (sequence.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  train->add_option("--train-frames", ta->train_frames, "A:B, half-open")->capture_default_str();
  train->add_option("--val-frames", ta->val_frames,
                    "A:B of the same sequence (default: every frame outside --train-frames)");
  train->add_option("--init", ta->init, "Initial weights (safetensors)")->check(CLI::ExistingFile);
  train->add_flag("--init-full-model", ta->init_full_model,
                  "--init holds a whole model (stage l3 from stage l12), not only embeddings");
  train->add_option("--out", ta->out, "Output folder (checkpoints, log, model)")->required();
  train->add_option("--steps", o.steps, "Total steps")->capture_default_str();
  train->add_option("--threads", o.threads, "Torch threads")->capture_default_str();
  train->add_option("--batch", o.batch, "Samples (l12) or runs (l3) per step")
      ->capture_default_str();
  train->add_option("--lr", o.learning_rate, "Adam learning rate")->capture_default_str();
  train
      ->add_option("--patch-lr-scale", o.patch_lr_scale,
                   "The patch network's learning rate relative to --lr")
      ->capture_default_str();
  train
      ->add_option("--max-grad-norm", o.max_grad_norm,
                   "Clip the gradient's global L2 norm to this before each step (0: off)")
      ->capture_default_str();
  train->add_flag("--l3-detach-covariance", ta->l3_detach_covariance,
                  "Stage l3: no gradient through the update's covariance Σ_o (as the release)");
  add_choice<core::L3Form>(train, "--l3-form", o.l3_form,
                           {{"det", core::L3Form::kDet}, {"nll", core::L3Form::kNll}},
                           "Stage l3 loss: det (the paper's, beta det Sigma) | nll (Mahalanobis + "
                           "log det Sigma)");
  train
      ->add_option("--radar-lr-scale", o.radar_lr_scale,
                   "The radar branch's (F_m, F_r) learning rate relative to --lr; 0 freezes it")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  train
      ->add_option("--augment", o.augmentation,
                   "Training inputs: none | artefacts (photometric and radar artefacts) | "
                   "sim_params (simulated frames re-rendered with randomized parameters) | both")
      ->check(CLI::IsMember({"none", "artefacts", "sim_params", "both"}))
      ->capture_default_str();
  train->add_option("--seed", o.seed, "Seed of the samples")->capture_default_str();
  train->add_option("--validate-every", o.validate_every, "Steps")->capture_default_str();
  train
      ->add_option("--early-stop-min-steps", o.early_stop_min_steps,
                   "The validation plateau may end the run only from this step on")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  train
      ->add_option("--early-stop-window", o.early_stop_window,
                   "Steps over which the validation error must move by 5 % to go on")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  train->add_option("--checkpoint-every", o.checkpoint_every, "Steps")->capture_default_str();
  train
      ->add_option("--validation-samples", o.validation_samples, "Size of the fixed validation set")
      ->capture_default_str();
  add_choice<core::training::PatchInit>(
      train, "--patch-init", o.patch_init,
      {{"mismatch", core::training::PatchInit::kMismatch},
       {"random", core::training::PatchInit::kRandom}},
      "Start of a patch network not in --init: mismatch (each candidate scored by its own "
      "difference channel) | random");
  train->add_flag("--resume", ta->resume, "Continue from OUT's checkpoint");
  train->add_flag("--quiet", ta->quiet, kQuietHelp);
  out.push_back({train, [ta] { return run_train(*ta); }});

  auto tr = std::make_shared<TrackArgs>();
  auto* track = app.add_subcommand("track", "Localize over a sequence (pose tracking from GT)");
  track->add_option("--sequence", tr->sequence, "Sequence folder (sequence.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  track->add_option("--weights", tr->weights, "Model file (rall train's model.safetensors)")
      ->check(CLI::ExistingFile);
  track->add_option("--preset", tr->preset,
                    "Config (default: the model file's; quick for --measurement mad)");
  add_choice<core::TrackingFilter>(track, "--filter", tr->filter,
                                   {{"kf", core::TrackingFilter::kKalman},
                                    {"mcl", core::TrackingFilter::kParticle},
                                    {"ro", core::TrackingFilter::kOdometryOnly}},
                                   "kf | mcl | ro (odometry alone)");
  add_choice(track, "--measurement", tr->measurement, kMeasurements,
             "net (the model) | mad (baseline)");
  add_choice<core::OdometrySource>(
      track, "--odometry", tr->odometry,
      {{"icp", core::OdometrySource::kIcp}, {"file", core::OdometrySource::kRecorded}},
      "icp (ours, on the frames) | file (sequence's)");
  track->add_option("--frames", tr->frames, "A:B, half-open (default: all)");
  track->add_option("--out", tr->out, "Output folder")->required();
  track->add_option("--label", tr->label,
                    "Training of the weights: l12 | l12_l3 (default: "
                    "from training.json beside them)");
  track->add_option("--threads", tr->threads, "Torch threads")->capture_default_str();
  add_precision_option(track, tr->precision, tr->conv_kernel);
  add_choice<core::FramePipelining>(
      track, "--pipeline", tr->pipeline,
      {{"sequential", core::FramePipelining::kSequential},
       {"overlap", core::FramePipelining::kOverlapped}},
      "sequential | overlap: the next frame's read, odometry and scan image on a second thread "
      "while this one is measured (the same record either way)");
  track->add_option("--particles", tr->particles, "MCL particles")->capture_default_str();
  track->add_option("--seed", tr->seed, "MCL seed")->capture_default_str();
  track->add_option("--odom-sigma-m", tr->odom_sigma_m, "Sigma_m per step, x and y [m]")
      ->capture_default_str();
  track->add_option("--odom-sigma-deg", tr->odom_sigma_deg, "Sigma_m per step, heading [deg]")
      ->capture_default_str();
  track->add_flag("--quiet", tr->quiet, kQuietHelp);
  track->add_flag("--no-recovery", tr->no_recovery,
                  "Never declare the track lost nor re-localize with the large-offset search");
  track->add_option("--lost-std-fraction", tr->lost_std_fraction,
                    "Declare the filter lost when the measurement's translation std stays above "
                    "this fraction of a uniform volume's (1: never; default: the measurement's, "
                    "net 0.85, mad 1)");
  track
      ->add_option("--recovery-min-gain", tr->recovery_min_gain,
                   "A recovery's search moves the filter only if its best embedding distance is "
                   "below (1 - this) times that of the sub-volume around the prediction (0: "
                   "always; default: the tracker's)")
      ->check(CLI::Range(0.0, 1.0));
  track->add_flag("--no-recovery-confirmation", tr->no_recovery_confirmation,
                  "Let a recovery's first search decide alone (by default a second search on the "
                  "next informative scan must land within 6 m / 4.5 deg of the first's answer)");
  add_choice(
      track, "--process-noise", tr->process_noise, core::process_noises(),
      "odometry (each step's own covariance, --odom-sigma-* its floor) | fixed (--odom-sigma-*)");
  track->add_option("--fault", tr->faults,
                    "KIND:A:B, repeatable: over frames [A, B) the radar reads blank (all zero), "
                    "noise (its bins shuffled) or drop (no sweep)");
  track->add_option("--kidnap-frame", tr->kidnap_frame,
                    "Jump the filter's state at this frame (a kidnapping experiment)");
  track->add_option("--kidnap", tr->kidnap, "The jump: DX DY DTHETA_DEG in the body frame")
      ->expected(3)
      ->capture_default_str();
  track
      ->add_option("--checkpoint-every", tr->checkpoint_every,
                   "Frames between checkpoints (OUT/track_checkpoint.cbor; 0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  track->add_flag("--resume", tr->resume, "Continue from OUT's checkpoint");
  out.push_back({track, [tr] { return run_track(*tr); }});

  auto sa = std::make_shared<SearchArgs>();
  auto* search = app.add_subcommand("search", "Large-offset matching by subspace division");
  search->add_option("--sequence", sa->sequence, "Sequence folder (sequence.json)")
      ->required()
      ->check(CLI::ExistingDirectory);
  search->add_option("--weights", sa->weights, "Model file")->check(CLI::ExistingFile);
  search->add_option("--preset", sa->preset, "Config (default: the model file's)");
  add_choice(search, "--measurement", sa->measurement, kMeasurements, "net | mad");
  search->add_option("--samples", sa->samples, "Sampled frames")->capture_default_str();
  search->add_option("--frames", sa->frames, "A:B to sample from (default: all)");
  search->add_option("--range-m", sa->range_m, "Search within ±range [m]")->capture_default_str();
  search->add_option("--range-deg", sa->range_deg, "Search within ±range [deg]")
      ->capture_default_str();
  search->add_option("--offset-range-m", sa->offset_range_m,
                     "Sampled offsets within ±this [m] (default: --range-m)");
  search->add_option("--offset-range-deg", sa->offset_range_deg,
                     "Sampled offsets within ±this [deg] (default: --range-deg)");
  search->add_option("--seed", sa->seed, "Seed of the samples")->capture_default_str();
  search->add_flag("--quiet", sa->quiet, kQuietHelp);
  search->add_option("--threads", sa->threads, "Torch threads")->capture_default_str();
  add_precision_option(search, sa->precision, sa->conv_kernel);
  search->add_option("--out", sa->out, "report.json")->required();
  out.push_back({search, [sa] { return run_search(*sa); }});

  return out;
}

}  // namespace rall::tools
