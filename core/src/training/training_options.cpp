#include <set>
#include <stdexcept>

#include "rall/core/training/trainer.hpp"

namespace rall::core::training {

TrainingStage training_stage_from_name(const std::string& name) {
  if (name == "identity") return TrainingStage::kIdentity;
  if (name == "l12") return TrainingStage::kL12;
  if (name == "l3") return TrainingStage::kL3;
  throw std::invalid_argument("training stage must be identity, l12 or l3, got '" + name + "'");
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
          {"l12_weight_in_l3", o.l12_weight_in_l3},
          {"l3_covariance_gradient", o.l3_covariance_gradient},
          {"l3_form", o.l3_form},
          {"max_grad_norm", o.max_grad_norm},
          {"patch_init", o.patch_init},
          {"radar_lr_scale", o.radar_lr_scale},
          {"augmentation", o.augmentation},
          {"seed", o.seed},
          {"threads", o.threads}};
}

TrainingOptions training_options_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": training options must be an object");
  TrainingOptions o;
  const nlohmann::json defaults = to_json(o);
  for (const auto& [key, value] : j.items())
    if (!defaults.contains(key))
      throw std::invalid_argument(source + ": unknown key '" + key + "'");
  auto read = [&](const char* key, auto& field) {
    if (!j.contains(key)) return;
    try {
      field = j.at(key).get<std::decay_t<decltype(field)>>();
    } catch (const nlohmann::json::exception&) {
      throw std::invalid_argument(source + ": key '" + key + "' has the wrong type (" +
                                  j.at(key).dump() + ")");
    }
  };
  std::string stage = training_stage_name(o.stage);
  read("stage", stage);
  try {
    o.stage = training_stage_from_name(stage);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  read("steps", o.steps);
  read("batch", o.batch);
  read("learning_rate", o.learning_rate);
  read("patch_lr_scale", o.patch_lr_scale);
  read("lr_decay", o.lr_decay);
  read("lr_decay_every", o.lr_decay_every);
  read("checkpoint_every", o.checkpoint_every);
  read("validate_every", o.validate_every);
  read("validation_samples", o.validation_samples);
  read("early_stop_change", o.early_stop_change);
  read("early_stop_window", o.early_stop_window);
  read("l12_weight_in_l3", o.l12_weight_in_l3);
  read("l3_covariance_gradient", o.l3_covariance_gradient);
  read("l3_form", o.l3_form);
  read("max_grad_norm", o.max_grad_norm);
  read("patch_init", o.patch_init);
  read("radar_lr_scale", o.radar_lr_scale);
  read("augmentation", o.augmentation);
  read("seed", o.seed);
  read("threads", o.threads);
  return o;
}

}  // namespace rall::core::training
