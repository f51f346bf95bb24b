// Checks the documented pixel and crop conventions against the official RaLL maps and
// ground truth: with a wrong formula, axis or heading the vehicle would be seen driving
// through walls or in blank canvas, and its heading would not match its motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/core/map_info.hpp"
#include "rall/core/pose2.hpp"
#include "shared_data.hpp"

namespace rall::core {
namespace {
namespace fs = std::filesystem;

constexpr int kSubsample = 10;  // every 10th ground-truth pose
constexpr double kShiftM = 10.0;
constexpr int kOccupied = 127;  // value > this counts as occupied
constexpr double kPi = 3.14159265358979323846;

struct RealMap {
  const char* name;
  const char* png;
  std::array<double, 4> abcd;
  const char* gt_folder;
  const char* gt_prefix;
};

const RealMap kMaps[] = {
    {"oxford", "oxford_laser_map.png", {-800, 1200, -500, 1500}, "RobotCar", "pose_xy_"},
    {"dcc", "laser_map_dcc.png", {-200, 600, -200, 600}, "MulRan", "pose_dcc_"},
    {"kaist", "laser_map_kaist.png", {-200, 800, -500, 500}, "MulRan", "pose_kaist_"},
    {"riverside",
     "laser_map_riverside.png",
     {-1100, 1100, -400, 1800},
     "MulRan",
     "pose_riverside_"},
};

struct Loaded {
  MapInfo info;
  cv::Mat image;
  std::vector<std::vector<Pose2>> runs;  // one per ground-truth file, full rate
};

std::vector<Pose2> read_poses(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Pose2> poses;
  Pose2 p;
  while (in >> p.x >> p.y >> p.theta) poses.push_back(p);
  return poses;
}

// Maps are large; each is decoded once per test binary.
const Loaded& load(const fs::path& root, const RealMap& m) {
  static std::map<std::string, Loaded> cache;
  auto it = cache.find(m.name);
  if (it != cache.end()) return it->second;
  Loaded l;
  l.info.image = root / "maps" / m.png;
  l.info.res_m = 0.25;
  l.info.convention_abcd = m.abcd;
  l.image = load_map_image(l.info);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(root / "gt_poses" / m.gt_folder)) {
    if (e.path().filename().string().rfind(m.gt_prefix, 0) == 0) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) l.runs.push_back(read_poses(f));
  return cache.emplace(m.name, std::move(l)).first->second;
}

std::vector<Pose2> subsampled(const Loaded& l) {
  std::vector<Pose2> out;
  for (const auto& run : l.runs) {
    for (std::size_t i = 0; i < run.size(); i += kSubsample) out.push_back(run[i]);
  }
  return out;
}

// How a path sits on the map: the share of its in-map positions on an occupied cell, and
// the mean occupancy of the 20 m x 20 m window around each (how much mapped structure is
// near it). The official maps are mostly blank canvas outside the mapped corridor, so the
// window, not the whole image, is the fair "random position nearby" baseline.
struct PathStats {
  double inside = 0.0;       // fraction of positions in the map
  double on_occupied = 0.0;  // of those in the map
  double nearby = 0.0;       // mean window occupancy around those in the map
};

constexpr int kWindowHalfPx = 40;  // 10 m at 0.25 m/px

PathStats path_stats(const Loaded& l, const cv::Mat& occupied,
                     const std::vector<Eigen::Vector2d>& xy) {
  PathStats st;
  int in = 0, occ = 0;
  for (const Eigen::Vector2d& p : xy) {
    const Eigen::Vector2i cell = world_to_cell(l.info, p.x(), p.y());
    if (!cell_in_map(l.info, cell)) continue;
    ++in;
    occ += occupied.at<uchar>(cell.y(), cell.x()) != 0 ? 1 : 0;
    const cv::Rect window = cv::Rect(cell.x() - kWindowHalfPx, cell.y() - kWindowHalfPx,
                                     2 * kWindowHalfPx + 1, 2 * kWindowHalfPx + 1) &
                            cv::Rect(0, 0, occupied.cols, occupied.rows);
    st.nearby += static_cast<double>(cv::countNonZero(occupied(window))) / window.area();
  }
  st.inside = xy.empty() ? 0.0 : static_cast<double>(in) / xy.size();
  if (in > 0) {
    st.on_occupied = static_cast<double>(occ) / in;
    st.nearby /= in;
  }
  return st;
}

// A path placed by the right convention stays in the map, runs through mapped structure and
// keeps off the occupied cells of that structure (it drives on roads).
bool looks_like_driving(const PathStats& st, double map_occupancy) {
  return st.inside > 0.99 && st.nearby > 3.0 * map_occupancy && st.on_occupied < 0.5 * st.nearby;
}

TEST(RealMapConventions, GroundTruthDrivesBetweenOccupiedCells) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  for (const RealMap& m : kMaps) {
    const Loaded& l = load(root, m);
    ASSERT_FALSE(l.runs.empty()) << m.name;
    const cv::Mat occupied = l.image > kOccupied;
    const double map_occ = static_cast<double>(cv::countNonZero(occupied)) / occupied.total();

    std::vector<Eigen::Vector2d> gt, shifted, swapped, y_mirrored, x_mirrored;
    for (const Pose2& p : subsampled(l)) {
      gt.emplace_back(p.x, p.y);
      shifted.emplace_back(p.x + kShiftM, p.y);
      shifted.emplace_back(p.x - kShiftM, p.y);
      shifted.emplace_back(p.x, p.y + kShiftM);
      shifted.emplace_back(p.x, p.y - kShiftM);
      swapped.emplace_back(p.y, p.x);
      y_mirrored.emplace_back(p.x, -p.y);
      x_mirrored.emplace_back(-p.x, p.y);
    }
    const PathStats g = path_stats(l, occupied, gt);
    const PathStats s = path_stats(l, occupied, shifted);
    std::cout << std::fixed << std::setprecision(4) << "[" << m.name << "] " << gt.size()
              << " poses: map occupancy " << map_occ << ", GT on occupied " << g.on_occupied
              << ", shifted +-10 m on occupied " << s.on_occupied
              << ", occupancy within 10 m of GT " << g.nearby << ", GT in map " << g.inside
              << std::endl;
    RecordProperty(std::string(m.name) + "_map_occupancy", std::to_string(map_occ));
    RecordProperty(std::string(m.name) + "_gt_on_occupied", std::to_string(g.on_occupied));
    RecordProperty(std::string(m.name) + "_shifted_on_occupied", std::to_string(s.on_occupied));
    RecordProperty(std::string(m.name) + "_near_gt_occupancy", std::to_string(g.nearby));

    EXPECT_TRUE(looks_like_driving(g, map_occ)) << m.name;
    EXPECT_LT(g.on_occupied, 0.3 * s.on_occupied) << m.name;

    // The same test must reject paths placed by plausible wrong conventions.
    const std::pair<const char*, const std::vector<Eigen::Vector2d>*> controls[] = {
        {"shifted +-10 m", &shifted},
        {"x and y swapped", &swapped},
        {"y mirrored", &y_mirrored},
        {"x mirrored", &x_mirrored}};
    for (const auto& [name, path] : controls) {
      const PathStats c = path_stats(l, occupied, *path);
      std::cout << "    control " << name << ": in map " << c.inside << ", on occupied "
                << c.on_occupied << ", within 10 m " << c.nearby << std::endl;
      EXPECT_FALSE(looks_like_driving(c, map_occ)) << m.name << ", control " << name;
    }
  }
}

