#pragma once
// The exact state of core types as JSON, for checkpoints that resume bit for bit. Written as
// CBOR (nlohmann::json::to_cbor), doubles keep all 64 bits; the readers throw
// std::invalid_argument naming `what` when the shape is not the expected one.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "rall/core/pose2.hpp"

namespace rall::core {

nlohmann::json pose_state(const Pose2& p);  // [x, y, theta]
Pose2 pose_from_state(const nlohmann::json& j, const std::string& what);

nlohmann::json matrix_state(const Eigen::Matrix3d& m);  // 9 values, row-major
Eigen::Matrix3d matrix_from_state(const nlohmann::json& j, const std::string& what);

nlohmann::json points_state(const std::vector<Eigen::Vector2d>& points);  // x0, y0, x1, ...
std::vector<Eigen::Vector2d> points_from_state(const nlohmann::json& j, const std::string& what);

// Numbers of one type, kept as a flat array.
template <typename T>
std::vector<T> numbers_from_state(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array()) throw std::invalid_argument(what + ": expected an array of numbers");
  std::vector<T> out;
  out.reserve(j.size());
  for (const nlohmann::json& v : j) {
    if (!v.is_number()) throw std::invalid_argument(what + ": expected an array of numbers");
    out.push_back(v.get<T>());
  }
  return out;
}

}  // namespace rall::core
