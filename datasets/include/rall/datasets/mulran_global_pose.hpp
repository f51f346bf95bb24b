#pragma once
// MulRan ground truth, global_pose.csv: "timestamp_ns, r11, r12, r13, x, r21, r22, r23, y, r31,
// r32, r33, z" per line (the base frame in UTM, x forward / y left / z up). UTM coordinates are
// ~1e5..1e6 m, so the origin is subtracted in double precision before anything else.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "rall/core/pose2.hpp"

namespace rall::datasets {

struct MulRanGlobalPoses {
  Eigen::Vector2d origin_utm = Eigen::Vector2d::Zero();  // subtracted from every position
  std::vector<int64_t> stamps_ns;
  std::vector<core::Pose2> poses;  // planar: x, y relative to origin_utm, theta = atan2(r21, r11)
};

// origin_utm defaults to the first pose's position. Throws base::InputError naming the file
// and line on a line without 13 numeric fields or with decreasing timestamps, and on an empty
// file.
MulRanGlobalPoses read_mulran_global_pose(const std::filesystem::path& csv,
                                          const std::optional<Eigen::Vector2d>& origin_utm = {});

}  // namespace rall::datasets
