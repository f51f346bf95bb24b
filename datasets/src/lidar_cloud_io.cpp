#include "rall/datasets/lidar_cloud_io.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"

namespace rall::datasets {
namespace {

constexpr std::size_t kPointBytes = 16;  // x, y, z, intensity as float32

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  base::throw_input_error(path.string(), 0, what);
}

std::string layout_text(LidarFormat format) {
  return format == LidarFormat::kRobotCarVelodyne
             ? "RobotCar Velodyne .bin: float32 planar, all x then all y, z, intensity"
             : "MulRan Ouster .bin: float32 x y z intensity per point";
}

std::vector<uint8_t> read_all(const std::filesystem::path& path, LidarFormat format) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    fail(path, "missing or not a regular file (expected " + layout_text(format) + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open the file (expected " + layout_text(format) + ")");
  std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
  if (bytes.empty()) fail(path, "empty file (expected " + layout_text(format) + ")");
  if (bytes.size() % kPointBytes != 0) {
    fail(path, "size " + std::to_string(bytes.size()) +
                   " bytes is not a multiple of 16 (4 float32 per point; expected " +
                   layout_text(format) + ")");
  }
  return bytes;
}

float read_le_float(const uint8_t* p) {
  const uint32_t bits =
      uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

void append_le_float(std::string& out, float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((bits >> (8 * k)) & 0xff));
}

// Byte offset of value k (0..3 = x, y, z, intensity) of point i among n points.
std::size_t value_offset(LidarFormat format, std::size_t n, std::size_t i, std::size_t k) {
  return 4 * (format == LidarFormat::kRobotCarVelodyne ? k * n + i : i * 4 + k);
}

LidarCloud decode(const std::filesystem::path& path, LidarFormat format) {
  const std::vector<uint8_t> bytes = read_all(path, format);
  const std::size_t n = bytes.size() / kPointBytes;
  LidarCloud cloud;
  cloud.points.resize(3, static_cast<Eigen::Index>(n));
  cloud.intensities.reserve(n);
  Eigen::Index kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    float v[4];
    bool finite = true;
    for (std::size_t k = 0; k < 4; ++k) {
      v[k] = read_le_float(bytes.data() + value_offset(format, n, i, k));
      finite = finite && std::isfinite(v[k]);
    }
    if (!finite) {
      ++cloud.dropped_non_finite;
      continue;
    }
    cloud.points.col(kept++) = Eigen::Vector3f(v[0], v[1], v[2]);
    cloud.intensities.push_back(v[3]);
  }
  if (kept == 0) {
    fail(path, "all " + std::to_string(n) + " points have a non-finite value (expected " +
                   layout_text(format) + ")");
  }
  cloud.points.conservativeResize(3, kept);
  return cloud;
}

bool parse_int64(const std::string& text, int64_t& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

LidarFormat parse_lidar_format(const std::string& name) {
  if (name == "robotcar-velodyne") return LidarFormat::kRobotCarVelodyne;
  if (name == "mulran-ouster") return LidarFormat::kMulRanOuster;
  throw std::invalid_argument("unknown lidar format '" + name +
                              "' (expected robotcar-velodyne or mulran-ouster)");
}

std::string lidar_format_name(LidarFormat format) {
  return format == LidarFormat::kRobotCarVelodyne ? "robotcar-velodyne" : "mulran-ouster";
}

LidarCloud read_robotcar_velodyne_bin(const std::filesystem::path& path) {
  return decode(path, LidarFormat::kRobotCarVelodyne);
}

LidarCloud read_mulran_ouster_bin(const std::filesystem::path& path) {
  return decode(path, LidarFormat::kMulRanOuster);
}

LidarCloud read_lidar_cloud(const std::filesystem::path& path, LidarFormat format) {
  return decode(path, format);
}

void write_lidar_cloud(const std::filesystem::path& path, const LidarCloud& cloud,
                       LidarFormat format) {
  const std::size_t n = cloud.size();
  if (cloud.intensities.size() != n) {
    throw std::invalid_argument("write_lidar_cloud: " + std::to_string(n) + " points but " +
                                std::to_string(cloud.intensities.size()) + " intensities");
  }
  std::string out;
  out.reserve(n * kPointBytes);
  auto value = [&](std::size_t i, std::size_t k) {
    const Eigen::Index col = static_cast<Eigen::Index>(i);
    return k < 3 ? cloud.points(static_cast<Eigen::Index>(k), col) : cloud.intensities[i];
  };
  if (format == LidarFormat::kRobotCarVelodyne) {
    for (std::size_t k = 0; k < 4; ++k)
      for (std::size_t i = 0; i < n; ++i) append_le_float(out, value(i, k));
  } else {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < 4; ++k) append_le_float(out, value(i, k));
  }
  base::write_text_atomically(path, out);
}

std::vector<LidarCloudFile> list_lidar_clouds(const std::filesystem::path& folder) {
  if (!std::filesystem::is_directory(folder)) {
    fail(folder, "not a folder (expected lidar sweeps named <timestamp>.bin)");
  }
  std::vector<LidarCloudFile> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".bin") continue;
    LidarCloudFile file;
    if (!parse_int64(entry.path().stem().string(), file.stamp)) {
      fail(entry.path(), "the file name is not an integer timestamp (expected <timestamp>.bin)");
    }
    file.path = entry.path();
    files.push_back(file);
  }
  if (files.empty()) fail(folder, "no lidar sweeps (expected <timestamp>.bin files)");
  std::sort(files.begin(), files.end(),
            [](const LidarCloudFile& a, const LidarCloudFile& b) { return a.stamp < b.stamp; });
  return files;
}

Eigen::Isometry3d to_isometry(const SensorExtrinsic& e) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = (Eigen::AngleAxisd(e.yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(e.pitch, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(e.roll, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = Eigen::Vector3d(e.x, e.y, e.z);
  return t;
}

SensorExtrinsic extrinsic_from_isometry(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d r = t.linear();
  SensorExtrinsic e;
  e.x = t.translation().x();
  e.y = t.translation().y();
  e.z = t.translation().z();
  e.roll = std::atan2(r(2, 1), r(2, 2));
  e.pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  e.yaw = std::atan2(r(1, 0), r(0, 0));
  return e;
}

SensorExtrinsic robotcar_velodyne_extrinsic(RobotCarVelodyne side) {
  const SensorExtrinsic& velodyne =
      side == RobotCarVelodyne::kLeft ? robotcar_sdk::kVelodyneLeft : robotcar_sdk::kVelodyneRight;
  Eigen::Isometry3d flip = Eigen::Isometry3d::Identity();
  flip.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return extrinsic_from_isometry(flip * to_isometry(robotcar_sdk::kRadar).inverse() *
                                 to_isometry(velodyne));
}

SensorExtrinsic mulran_ouster_extrinsic() {
  constexpr double kDeg = M_PI / 180.0;
  return {1.7042, -0.021, 1.8047, 0.0001 * kDeg, 0.0003 * kDeg, 179.6654 * kDeg};
}

SensorExtrinsic default_lidar_extrinsic(LidarFormat format, RobotCarVelodyne side) {
  return format == LidarFormat::kRobotCarVelodyne ? robotcar_velodyne_extrinsic(side)
                                                  : mulran_ouster_extrinsic();
}

}  // namespace rall::datasets
