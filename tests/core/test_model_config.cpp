#include <gtest/gtest.h>

#include "rall/base/input_error.hpp"
#include "rall/core/model_config.hpp"

using namespace rall::core;

TEST(ModelConfig, PresetsMatchThePaperAndTheRelease) {
  const ModelConfig paper = preset_config("paper");
  EXPECT_EQ(paper.image_px, 512);
  EXPECT_DOUBLE_EQ(paper.res_m_per_px, 0.25);
  EXPECT_EQ(paper.candidates(), 343);
  EXPECT_EQ(paper.patch_px(), 32);
  EXPECT_DOUBLE_EQ(paper.l2_trans_weight, 1.0);
  EXPECT_DOUBLE_EQ(paper.l2_rot_weight_per_deg2, 5.0);
  const ModelConfig release = preset_config("release");
  EXPECT_DOUBLE_EQ(release.l2_trans_weight, 5.0);
  EXPECT_DOUBLE_EQ(release.l2_rot_weight_per_deg2, 1.0);
  EXPECT_DOUBLE_EQ(release.l3_det_weight, 10.0);
  EXPECT_EQ(release.l3_run_frames, 5);
  const ModelConfig quick = preset_config("quick");
  EXPECT_EQ(quick.image_px, 256);
  EXPECT_EQ(quick.candidates(), 125);
  EXPECT_EQ(quick.patch_px(), 32);
  EXPECT_EQ(preset_config("ablation-3").candidates(), 27);
  EXPECT_DOUBLE_EQ(preset_config("ablation-3").offset_range_m, 2.0);
  EXPECT_EQ(preset_config("ablation-9").candidates(), 729);
  for (const auto& name : preset_names()) EXPECT_NO_THROW(validate(preset_config(name))) << name;
  EXPECT_THROW(preset_config("fast"), std::invalid_argument);
}

TEST(ModelConfig, JsonRoundTripAndOverrides) {
  ModelConfig c = preset_config("quick");
  c.sampling = Sampling::kBilinear;
  c.threads = 1;
  const ModelConfig back = config_from_json(to_json(c));
  EXPECT_EQ(to_json(back), to_json(c));
  const ModelConfig over = config_from_json({{"preset", "quick"}, {"offset_steps", 3}});
  EXPECT_EQ(over.image_px, 256);
  EXPECT_EQ(over.offset_steps, 3);
}

TEST(ModelConfig, RejectsUnknownKeysBadTypesAndBadValuesByName) {
  auto message = [](const nlohmann::json& j) {
    try {
      config_from_json(j, "my.json");
    } catch (const rall::base::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({{"image_size", 256}}).find("unknown key 'image_size'"), std::string::npos);
  EXPECT_NE(message({{"image_px", "big"}}).find("'image_px'"), std::string::npos);
  EXPECT_NE(message({{"image_px", 250}}).find("image_px"), std::string::npos);
  EXPECT_NE(message({{"patch_grid", 8}}).find("patch_grid"), std::string::npos);  // 512 / 8 != 32
  EXPECT_NE(message({{"sampling", "cubic"}}).find("sampling"), std::string::npos);
  EXPECT_NE(message({{"device", "tpu"}}).find("device"), std::string::npos);
  EXPECT_NE(message({{"image_px", 250}}).find("my.json"), std::string::npos);
}
