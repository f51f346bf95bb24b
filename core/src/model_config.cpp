#include "rall/core/model_config.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

namespace rall::core {

std::string scan_filter_name(ScanFilter kind) {
  return kind == ScanFilter::kKStrongest ? "k_strongest" : "none";
}

ScanFilter scan_filter_from_name(const std::string& name) {
  if (name == "none") return ScanFilter::kNone;
  if (name == "k_strongest") return ScanFilter::kKStrongest;
  throw std::invalid_argument("unknown scan filter '" + name + "' (known: none, k_strongest)");
}

std::vector<std::string> preset_names() {
  return {"paper", "release", "quick", "ablation-3", "ablation-9"};
}

ModelConfig preset_config(const std::string& name) {
  ModelConfig c;  // the paper's defaults
  c.preset = name;
  if (name == "paper") return c;
  if (name == "release") {
    c.l2_trans_weight = 5.0;
    c.l2_rot_weight_per_deg2 = 1.0;
    return c;
  }
  if (name == "quick") {
    c.image_px = 256;
    c.res_m_per_px = 0.5;
    c.offset_steps = 5;
    c.offset_range_m = 4.0;
    c.offset_range_deg = 4.0;
    c.patch_grid = 8;
    return c;
  }
  if (name == "ablation-3") {
    c.offset_steps = 3;
    c.offset_range_m = 2.0;
    c.offset_range_deg = 2.0;
    return c;
  }
  if (name == "ablation-9") {
    c.offset_steps = 9;
    return c;
  }
  std::string known;
  for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown preset '" + name + "' (known: " + known + ")");
}

void validate(const ModelConfig& c) {
  auto fail = [](const std::string& key, const std::string& what) {
    throw std::invalid_argument("config key '" + key + "': " + what);
  };
  if (c.image_px <= 0 || c.image_px % 16 != 0)
    fail("image_px", "must be a positive multiple of 16 (four pooling levels), got " +
                         std::to_string(c.image_px));
  if (!(c.res_m_per_px > 0)) fail("res_m_per_px", "must be > 0");
  if (!(c.offset_range_m >= 0)) fail("offset_range_m", "must be >= 0");
  if (!(c.offset_range_deg >= 0)) fail("offset_range_deg", "must be >= 0");
  if (c.offset_steps < 1) fail("offset_steps", "must be >= 1");
  if (c.use_patch_net) {
    if (c.patch_grid < 1 || c.image_px % c.patch_grid != 0 || c.image_px / c.patch_grid != 32)
      fail("patch_grid", "image_px / patch_grid must be 32 (the patch network's input), got " +
                             std::to_string(c.image_px) + " / " + std::to_string(c.patch_grid));
  } else if (c.image_px < 32 || (c.image_px & (c.image_px - 1)) != 0) {
    fail("image_px", "the whole-image network needs a power of two >= 32");
  }
  if (c.patch_norm != "frozen" && c.patch_norm != "sample" && c.patch_norm != "batch")
    fail("patch_norm", "must be \"frozen\", \"sample\" or \"batch\", got \"" + c.patch_norm + "\"");
  if (c.l1_weight < 0) fail("l1_weight", "must be >= 0");
  if (c.l2_trans_weight < 0) fail("l2_trans_weight", "must be >= 0");
  if (c.l2_rot_weight_per_deg2 < 0) fail("l2_rot_weight_per_deg2", "must be >= 0");
  if (c.l3_det_weight < 0) fail("l3_det_weight", "must be >= 0");
  if (!(c.odom_sigma_m > 0)) fail("odom_sigma_m", "must be > 0");
  if (!(c.odom_sigma_deg > 0)) fail("odom_sigma_deg", "must be > 0");
  if (c.l3_run_frames < 1) fail("l3_run_frames", "must be >= 1");
  if (c.threads < 1) fail("threads", "must be >= 1");
  if (c.device != "cpu" && c.device != "cuda") fail("device", "must be \"cpu\" or \"cuda\"");
  if (c.scan_filter.k < 1) fail("scan_filter_k", "must be >= 1");
  if (c.scan_filter.min_intensity < 0 || c.scan_filter.min_intensity > 255)
    fail("scan_filter_min_intensity", "must be in [0, 255]");
  if (!(c.scan_filter.min_range_m >= 0)) fail("scan_filter_min_range_m", "must be >= 0");
}

nlohmann::json to_json(const ModelConfig& c) {
  return {{"preset", c.preset},
          {"image_px", c.image_px},
          {"res_m_per_px", c.res_m_per_px},
          {"offset_range_m", c.offset_range_m},
          {"offset_range_deg", c.offset_range_deg},
          {"offset_steps", c.offset_steps},
          {"patch_grid", c.patch_grid},
          {"sampling", c.sampling == Sampling::kNearest ? "nearest" : "bilinear"},
          {"use_mask_net", c.use_mask_net},
          {"use_patch_net", c.use_patch_net},
          {"patch_norm", c.patch_norm},
          {"l1_weight", c.l1_weight},
          {"l2_trans_weight", c.l2_trans_weight},
          {"l2_rot_weight_per_deg2", c.l2_rot_weight_per_deg2},
          {"l3_det_weight", c.l3_det_weight},
          {"odom_sigma_m", c.odom_sigma_m},
          {"odom_sigma_deg", c.odom_sigma_deg},
          {"l3_run_frames", c.l3_run_frames},
          {"threads", c.threads},
          {"device", c.device},
          {"scan_filter", scan_filter_name(c.scan_filter.kind)},
          {"scan_filter_k", c.scan_filter.k},
          {"scan_filter_min_intensity", c.scan_filter.min_intensity},
          {"scan_filter_min_range_m", c.scan_filter.min_range_m}};
}

namespace {

template <typename T>
void read_key(const nlohmann::json& j, const std::string& key, T& value,
              const std::string& source) {
  try {
    value = j.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(source + ": key '" + key + "' has the wrong type (" +
                                j.at(key).dump() + ")");
  }
}

}  // namespace

ModelConfig config_from_json(const nlohmann::json& j, const std::string& source) {
  if (!j.is_object()) throw std::invalid_argument(source + ": a config must be a JSON object");
  const std::set<std::string> known = [] {
    std::set<std::string> keys;
    const nlohmann::json defaults = to_json(ModelConfig{});
    for (const auto& [k, v] : defaults.items()) keys.insert(k);
    return keys;
  }();
  for (const auto& [key, value] : j.items()) {
    if (!known.count(key)) throw std::invalid_argument(source + ": unknown key '" + key + "'");
  }
  std::string preset = "paper";
  if (j.contains("preset")) read_key(j, "preset", preset, source);
  ModelConfig c = preset_config(preset);
  auto maybe = [&](const char* key, auto& field) {
    if (j.contains(key)) read_key(j, key, field, source);
  };
  maybe("image_px", c.image_px);
  maybe("res_m_per_px", c.res_m_per_px);
  maybe("offset_range_m", c.offset_range_m);
  maybe("offset_range_deg", c.offset_range_deg);
  maybe("offset_steps", c.offset_steps);
  maybe("patch_grid", c.patch_grid);
  if (j.contains("sampling")) {
    std::string s;
    read_key(j, "sampling", s, source);
    if (s != "nearest" && s != "bilinear")
      throw std::invalid_argument(source + ": key 'sampling' must be \"nearest\" or \"bilinear\"");
    c.sampling = s == "nearest" ? Sampling::kNearest : Sampling::kBilinear;
  }
  maybe("use_mask_net", c.use_mask_net);
  maybe("use_patch_net", c.use_patch_net);
  maybe("patch_norm", c.patch_norm);
  maybe("l1_weight", c.l1_weight);
  maybe("l2_trans_weight", c.l2_trans_weight);
  maybe("l2_rot_weight_per_deg2", c.l2_rot_weight_per_deg2);
  maybe("l3_det_weight", c.l3_det_weight);
  maybe("odom_sigma_m", c.odom_sigma_m);
  maybe("odom_sigma_deg", c.odom_sigma_deg);
  maybe("l3_run_frames", c.l3_run_frames);
  maybe("threads", c.threads);
  maybe("device", c.device);
  if (j.contains("scan_filter")) {
    std::string name;
    read_key(j, "scan_filter", name, source);
    try {
      c.scan_filter.kind = scan_filter_from_name(name);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(source + ": key 'scan_filter': " + e.what());
    }
  }
  maybe("scan_filter_k", c.scan_filter.k);
  maybe("scan_filter_min_intensity", c.scan_filter.min_intensity);
  maybe("scan_filter_min_range_m", c.scan_filter.min_range_m);
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
  return c;
}

ModelConfig load_config(const std::string& preset_or_path) {
  for (const auto& name : preset_names())
    if (name == preset_or_path) return preset_config(name);
  if (!std::filesystem::exists(preset_or_path)) {
    throw std::invalid_argument("'" + preset_or_path +
                                "' is neither a preset (paper, release, quick, ablation-3, "
                                "ablation-9) nor a config file");
  }
  std::ifstream in(preset_or_path);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(preset_or_path + ": not valid JSON: " + e.what());
  }
  return config_from_json(j, preset_or_path);
}

}  // namespace rall::core
