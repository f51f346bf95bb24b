#include <stdexcept>

#include "rall/base/json_reader.hpp"
#include "rall/core/training/trainer.hpp"

namespace rall::core::training {

TrainingStage training_stage_from_name(const std::string& name) {
  if (name == "identity") return TrainingStage::kIdentity;
  if (name == "l12") return TrainingStage::kL12;
  if (name == "l3") return TrainingStage::kL3;
  throw std::invalid_argument("training stage must be identity, l12 or l3, got '" + name + "'");
}

PatchInit patch_init_from_name(const std::string& name) {
  if (name == "mismatch") return PatchInit::kMismatch;
  if (name == "random") return PatchInit::kRandom;
  throw std::invalid_argument("patch_init must be mismatch or random, got '" + name + "'");
}

const char* patch_init_name(PatchInit init) {
  return init == PatchInit::kRandom ? "random" : "mismatch";
}

std::string training_stage_name(TrainingStage stage) {
  switch (stage) {
    case TrainingStage::kIdentity:
      return "identity";
    case TrainingStage::kL12:
      return "l12";
    case TrainingStage::kL3:
      return "l3";
  }
  throw std::invalid_argument("unknown training stage");
}

nlohmann::json to_json(const TrainingOptions& o) {
  return {{"stage", training_stage_name(o.stage)},
          {"steps", o.steps},
          {"batch", o.batch},
          {"learning_rate", o.learning_rate},
          {"patch_lr_scale", o.patch_lr_scale},
          {"lr_decay", o.lr_decay},
          {"lr_decay_every", o.lr_decay_every},
          {"checkpoint_every", o.checkpoint_every},
          {"validate_every", o.validate_every},
          {"validation_samples", o.validation_samples},
          {"early_stop_change", o.early_stop_change},
          {"early_stop_window", o.early_stop_window},
          {"early_stop_min_steps", o.early_stop_min_steps},
          {"l12_weight_in_l3", o.l12_weight_in_l3},
          {"l3_covariance_gradient", o.l3_covariance_gradient},
          {"l3_form", l3_form_name(o.l3_form)},
          {"max_grad_norm", o.max_grad_norm},
          {"patch_init", patch_init_name(o.patch_init)},
          {"radar_lr_scale", o.radar_lr_scale},
          {"augmentation", o.augmentation},
          {"seed", o.seed},
          {"threads", o.threads}};
}

TrainingOptions training_options_from_json(const nlohmann::json& j, const std::string& source) {
  base::JsonObjectReader r(j, source);
  TrainingOptions o;
  std::string stage = training_stage_name(o.stage);
  r.read("stage", stage);
  try {
    o.stage = training_stage_from_name(stage);
  } catch (const std::invalid_argument& e) {
    r.fail("stage", e.what());
  }
  r.read("steps", o.steps);
  r.read("batch", o.batch);
  r.read("learning_rate", o.learning_rate);
  r.read("patch_lr_scale", o.patch_lr_scale);
  r.read("lr_decay", o.lr_decay);
  r.read("lr_decay_every", o.lr_decay_every);
  r.read("checkpoint_every", o.checkpoint_every);
  r.read("validate_every", o.validate_every);
  r.read("validation_samples", o.validation_samples);
  r.read("early_stop_change", o.early_stop_change);
  r.read("early_stop_window", o.early_stop_window);
  r.read("early_stop_min_steps", o.early_stop_min_steps);
  r.read("l12_weight_in_l3", o.l12_weight_in_l3);
  r.read("l3_covariance_gradient", o.l3_covariance_gradient);
  std::string name;
  if (r.read_choice("l3_form", name, {"det", "nll"})) o.l3_form = l3_form_from_name(name);
  r.read("max_grad_norm", o.max_grad_norm);
  if (r.read_choice("patch_init", name, {"mismatch", "random"}))
    o.patch_init = patch_init_from_name(name);
  r.read("radar_lr_scale", o.radar_lr_scale);
  r.read("augmentation", o.augmentation);
  r.read("seed", o.seed);
  r.read("threads", o.threads);
  r.reject_unknown();
  return o;
}

}  // namespace rall::core::training