TEST(RealMapConventions, HeadingPointsAlongTheMotion) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  for (const RealMap& m : kMaps) {
    const Loaded& l = load(root, m);
    std::vector<double> lateral_angle;  // |atan2(left, forward)| of the next >= 2 m of motion
    for (const auto& run : l.runs) {
      for (std::size_t i = 0; i < run.size(); i += kSubsample) {
        for (std::size_t j = i + 1; j < run.size() && j < i + 100; ++j) {
          const Pose2 d = between(run[i], run[j]);
          if (std::hypot(d.x, d.y) < 2.0) continue;
          lateral_angle.push_back(std::abs(std::atan2(d.y, d.x)));
          break;
        }
      }
    }
    ASSERT_GT(lateral_angle.size(), 50u) << m.name;
    std::sort(lateral_angle.begin(), lateral_angle.end());
    const double median_deg = lateral_angle[lateral_angle.size() / 2] * 180.0 / kPi;
    const double p90_deg = lateral_angle[lateral_angle.size() * 9 / 10] * 180.0 / kPi;
    std::cout << std::fixed << std::setprecision(3) << "[" << m.name
              << "] motion direction vs heading: median " << median_deg << " deg, 90th pct "
              << p90_deg << " deg over " << lateral_angle.size() << " steps" << std::endl;
    EXPECT_LT(median_deg, 5.0) << m.name;
    EXPECT_LT(p90_deg, 20.0) << m.name;
  }
}

