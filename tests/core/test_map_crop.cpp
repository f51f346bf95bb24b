#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/core/map_crop_reference.hpp"

namespace rall::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kCrop = 64;

// 200 x 200 px at 0.25 m/px: x in [-25, 25), y in (-25.25, 24.75] (the formula's -1).
MapInfo synthetic_info() {
  return {"synthetic.png", 0.25, {-25, 25, -25, 25}, 200, 200};
}

// The occupied cell of the single-pixel tests: centre at world (5.125, 1.875).
constexpr int kDotCol = 91;
constexpr int kDotRow = 79;

cv::Mat dot_map(int half_size = 0) {
  cv::Mat m = cv::Mat::zeros(200, 200, CV_8UC1);
  for (int dr = -half_size; dr <= half_size; ++dr) {
    for (int dc = -half_size; dc <= half_size; ++dc) m.at<uchar>(kDotRow + dr, kDotCol + dc) = 255;
  }
  return m;
}

std::vector<cv::Point> occupied(const cv::Mat& img) {
  std::vector<cv::Point> pts;
  cv::findNonZero(img, pts);
  return pts;
}

TEST(MapCrop, DotCellCentreIsWhereTheTestsAssume) {
  const Eigen::Vector2d w = cell_to_world(synthetic_info(), kDotCol, kDotRow);
  EXPECT_DOUBLE_EQ(w.x(), 5.125);
  EXPECT_DOUBLE_EQ(w.y(), 1.875);
}

TEST(MapCrop, ForwardIsUpLeftIsLeft) {
  const cv::Mat map = dot_map();
  const MapInfo info = synthetic_info();
  struct Case {
    Pose2 pose;
    int row, col;
  };
  // Row = H/2 - 0.5 - forward/res, col = W/2 - 0.5 - left/res, for the dot's body coords.
  const Case cases[] = {
      {{0, 0, 0}, 11, 24},         // dot 5.125 ahead, 1.875 left: up and a little left
      {{0, 0, kPi / 2}, 24, 52},   // facing +y: dot 1.875 ahead, 5.125 to the right
      {{0, 0, kPi}, 52, 39},       // facing -x: dot behind and to the right
      {{0, 0, -kPi / 2}, 39, 11},  // facing -y: dot behind and to the left
      {{2.5, -1.25, 0}, 21, 19},   // translated: dot 2.625 ahead, 3.125 left
  };
  for (const Case& c : cases) {
    const CropResult crop = crop_map(map, info, c.pose, kCrop, kCrop, 0.25, Sampling::kNearest);
    ASSERT_EQ(crop.image.type(), CV_8UC1);
    ASSERT_EQ(crop.image.rows, kCrop);
    ASSERT_EQ(crop.image.cols, kCrop);
    EXPECT_EQ(crop.outside_px, 0);
    const std::vector<cv::Point> pts = occupied(crop.image);
    ASSERT_EQ(pts.size(), 1u) << "theta " << c.pose.theta;
    EXPECT_EQ(pts[0].y, c.row) << "theta " << c.pose.theta;
    EXPECT_EQ(pts[0].x, c.col) << "theta " << c.pose.theta;
  }
}

TEST(MapCrop, ArbitraryPoseDotLandsWhereBetweenSays) {
  const cv::Mat map = dot_map(1);  // 3 x 3 block so a rotated grid always hits it
  const MapInfo info = synthetic_info();
  const Eigen::Vector2d dot = cell_to_world(info, kDotCol, kDotRow);
  for (const Pose2& pose : {Pose2{1.3, -0.7, 0.4}, Pose2{4.0, 3.1, -2.2}, Pose2{6.2, 0.3, 3.0}}) {
    const CropResult crop = crop_map(map, info, pose, kCrop, kCrop, 0.25, Sampling::kNearest);
    const Pose2 body = between(pose, {dot.x(), dot.y(), 0.0});
    const double row_f = kCrop / 2.0 - body.x / 0.25;  // continuous, pixel centre at +0.5
    const double col_f = kCrop / 2.0 - body.y / 0.25;
    const std::vector<cv::Point> pts = occupied(crop.image);
    ASSERT_GE(pts.size(), 4u);
    double mean_r = 0.0, mean_c = 0.0;
    for (const cv::Point& p : pts) {
      EXPECT_LT(std::hypot(p.y + 0.5 - row_f, p.x + 0.5 - col_f), 2.2);
      mean_r += p.y + 0.5;
      mean_c += p.x + 0.5;
    }
    EXPECT_NEAR(mean_r / pts.size(), row_f, 0.5);
    EXPECT_NEAR(mean_c / pts.size(), col_f, 0.5);
  }
}

