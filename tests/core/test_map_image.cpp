#include <gtest/gtest.h>

#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "rall/core/map_info.hpp"

namespace rall::core {
namespace {
namespace fs = std::filesystem;

class MapImage : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rall_core_map_image_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string expect_error(MapInfo& info) {
    try {
      load_map_image(info);
      ADD_FAILURE() << "no exception for " << info.image;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(info.image.string()), std::string::npos) << what;
      return what;
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(MapImage, LoadsAndFillsSize) {
  cv::Mat m = cv::Mat::zeros(30, 50, CV_8UC1);
  m.at<uchar>(3, 7) = 255;
  ASSERT_TRUE(cv::imwrite((dir_ / "m.png").string(), m));
  MapInfo info;
  info.image = dir_ / "m.png";
  info.res_m = 0.25;
  const cv::Mat loaded = load_map_image(info);
  EXPECT_EQ(loaded.type(), CV_8UC1);
  EXPECT_EQ(info.width_px, 50);
  EXPECT_EQ(info.height_px, 30);
  EXPECT_EQ(loaded.at<uchar>(3, 7), 255);
  EXPECT_EQ(cv::countNonZero(loaded), 1);
}

TEST_F(MapImage, MissingFile) {
  MapInfo info;
  info.image = dir_ / "absent.png";
  EXPECT_NE(expect_error(info).find("missing"), std::string::npos);
}

TEST_F(MapImage, RejectsColourAndSixteenBit) {
  ASSERT_TRUE(cv::imwrite((dir_ / "c.png").string(), cv::Mat::zeros(4, 4, CV_8UC3)));
  ASSERT_TRUE(cv::imwrite((dir_ / "w.png").string(), cv::Mat::zeros(4, 4, CV_16UC1)));
  MapInfo colour;
  colour.image = dir_ / "c.png";
  EXPECT_NE(expect_error(colour).find("8-bit single channel"), std::string::npos);
  MapInfo wide;
  wide.image = dir_ / "w.png";
  EXPECT_NE(expect_error(wide).find("8-bit single channel"), std::string::npos);
}

TEST_F(MapImage, RejectsSizeMismatch) {
  ASSERT_TRUE(cv::imwrite((dir_ / "m.png").string(), cv::Mat::zeros(4, 6, CV_8UC1)));
  MapInfo info;
  info.image = dir_ / "m.png";
  info.width_px = 4;
  info.height_px = 4;
  EXPECT_NE(expect_error(info).find("MapInfo says"), std::string::npos);
}

}  // namespace
}  // namespace rall::core