// An interior ground-truth pose, heading well away from the map axes, whose crop has some
// structure in it.
Pose2 interior_pose(const Loaded& l, int size) {
  for (const Pose2& p : subsampled(l)) {
    if (std::abs(std::sin(2.0 * p.theta)) < 0.5) continue;
    const CropResult a = crop_map(l.image, l.info, p, size, size, 0.25, Sampling::kNearest);
    const CropResult b = crop_map(l.image, l.info, compose(p, {kShiftM, kShiftM, 0}), size, size,
                                  0.25, Sampling::kNearest);
    if (a.outside_px == 0 && b.outside_px == 0 && cv::countNonZero(a.image) > size * size / 50) {
      return p;
    }
  }
  ADD_FAILURE() << "no interior pose with structure";
  return {};
}

int mismatches(const cv::Mat& a, const cv::Mat& b) {
  return cv::countNonZero(a != b);
}

TEST(RealMapConventions, CropShiftedForwardIsTheCropMovedDown) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  constexpr int kSize = 256;
  const int shift_px = static_cast<int>(std::lround(kShiftM / 0.25));
  for (const RealMap& m : kMaps) {
    const Loaded& l = load(root, m);
    const Pose2 p = interior_pose(l, kSize);
    const cv::Mat base = crop_map(l.image, l.info, p, kSize, kSize, 0.25, Sampling::kNearest).image;
    const cv::Mat ahead = crop_map(l.image, l.info, compose(p, {kShiftM, 0, 0}), kSize, kSize, 0.25,
                                   Sampling::kNearest)
                              .image;
    const cv::Mat leftward = crop_map(l.image, l.info, compose(p, {0, kShiftM, 0}), kSize, kSize,
                                      0.25, Sampling::kNearest)
                                 .image;
    EXPECT_GT(mismatches(base, ahead), 0) << m.name;
    EXPECT_GT(mismatches(base, leftward), 0) << m.name;
    // Moving 10 m forward brings what was 40 rows up to the same place 40 rows lower.
    const cv::Rect upper(0, 0, kSize, kSize - shift_px),
        lower(0, shift_px, kSize, kSize - shift_px);
    EXPECT_EQ(mismatches(ahead(lower), base(upper)), 0) << m.name;
    const cv::Rect left_part(0, 0, kSize - shift_px, kSize);
    const cv::Rect right_part(shift_px, 0, kSize - shift_px, kSize);
    EXPECT_EQ(mismatches(leftward(right_part), base(left_part)), 0) << m.name;
    std::cout << "[" << m.name << "] crop at (" << p.x << ", " << p.y << ", " << p.theta
              << "): occupied " << cv::countNonZero(base) << " px, forward-shift changes "
              << mismatches(base, ahead) << " px, overlap mismatches "
              << mismatches(ahead(lower), base(upper)) << std::endl;
  }
}

TEST(RealMapConventions, AxisAlignedCropIsTheMapWindow) {
  RALL_REQUIRE_SHARED_DATA(root, "rall-official");
  constexpr int kH = 200, kW = 160;
  for (const RealMap& m : kMaps) {
    const Loaded& l = load(root, m);
    Pose2 p = interior_pose(l, 256);
    // Snap to a cell corner so crop pixels land on map pixels.
    p.x = std::round(p.x / 0.25) * 0.25;
    p.y = std::round(p.y / 0.25) * 0.25;
    const Eigen::Vector2d c = world_to_pixel(l.info, p.x, p.y);
    const int col0 = static_cast<int>(std::lround(c.x())),
              row0 = static_cast<int>(std::lround(c.y()));

    p.theta = 0.0;  // facing +x, map up: the crop is the window as it is
    const cv::Mat up = crop_map(l.image, l.info, p, kH, kW, 0.25, Sampling::kNearest).image;
    EXPECT_EQ(mismatches(up, l.image(cv::Rect(col0 - kW / 2, row0 - kH / 2, kW, kH))), 0) << m.name;

    p.theta = kPi / 2;  // facing +y, map left: the window turned clockwise
    const cv::Mat left = crop_map(l.image, l.info, p, kH, kW, 0.25, Sampling::kNearest).image;
    cv::Mat turned;
    cv::rotate(l.image(cv::Rect(col0 - kH / 2, row0 - kW / 2, kH, kW)), turned,
               cv::ROTATE_90_CLOCKWISE);
    EXPECT_EQ(mismatches(left, turned), 0) << m.name;
  }
}

}  // namespace
}  // namespace rall::core