TEST(MapCrop, NearestMatchesOfficialCellLookup) {
  cv::Mat map(200, 200, CV_8UC1);
  cv::randu(map, 0, 256);
  const MapInfo info = synthetic_info();
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> xy(-30.0, 30.0), th(-kPi, kPi);
  for (int i = 0; i < 20; ++i) {
    const Pose2 pose{xy(rng), xy(rng), th(rng)};
    const CropResult crop = crop_map(map, info, pose, 48, 40, 0.3, Sampling::kNearest);
    int outside = 0;
    for (int r = 0; r < 48; ++r) {
      for (int c = 0; c < 40; ++c) {
        const Pose2 w = compose(pose, {(24 - (r + 0.5)) * 0.3, (20 - (c + 0.5)) * 0.3, 0.0});
        const Eigen::Vector2i cell = world_to_cell(info, w.x, w.y);
        const bool in = cell_in_map(info, cell);
        outside += in ? 0 : 1;
        const int expected = in ? map.at<uchar>(cell.y(), cell.x()) : 0;
        ASSERT_EQ(crop.image.at<uchar>(r, c), expected) << i << " " << r << " " << c;
      }
    }
    EXPECT_EQ(crop.outside_px, outside);
  }
}

TEST(MapCrop, BilinearMatchesFullMapRemap) {
  cv::Mat map(200, 200, CV_8UC1);
  cv::randu(map, 0, 256);
  cv::GaussianBlur(map, map, cv::Size(5, 5), 1.5);
  cv::Mat map_f;
  map.convertTo(map_f, CV_32F);
  const MapInfo info = synthetic_info();
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> xy(-30.0, 30.0), th(-kPi, kPi);
  for (int i = 0; i < 20; ++i) {
    const Pose2 pose{xy(rng), xy(rng), th(rng)};
    const CropResult crop =
        crop_map(map, info, pose, 32, 32, 0.2, Sampling::kBilinear, CropType::kFloat32);
    ASSERT_EQ(crop.image.type(), CV_32FC1);
    cv::Mat fx(32, 32, CV_32F), fy(32, 32, CV_32F), in(32, 32, CV_8U);
    for (int r = 0; r < 32; ++r) {
      for (int c = 0; c < 32; ++c) {
        const Pose2 w = compose(pose, {(16 - (r + 0.5)) * 0.2, (16 - (c + 0.5)) * 0.2, 0.0});
        const Eigen::Vector2d p = world_to_pixel(info, w.x, w.y);
        fx.at<float>(r, c) = static_cast<float>(p.x() - 0.5);
        fy.at<float>(r, c) = static_cast<float>(p.y() - 0.5);
        in.at<uchar>(r, c) = p.x() >= 0 && p.y() >= 0 && p.x() < 200 && p.y() < 200;
      }
    }
    cv::Mat expected;
    cv::remap(map_f, expected, fx, fy, cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    expected.setTo(0, in == 0);
    EXPECT_EQ(crop.outside_px, 32 * 32 - cv::countNonZero(in));
    // Window-relative coordinates can fall in a neighbouring 1/32 weight bin.
    EXPECT_LT(cv::norm(crop.image, expected, cv::NORM_INF), 255.0 / 16) << i;
  }
}

TEST(MapCrop, AxisAlignedCropIsTheMapWindow) {
  cv::Mat map(200, 200, CV_8UC1);
  cv::randu(map, 0, 256);
  const MapInfo info = synthetic_info();
  // (2.5, -1.25) is a cell corner: continuous pixel (col, row) = (104, 90).
  const Eigen::Vector2d centre = world_to_pixel(info, 2.5, -1.25);
  ASSERT_DOUBLE_EQ(centre.x(), 104.0);
  ASSERT_DOUBLE_EQ(centre.y(), 90.0);
  constexpr int kH = 40, kW = 30;
  // Facing +x (map up): the crop is the map window centred on the pose, as it is.
  const CropResult up = crop_map(map, info, {2.5, -1.25, 0}, kH, kW, 0.25, Sampling::kNearest);
  EXPECT_EQ(cv::countNonZero(up.image != map(cv::Rect(104 - kW / 2, 90 - kH / 2, kW, kH))), 0);
  // Facing +y (map left): the window turned clockwise, so what was left is now up.
  const CropResult left =
      crop_map(map, info, {2.5, -1.25, kPi / 2}, kH, kW, 0.25, Sampling::kNearest);
  cv::Mat turned;
  cv::rotate(map(cv::Rect(104 - kH / 2, 90 - kW / 2, kH, kW)), turned, cv::ROTATE_90_CLOCKWISE);
  EXPECT_EQ(cv::countNonZero(left.image != turned), 0);
}

TEST(MapCrop, OutsideCountedAndZero) {
  const cv::Mat map(200, 200, CV_8UC1, cv::Scalar(255));
  const MapInfo info = synthetic_info();
  struct Case {
    Pose2 pose;
    int outside;
  };
  const Case cases[] = {
      {{0, 0, 0}, 0},
      {{20, 0, 0}, 12 * kCrop},             // top edge x = 25: rows 0..11 beyond it
      {{0, 20, 0}, 13 * kCrop},             // left edge y = 24.75: columns 0..12
      {{0, -20, 0}, 11 * kCrop},            // right edge y = -25.25: columns 53..63
      {{20, 20, 0}, 12 * kCrop + 52 * 13},  // both
      {{1000, 1000, 0.3}, kCrop * kCrop},   // nowhere near
  };
  for (const Case& c : cases) {
    for (Sampling s : {Sampling::kNearest, Sampling::kBilinear}) {
      const CropResult crop = crop_map(map, info, c.pose, kCrop, kCrop, 0.25, s);
      EXPECT_EQ(crop.outside_px, c.outside) << c.pose.x << " " << c.pose.y;
      EXPECT_EQ(kCrop * kCrop - cv::countNonZero(crop.image), c.outside)
          << c.pose.x << " " << c.pose.y;
    }
  }
  // Top edge: the first row inside is row 12.
  const CropResult top = crop_map(map, info, {20, 0, 0}, kCrop, kCrop, 0.25, Sampling::kNearest);
  EXPECT_EQ(top.image.at<uchar>(11, 30), 0);
  EXPECT_EQ(top.image.at<uchar>(12, 30), 255);
}

// Map value = column index, so sampled values reveal the sample position.
cv::Mat column_gradient() {
  cv::Mat m(200, 200, CV_8UC1);
  for (int r = 0; r < 200; ++r) {
    for (int c = 0; c < 200; ++c) m.at<uchar>(r, c) = static_cast<uchar>(c);
  }
  return m;
}

TEST(MapCrop, BilinearVersusNearestOnGradient) {
  const cv::Mat map = column_gradient();
  const MapInfo info = synthetic_info();
  // y = -0.0625 puts crop column c at map col_f = c + 67.75 (a quarter pixel past a centre).
  const Pose2 pose{0, -0.0625, 0};
  const CropResult nearest = crop_map(map, info, pose, kCrop, kCrop, 0.25, Sampling::kNearest);
  const CropResult bilinear_f =
      crop_map(map, info, pose, kCrop, kCrop, 0.25, Sampling::kBilinear, CropType::kFloat32);
  const CropResult bilinear_u8 = crop_map(map, info, pose, kCrop, kCrop, 0.25, Sampling::kBilinear);
  ASSERT_EQ(bilinear_u8.image.type(), CV_8UC1);
  for (int r = 0; r < kCrop; r += 7) {
    for (int c = 0; c < kCrop; ++c) {
      EXPECT_EQ(nearest.image.at<uchar>(r, c), c + 67);
      EXPECT_FLOAT_EQ(bilinear_f.image.at<float>(r, c), c + 67.25f);
      EXPECT_EQ(bilinear_u8.image.at<uchar>(r, c), c + 67);
    }
  }
  // Facing +y the gradient runs down the crop: forward (+y) is towards lower columns.
  const Pose2 turned{0.0625, -0.0625, kPi / 2};
  const CropResult rot =
      crop_map(map, info, turned, kCrop, kCrop, 0.25, Sampling::kBilinear, CropType::kFloat32);
  for (int r = 0; r < kCrop; ++r) {
    for (int c = 0; c < kCrop; c += 9) EXPECT_NEAR(rot.image.at<float>(r, c), r + 67.25f, 1e-4);
  }
}

TEST(MapCrop, CoarserOutputResolutionPointSamples) {
  const cv::Mat map = column_gradient();
  const MapInfo info = synthetic_info();
  const CropResult crop =
      crop_map(map, info, {0, -0.0625, 0}, 32, 32, 0.5, Sampling::kNearest, CropType::kFloat32);
  ASSERT_EQ(crop.image.type(), CV_32FC1);
  EXPECT_EQ(crop.outside_px, 0);
  for (int c = 1; c < 32; ++c)
    EXPECT_EQ(crop.image.at<float>(5, c) - crop.image.at<float>(5, c - 1), 2.0f);
}

TEST(MapCrop, RejectsBadInput) {
  const cv::Mat map = dot_map();
  const MapInfo info = synthetic_info();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(crop_map(cv::Mat(), info, {}, 8, 8, 0.25, Sampling::kNearest),
               std::invalid_argument);
  EXPECT_THROW(
      crop_map(cv::Mat::zeros(200, 200, CV_8UC3), info, {}, 8, 8, 0.25, Sampling::kNearest),
      std::invalid_argument);
  EXPECT_THROW(
      crop_map(cv::Mat::zeros(100, 200, CV_8UC1), info, {}, 8, 8, 0.25, Sampling::kNearest),
      std::invalid_argument);
  EXPECT_THROW(crop_map(map, info, {}, 0, 8, 0.25, Sampling::kNearest), std::invalid_argument);
  EXPECT_THROW(crop_map(map, info, {}, 8, -1, 0.25, Sampling::kNearest), std::invalid_argument);
  EXPECT_THROW(crop_map(map, info, {}, 8, 8, 0.0, Sampling::kNearest), std::invalid_argument);
  EXPECT_THROW(crop_map(map, info, {}, 8, 8, nan, Sampling::kNearest), std::invalid_argument);
  EXPECT_THROW(crop_map(map, info, {nan, 0, 0}, 8, 8, 0.25, Sampling::kNearest),
               std::invalid_argument);
  EXPECT_THROW(crop_map(map, info, {0, 0, std::numeric_limits<double>::infinity()}, 8, 8, 0.25,
                        Sampling::kBilinear),
               std::invalid_argument);
}

// The fast crop against the kept reference, byte for byte: random poses on a random map, some
// partly or wholly outside it, both samplings, both output types, at two resolutions.
TEST(MapCrop, FastCropIsTheReferenceByteForByte) {
  cv::Mat map(200, 200, CV_8UC1);
  cv::randu(map, 0, 256);
  const MapInfo info = synthetic_info();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> where(-40.0, 40.0), heading(-kPi, kPi);
  int partly_outside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Pose2 pose{where(rng), where(rng), heading(rng)};
    for (Sampling sampling : {Sampling::kNearest, Sampling::kBilinear}) {
      for (CropType type : {CropType::kSameAsMap, CropType::kFloat32}) {
        for (double res : {0.25, 0.125}) {
          const CropResult fast = crop_map(map, info, pose, kCrop, kCrop + 8, res, sampling, type);
          const CropResult ref =
              crop_map_reference(map, info, pose, kCrop, kCrop + 8, res, sampling, type);
          ASSERT_EQ(fast.image.type(), ref.image.type()) << trial;
          ASSERT_EQ(fast.image.size(), ref.image.size()) << trial;
          EXPECT_EQ(cv::norm(fast.image, ref.image, cv::NORM_INF), 0.0) << trial;
          EXPECT_EQ(fast.outside_px, ref.outside_px) << trial;
          partly_outside += fast.outside_px > 0 && fast.outside_px < kCrop * (kCrop + 8);
        }
      }
    }
  }
  EXPECT_GT(partly_outside, 0);  // the borders were exercised
}

}  // namespace
}  // namespace rall::core
