// The measurement model end to end: weights refused by name, model files round trip, gradients
// reach every convolution, and one optimiser step on L1 + L2 lowers the loss.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>

#include "error_of.hpp"
#include "rall/core/nn/rall_net.hpp"
#include "rall/core/nn/weights.hpp"
#include "rall/core/tracking/measurement_model.hpp"
#include "shared_data.hpp"
#include "tiny_model_config.hpp"

using namespace rall::core;
using namespace rall::core::nn;

using rall::test::error_of;

namespace {

// Structured inputs: a few bright blocks, the map a shifted copy of the scan.
std::pair<torch::Tensor, torch::Tensor> fixed_batch(int64_t n, int64_t size) {
  torch::manual_seed(3);
  torch::Tensor scan = torch::zeros({n, 1, size, size});
  for (int64_t b = 0; b < n; ++b)
    for (int k = 0; k < 6; ++k) {
      const int64_t r = torch::randint(4, size - 12, {1}).item<int64_t>();
      const int64_t c = torch::randint(4, size - 12, {1}).item<int64_t>();
      scan.index_put_({b, 0, torch::indexing::Slice(r, r + 6), torch::indexing::Slice(c, c + 3)},
                      1.0);
    }
  scan += 0.05 * torch::rand({n, 1, size, size});
  const torch::Tensor map = torch::roll(scan, {1, -1}, {2, 3}).clamp(0, 1);
  return {scan.clamp(0, 1), map};
}

// Conv biases followed by a normalisation that removes a per-channel constant: both convs of
// every D-Net (net.0, net.3) and the feature heads' conv (net.0) are followed by InstanceNorm;
// the patch network's convs (net.0, .3, .6, .9) by BatchNorm. Names as in named_parameters().
bool is_cancelled_bias(const std::string& name) {
  auto ends_with = [&](const std::string& suffix) {
    return name.size() >= suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (name.rfind("patch_net.", 0) == 0) {
    return ends_with("net.0.bias") || ends_with("net.3.bias") || ends_with("net.6.bias") ||
           ends_with("net.9.bias");
  }
  if (name.find("mask_net") != std::string::npos) return false;
  return ends_with("net.0.bias") || ends_with("net.3.bias");
}

}  // namespace

TEST(RallNet, OfficialWeightsWithoutThePatchNetworkAreRefusedByName) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  const auto path = root / "weights" / "siamese_2020-08-19.safetensors";
  const std::string message = error_of([&] { load_model(path, preset_config("quick")); });
  EXPECT_NE(message.find("missing tensor patch_net.net.0.weight"), std::string::npos) << message;
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  // The embedding networks alone load fine.
  RallNet net(preset_config("quick"));
  EXPECT_NO_THROW(load_embedding_weights(net, path));
}

