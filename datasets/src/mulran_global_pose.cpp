#include "rall/datasets/mulran_global_pose.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <string>

#include "rall/base/input_error.hpp"

namespace rall::datasets {
namespace {

constexpr int kFields = 13;

// Parses the comma-separated numbers of `line` into stamp and values; false on any mismatch.
bool parse_line(const std::string& line, int64_t& stamp, double (&values)[kFields - 1]) {
  const char* at = line.data();
  const char* end = line.data() + line.size();
  for (int k = 0; k < kFields; ++k) {
    while (at < end && *at == ' ') ++at;
    const auto result =
        k == 0 ? std::from_chars(at, end, stamp) : std::from_chars(at, end, values[k - 1]);
    if (result.ec != std::errc()) return false;
    at = result.ptr;
    while (at < end && *at == ' ') ++at;
    if (k + 1 < kFields) {
      if (at == end || *at != ',') return false;
      ++at;
    }
  }
  while (at < end && (*at == ' ' || *at == ',' || *at == '\r')) ++at;
  return at == end;
}

}  // namespace

MulRanGlobalPoses read_mulran_global_pose(const std::filesystem::path& csv,
                                          const std::optional<Eigen::Vector2d>& origin_utm) {
  std::ifstream in(csv);
  if (!in) base::throw_input_error(csv.string(), 0, "cannot open (expected global_pose.csv)");
  MulRanGlobalPoses out;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    int64_t stamp = 0;
    double v[kFields - 1];
    if (!parse_line(line, stamp, v)) {
      base::throw_input_error(csv.string(), number,
                              "expected 13 comma-separated numbers (timestamp_ns, then the 3x4 "
                              "pose row by row: r11 r12 r13 x r21 r22 r23 y r31 r32 r33 z)");
    }
    if (!out.stamps_ns.empty() && stamp < out.stamps_ns.back()) {
      base::throw_input_error(
          csv.string(), number,
          "timestamp " + std::to_string(stamp) + " ns is earlier than the previous line's");
    }
    if (out.stamps_ns.empty()) out.origin_utm = origin_utm.value_or(Eigen::Vector2d(v[3], v[7]));
    out.stamps_ns.push_back(stamp);
    out.poses.push_back(
        {v[3] - out.origin_utm.x(), v[7] - out.origin_utm.y(), std::atan2(v[4], v[0])});
  }
  if (out.poses.empty()) base::throw_input_error(csv.string(), 0, "no poses");
  return out;
}

}  // namespace rall::datasets
