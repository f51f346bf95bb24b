#include "rall/core/state_json.hpp"

#include <stdexcept>

namespace rall::core {

namespace {

std::vector<double> fixed_numbers(const nlohmann::json& j, std::size_t n, const std::string& what) {
  std::vector<double> v = numbers_from_state<double>(j, what);
  if (v.size() != n)
    throw std::invalid_argument(what + ": expected " + std::to_string(n) + " numbers, got " +
                                std::to_string(v.size()));
  return v;
}

}  // namespace

nlohmann::json pose_state(const Pose2& p) {
  return {p.x, p.y, p.theta};
}

Pose2 pose_from_state(const nlohmann::json& j, const std::string& what) {
  const std::vector<double> v = fixed_numbers(j, 3, what);
  return {v[0], v[1], v[2]};
}

nlohmann::json matrix_state(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) j.push_back(m(r, c));
  return j;
}

Eigen::Matrix3d matrix_from_state(const nlohmann::json& j, const std::string& what) {
  const std::vector<double> v = fixed_numbers(j, 9, what);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[3 * r + c];
  return m;
}

nlohmann::json points_state(const std::vector<Eigen::Vector2d>& points) {
  nlohmann::json j = nlohmann::json::array();
  for (const Eigen::Vector2d& p : points) {
    j.push_back(p.x());
    j.push_back(p.y());
  }
  return j;
}

std::vector<Eigen::Vector2d> points_from_state(const nlohmann::json& j, const std::string& what) {
  const std::vector<double> v = numbers_from_state<double>(j, what);
  if (v.size() % 2 != 0) throw std::invalid_argument(what + ": expected x, y pairs");
  std::vector<Eigen::Vector2d> out(v.size() / 2);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = {v[2 * i], v[2 * i + 1]};
  return out;
}

}  // namespace rall::core