TEST(RallNet, MisShapedMissingAndExtraTensorsAreNamed) {
  RallNet net(rall::test::tiny_model_config());
  SafetensorsFile file;
  store_module_state(*net->embedding, file, "");
  file.tensors["lidar_nn.conv_down_1.net.0.weight"].shape = {8, 1, 9};  // same byte count
  file.tensors.erase("radar_nn.conv_up_2.net.3.bias");
  file.tensors["radar_nn.extra"] = file.tensors["feat_net_radar.net.0.bias"];
  const std::string message = error_of([&] { load_module_state(*net->embedding, file, "w.st"); });
  EXPECT_NE(message.find("lidar_nn.conv_down_1.net.0.weight has shape [8, 1, 9] in the file, "
                         "the model expects [8, 1, 3, 3]"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("missing tensor radar_nn.conv_up_2.net.3.bias"), std::string::npos);
  EXPECT_NE(message.find("unexpected tensor radar_nn.extra"), std::string::npos);
}

TEST(RallNet, ModelFilesRoundTripWithConfigAndBatchNormBuffers) {
  const ModelConfig config = rall::test::tiny_model_config();
  RallNet net(config);
  const auto [scan, map] = fixed_batch(1, config.image_px);
  net->train();
  net->forward(scan, map);  // moves the batch-norm running statistics off their defaults
  net->eval();
  const OffsetDistribution before = net->forward(scan, map);
  const auto path = std::filesystem::temp_directory_path() / "rall_test_model.safetensors";
  save_model(path, net);
  RallNet loaded = load_model(path);
  EXPECT_EQ(to_json(loaded->config), to_json(config));
  loaded->eval();
  const OffsetDistribution after = loaded->forward(scan, map);
  EXPECT_TRUE(torch::allclose(before.log_volume, after.log_volume, 1e-5, 1e-6));
}

// Ablation A (no masking network) starts from the same embedding warm start as the others:
// the warm start's masking network is skipped, its other embedding tensors are loaded.
TEST(RallNet, ANetWithoutTheMaskLoadsTheEmbeddingsOfOneWithIt) {
  const ModelConfig with_mask = rall::test::tiny_model_config();
  RallNet source(with_mask);
  const auto path = std::filesystem::temp_directory_path() / "rall_test_masked.safetensors";
  save_model(path, source);
  ModelConfig without_mask = with_mask;
  without_mask.use_mask_net = false;
  RallNet target(without_mask);
  ASSERT_NO_THROW(load_embedding_weights(target, path));
  EXPECT_TRUE(torch::equal(target->embedding->radar_nn->parameters()[0],
                           source->embedding->radar_nn->parameters()[0]));
}

// One (1, H, W) image of a batch as CV_32F.
cv::Mat image_of(const torch::Tensor& t) {
  const torch::Tensor c = t.squeeze(0).contiguous();
  return cv::Mat(static_cast<int>(c.size(0)), static_cast<int>(c.size(1)), CV_32F,
                 c.data_ptr<float>())
      .clone();
}

// The tracker's measurement of one scan against several crops (the search embeds the scan
// once) gives what the network gives on each pair.
TEST(NetworkMeasurement, MeasureCropsMatchesTheNetworkOnEachCrop) {
  const ModelConfig config = rall::test::tiny_model_config();
  torch::manual_seed(11);
  RallNet net(config);
  const auto [scans, maps] = fixed_batch(3, config.image_px);
  net->train();
  net->forward(scans, maps);
  net->eval();
  const auto path = std::filesystem::temp_directory_path() / "rall_test_measure_crops.safetensors";
  save_model(path, net);
  const auto model = make_network_measurement(path, std::nullopt, 1);
  const cv::Mat scan = image_of(scans[0]);
  const std::vector<cv::Mat> crops = {image_of(maps[0]), image_of(maps[1]), image_of(maps[2])};
  const std::vector<Pose2> at = {{0, 0, 0}, {1, 2, 0.1}, {-3, 4, -0.2}};
  const auto measured = model->measure_crops(scan, crops, at, true);
  ASSERT_EQ(measured.size(), 3u);
  torch::NoGradGuard no_grad;
  for (int i = 0; i < 3; ++i) {
    const OffsetDistribution d = net->forward(scans.slice(0, 0, 1), maps.slice(0, i, i + 1));
    EXPECT_NEAR(measured[i].mean.x, d.mean[0][0].item<double>(), 1e-5) << "crop " << i;
    EXPECT_NEAR(measured[i].mean.y, d.mean[0][1].item<double>(), 1e-5) << "crop " << i;
    EXPECT_NEAR(measured[i].mean.theta, d.mean[0][2].item<double>(), 1e-6) << "crop " << i;
    EXPECT_NEAR(measured[i].variance.x(), d.variance[0][0].item<double>(), 1e-5) << "crop " << i;
    EXPECT_EQ(measured[i].volume.at.x, at[i].x);
    EXPECT_GT(measured[i].embedding_distance, 0.0);
  }
  // Each crop is measured for itself (no result repeated from another crop).
  EXPECT_NE(measured[0].embedding_distance, measured[1].embedding_distance);
  EXPECT_NE(measured[1].mean.x, measured[2].mean.x);
  const std::string wrong = error_of([&] { model->measure_crops(scan, crops, {at[0]}, false); });
  EXPECT_NE(wrong.find("3 crops but 1 poses"), std::string::npos) << wrong;
}

TEST(RallNet, DistributionIsNormalisedWithMeanAndVarianceOnTheGrid) {
  const ModelConfig config = rall::test::tiny_model_config();
  RallNet net(config);
  net->eval();
  const auto [scan, map] = fixed_batch(2, config.image_px);
  const OffsetDistribution d = net->forward(scan, map);
  EXPECT_TRUE(torch::allclose(d.log_volume.exp().sum({1, 2, 3}), torch::ones({2}), 1e-5));
  EXPECT_TRUE(torch::allclose(d.p_x.sum(1), torch::ones({2}), 1e-5));
  EXPECT_LE(d.mean.abs().select(1, 0).max().item<double>(), config.offset_range_m + 1e-6);
  EXPECT_GE(d.variance.min().item<double>(), 0.0);
}

TEST(RallNet, OneStepOnL1L2ReachesEveryConvolutionAndLowersTheLoss) {
  const ModelConfig config = rall::test::tiny_model_config();
  torch::manual_seed(11);
  RallNet net(config);
  net->train();
  const auto [scan, map] = fixed_batch(2, config.image_px);
  const torch::Tensor truth =
      torch::tensor({{1.0, -1.0, 0.0}, {-1.0, 1.0, 2.0 * M_PI / 180}}, torch::kFloat32);
  auto loss_of = [&] {
    return offset_losses(net->forward(scan, map), truth, net->grid, config).total;
  };
  const torch::Tensor loss = loss_of();
  loss.backward();

  std::vector<std::string> cancelled;
  const auto params = net->named_parameters(true);
  for (const auto& item : params) {
    const std::string& name = item.key();
    ASSERT_TRUE(item.value().grad().defined()) << name << " got no gradient";
    const double g = item.value().grad().abs().mean().item<double>();
    if (is_cancelled_bias(name)) {
      // Zero up to rounding: far below its own conv weight's gradient.
      const std::string weight = name.substr(0, name.size() - 4) + "weight";
      const double gw = params[weight].grad().abs().mean().item<double>();
      EXPECT_LT(g, 1e-3 * gw) << name << " should be cancelled by the following normalisation";
      cancelled.push_back(name);
    } else {
      EXPECT_GT(g, 0.0) << name << " has a zero gradient";
    }
  }
  // Every D-Net and head conv bias of the three U-Nets (18 x 3), the 2 feature heads and the 4
  // patch-network convs are followed by InstanceNorm / BatchNorm.
  EXPECT_EQ(cancelled.size(), 18u * 3u + 2u + 4u);

  // One plain SGD step sized to lower the loss by about 1 % to first order. The loss is steeply
  // curved (the mask multiplies the scan, instance norms divide by small deviations; gradients
  // checked against finite differences), so a fixed learning rate is either too timid or
  // overshoots; the step is set from the gradient norm instead.
  double squared_norm = 0.0;
  for (const auto& p : net->parameters()) squared_norm += p.grad().pow(2).sum().item<double>();
  const double before = loss.item<double>();
  torch::optim::SGD optimiser(net->parameters(),
                              torch::optim::SGDOptions(0.01 * before / squared_norm));
  optimiser.step();
  const double after = loss_of().item<double>();
  EXPECT_LT(after, before) << "one SGD step did not lower L1 + L2 on the fixed batch";
}

TEST(PatchNet, MismatchInitScoresEachCandidateByItsOwnChannel) {
  torch::NoGradGuard no_grad;
  const int64_t n = 27;
  PatchNet net(n, 2);
  net->init_as_mismatch_detector();
  // Per-candidate statistics that differ: the zero threshold must not let them reorder scores.
  for (const auto& m : net->modules(false))
    if (auto* bn = m->as<torch::nn::BatchNorm2d>()) {
      bn->running_mean.copy_(torch::linspace(0.1, 2.0, n));
      bn->running_var.copy_(torch::linspace(0.5, 3.0, n));
    }
  net->zero_threshold_batch_norm();
  net->eval();
  torch::manual_seed(4);
  // Channel c: noise plus a positive mismatch growing with |c - 13|; channel 13 has none.
  torch::Tensor d = 0.01 * torch::randn({1, n, 64, 64});
  for (int64_t c = 0; c < n; ++c) d[0][c] += 0.1 * std::abs(static_cast<double>(c - 13));
  const torch::Tensor s = net->forward(d)[0];
  EXPECT_EQ(s.argmin().item<int64_t>(), 13);
  for (int64_t c = 0; c < 12; ++c)  // monotone in the mismatch on either side
    EXPECT_GT(s[c].item<double>(), s[c + 1].item<double>()) << c;
  // No cross talk: changing one candidate's channel leaves every other score as it was.
  torch::Tensor d2 = d.clone();
  d2[0][5] += 1.0;
  const torch::Tensor s2 = net->forward(d2)[0];
  EXPECT_GT(s2[5].item<double>(), s[5].item<double>() + 0.1);
  for (int64_t c = 0; c < n; ++c)
    if (c != 5) {
      EXPECT_NEAR(s2[c].item<double>(), s[c].item<double>(), 1e-5) << c;
    }
  // The temperature scales the scores.
  net->scale_scores(3.0);
  EXPECT_TRUE(torch::allclose(net->forward(d)[0], 3.0 * s, 1e-4, 1e-5));
}
