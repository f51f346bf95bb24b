#include "rall/core/model_config.hpp"

#include <filesystem>
#include <set>
#include <stdexcept>

#include "rall/base/json_reader.hpp"

namespace rall::core {

namespace {
const base::NamedChoices<Sampling> kSamplings = {{"nearest", Sampling::kNearest},
                                                 {"bilinear", Sampling::kBilinear}};
}  // namespace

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
          {"sampling", base::name_in(kSamplings, c.sampling)},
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

ModelConfig config_from_json(const nlohmann::json& j, const std::string& source) {
  base::JsonObjectReader r(j, source);
  static const std::set<std::string> known = [] {
    std::set<std::string> keys;
    const nlohmann::json defaults = to_json(ModelConfig{});
    for (const auto& [k, v] : defaults.items()) keys.insert(k);
    return keys;
  }();
  r.require_known(known);
  std::string preset = "paper";
  r.read("preset", preset);
  ModelConfig c;
  try {
    c = preset_config(preset);
  } catch (const std::invalid_argument& e) {
    r.fail("preset", e.what());
  }
  r.read("image_px", c.image_px);
  r.read("res_m_per_px", c.res_m_per_px);
  r.read("offset_range_m", c.offset_range_m);
  r.read("offset_range_deg", c.offset_range_deg);
  r.read("offset_steps", c.offset_steps);
  r.read("patch_grid", c.patch_grid);
  r.read_choice("sampling", c.sampling, kSamplings);
  r.read("use_mask_net", c.use_mask_net);
  r.read("use_patch_net", c.use_patch_net);
  r.read("patch_norm", c.patch_norm);
  r.read("l1_weight", c.l1_weight);
  r.read("l2_trans_weight", c.l2_trans_weight);
  r.read("l2_rot_weight_per_deg2", c.l2_rot_weight_per_deg2);
  r.read("l3_det_weight", c.l3_det_weight);
  r.read("odom_sigma_m", c.odom_sigma_m);
  r.read("odom_sigma_deg", c.odom_sigma_deg);
  r.read("l3_run_frames", c.l3_run_frames);
  r.read("threads", c.threads);
  r.read("device", c.device);
  std::string filter;
  if (r.read("scan_filter", filter)) {
    try {
      c.scan_filter.kind = scan_filter_from_name(filter);
    } catch (const std::invalid_argument& e) {
      r.fail("scan_filter", e.what());
    }
  }
  r.read("scan_filter_k", c.scan_filter.k);
  r.read("scan_filter_min_intensity", c.scan_filter.min_intensity);
  r.read("scan_filter_min_range_m", c.scan_filter.min_range_m);
  r.validated([&] { validate(c); });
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
  return config_from_json(base::read_json_file(preset_or_path), preset_or_path);
}

}  // namespace rall::core
