// The port of the embedding networks reproduces the official PyTorch outputs on the golden pair.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "rall/core/embed.hpp"
#include "rall/core/npy.hpp"
#include "shared_data.hpp"

using namespace rall::core;

namespace {

double max_abs_error(const cv::Mat& ours, const NpyArray& golden) {
  EXPECT_EQ(golden.shape.size(), 2u);
  EXPECT_EQ(golden.shape[0], ours.rows);
  EXPECT_EQ(golden.shape[1], ours.cols);
  double worst = 0;
  for (int r = 0; r < ours.rows; ++r)
    for (int c = 0; c < ours.cols; ++c) {
      const double d =
          std::abs(ours.at<float>(r, c) - golden.data[static_cast<std::size_t>(r * ours.cols + c)]);
      worst = std::max(worst, d);
    }
  return worst;
}

}  // namespace

TEST(EmbedGolden, OfficialWeightsReproduceTheOfficialOutputs) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  const auto golden = root / "golden";
  const cv::Mat scan = cv::imread((golden / "scan_128.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat map = cv::imread((golden / "map_128.png").string(), cv::IMREAD_UNCHANGED);
  const EmbedResult out =
      embed_images(root / "weights" / "siamese_2020-08-19.safetensors", scan, map, 2);
  const std::pair<const char*, const cv::Mat*> checks[] = {{"mask", &out.mask},
                                                           {"scan_masked", &out.scan_masked},
                                                           {"scan_feature", &out.scan_feature},
                                                           {"map_feature", &out.map_feature}};
  for (const auto& [name, mat] : checks) {
    const double err = max_abs_error(*mat, read_npy(golden / (std::string(name) + ".npy")));
    EXPECT_LT(err, 1e-4) << name << " max abs error " << err;
    std::cout << name << ": max abs error " << err << "\n";
  }
}

TEST(EmbedGolden, RejectsBadInputsByName) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  const auto weights = root / "weights" / "siamese_2020-08-19.safetensors";
  const cv::Mat ok(64, 64, CV_8UC1, cv::Scalar(0));
  const cv::Mat odd(100, 64, CV_8UC1, cv::Scalar(0));
  const cv::Mat color(64, 64, CV_8UC3, cv::Scalar(0));
  try {
    embed_images(weights, odd, ok, 1);
    FAIL() << "a 64 x 100 scan was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scan image is 64 x 100"), std::string::npos) << e.what();
  }
  EXPECT_THROW(embed_images(weights, ok, color, 1), std::invalid_argument);
}
