#include "rall/datasets/lidar_map_builder.hpp"
#include "rall/core/png_write.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unordered_map>

#include "rall/base/input_error.hpp"
#include "rall/datasets/mulran_global_pose.hpp"
#include "rall/datasets/robotcar_odometry.hpp"

namespace rall::datasets {

void validate(const LidarMapParams& p) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("LidarMapParams: " + what);
  };
  require(std::isfinite(p.res_m) && p.res_m > 0.0, "res_m must be finite and > 0");
  require(std::isfinite(p.z_min_m) && std::isfinite(p.z_max_m) && p.z_min_m < p.z_max_m,
          "z_min_m must be below z_max_m (both finite)");
  require(std::isfinite(p.max_range_m) && p.min_range_m >= 0.0 && p.min_range_m < p.max_range_m,
          "need 0 <= min_range_m < max_range_m (finite)");
  require(p.min_hits >= 1, "min_hits must be >= 1");
  require(std::isfinite(p.margin_m) && p.margin_m >= 0.0, "margin_m must be finite and >= 0");
  require(p.max_side_px >= 1, "max_side_px must be >= 1");
}

// Hit counts in 128 x 128 tiles keyed by the world cell indices kx = floor(x / res) and
// ky = floor(-y / res), the two floors of world_to_cell: any convention_abcd chosen later maps
// them to (col, row) = (ky - a / res - 1, d / res - 1 - kx) exactly.
struct LidarMapAccumulator::Grid {
  static constexpr int64_t kSide = 128;
  using Tile = std::vector<uint16_t>;

  std::unordered_map<uint64_t, Tile> tiles;
  uint64_t last_key = 0;
  Tile* last = nullptr;
  int64_t kx_min = std::numeric_limits<int64_t>::max(),
          kx_max = std::numeric_limits<int64_t>::min();
  int64_t ky_min = kx_min, ky_max = kx_max;

  static int64_t floor_div(int64_t v) { return v >= 0 ? v / kSide : -((-v + kSide - 1) / kSide); }
  static uint64_t key(int64_t tx, int64_t ty) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(tx)) << 32) | static_cast<uint32_t>(ty);
  }
  static std::size_t offset(int64_t kx, int64_t ky) {
    return static_cast<std::size_t>((kx - floor_div(kx) * kSide) * kSide +
                                    (ky - floor_div(ky) * kSide));
  }

  void extend(int64_t kx, int64_t ky) {
    kx_min = std::min(kx_min, kx);
    kx_max = std::max(kx_max, kx);
    ky_min = std::min(ky_min, ky);
    ky_max = std::max(ky_max, ky);
  }
  bool empty() const { return kx_min > kx_max; }

  void count(int64_t kx, int64_t ky) {
    const uint64_t k = key(floor_div(kx), floor_div(ky));
    if (last == nullptr || k != last_key) {
      Tile& tile = tiles[k];
      if (tile.empty()) tile.assign(static_cast<std::size_t>(kSide * kSide), 0);
      last = &tile;
      last_key = k;
    }
    uint16_t& c = (*last)[offset(kx, ky)];
    if (c < std::numeric_limits<uint16_t>::max()) ++c;
    extend(kx, ky);
  }

  uint16_t at(int64_t kx, int64_t ky) const {
    const auto it = tiles.find(key(floor_div(kx), floor_div(ky)));
    return it == tiles.end() ? 0 : it->second[offset(kx, ky)];
  }
};

namespace {

// Far beyond any map; keeps the cell indices well inside the tile key's 32-bit range.
constexpr double kMaxAbsCoordinate = 1e9;

int64_t cell_index(double v, double res) {
  return static_cast<int64_t>(std::floor(v / res));
}

void check_world_point(double x, double y) {
  if (!(std::abs(x) < kMaxAbsCoordinate && std::abs(y) < kMaxAbsCoordinate)) {
    throw std::runtime_error("LidarMapAccumulator: world point (" + std::to_string(x) + ", " +
                             std::to_string(y) +
                             ") is far outside any map (pose in the wrong "
                             "unit or frame?)");
  }
}

}  // namespace

LidarMapAccumulator::LidarMapAccumulator(const LidarMapParams& params)
    : params_(params), grid_(std::make_unique<Grid>()) {
  validate(params_);
}

LidarMapAccumulator::~LidarMapAccumulator() = default;
LidarMapAccumulator::LidarMapAccumulator(LidarMapAccumulator&&) noexcept = default;
LidarMapAccumulator& LidarMapAccumulator::operator=(LidarMapAccumulator&&) noexcept = default;

const LidarMapParams& LidarMapAccumulator::params() const {
  return params_;
}

const LidarMapStats& LidarMapAccumulator::stats() const {
  return stats_;
}

std::size_t LidarMapAccumulator::add(const LidarCloud& cloud, const core::Pose2& world_from_base,
                                     const Eigen::Isometry3d& base_from_sensor) {
  return add(cloud, core::to_isometry3d(world_from_base), base_from_sensor);
}

std::size_t LidarMapAccumulator::add(const LidarCloud& cloud,
                                     const Eigen::Isometry3d& world_from_base,
                                     const Eigen::Isometry3d& base_from_sensor) {
  const Eigen::Vector3d base = world_from_base.translation();
  check_world_point(base.x(), base.y());
  grid_->extend(cell_index(base.x(), params_.res_m), cell_index(-base.y(), params_.res_m));

  const double res = params_.res_m;
  std::size_t kept = 0;
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const Eigen::Vector3d sensor_point = cloud.points.col(i).cast<double>();
    const double range = sensor_point.norm();
    if (range < params_.min_range_m || range > params_.max_range_m) {
      ++stats_.out_of_range;
      continue;
    }
    const Eigen::Vector3d base_point = base_from_sensor * sensor_point;
    if (base_point.z() < params_.z_min_m) {
      ++stats_.below_band;
      continue;
    }
    if (base_point.z() > params_.z_max_m) {
      ++stats_.above_band;
      continue;
    }
    const Eigen::Vector3d world = world_from_base * base_point;
    check_world_point(world.x(), world.y());
    grid_->count(cell_index(world.x(), res), cell_index(-world.y(), res));
    ++kept;
  }
  ++stats_.clouds;
  stats_.points += cloud.size();
  stats_.kept += kept;
  return kept;
}

std::size_t LidarMapAccumulator::hits(double world_x, double world_y) const {
  return grid_->at(cell_index(world_x, params_.res_m), cell_index(-world_y, params_.res_m));
}

LidarMap LidarMapAccumulator::finish(const std::filesystem::path& image) const {
  if (grid_->empty()) throw std::runtime_error("LidarMapAccumulator::finish: nothing was added");
  const double res = params_.res_m;
  const auto margin = static_cast<int64_t>(std::ceil(params_.margin_m / res - 1e-9));
  // col = ky - A - 1 is 0 at ky_min - margin; row = D - 1 - kx is 0 at kx_max + margin.
  const int64_t a_px = grid_->ky_min - margin - 1;
  const int64_t d_px = grid_->kx_max + margin + 1;
  const int64_t width = grid_->ky_max - grid_->ky_min + 2 * margin + 1;
  const int64_t height = grid_->kx_max - grid_->kx_min + 2 * margin + 1;
  if (width > params_.max_side_px || height > params_.max_side_px) {
    throw std::runtime_error("LidarMapAccumulator::finish: the map would be " +
                             std::to_string(width) + " x " + std::to_string(height) +
                             " px, over max_side_px " + std::to_string(params_.max_side_px) +
                             " (poses in the wrong unit or frame?)");
  }

  LidarMap map;
  map.info.image = image;
  map.info.res_m = res;
  map.info.convention_abcd = {
      static_cast<double>(a_px) * res, static_cast<double>(a_px + width) * res,
      static_cast<double>(d_px - height) * res, static_cast<double>(d_px) * res};
  map.info.width_px = static_cast<int>(width);
  map.info.height_px = static_cast<int>(height);
  map.image = cv::Mat::zeros(map.info.height_px, map.info.width_px, CV_8UC1);

  const auto min_hits =
      static_cast<uint16_t>(std::min<int>(params_.min_hits, std::numeric_limits<uint16_t>::max()));
  for (const auto& [key, tile] : grid_->tiles) {
    const auto tx = static_cast<int64_t>(static_cast<int32_t>(key >> 32));
    const auto ty = static_cast<int64_t>(static_cast<int32_t>(key & 0xffffffffu));
    for (int64_t u = 0; u < Grid::kSide; ++u) {
      for (int64_t v = 0; v < Grid::kSide; ++v) {
        if (tile[static_cast<std::size_t>(u * Grid::kSide + v)] < min_hits) continue;
        const int64_t kx = tx * Grid::kSide + u;
        const int64_t ky = ty * Grid::kSide + v;
        map.image.at<uint8_t>(static_cast<int>(d_px - 1 - kx), static_cast<int>(ky - a_px - 1)) =
            255;
        ++map.occupied_cells;
      }
    }
  }
  return map;
}

std::filesystem::path write_lidar_map(const std::filesystem::path& dir, const LidarMap& map) {
  std::filesystem::create_directories(dir);
  core::MapInfo info = map.info;
  info.image = dir / "map.png";
  core::write_png_atomically(info.image, map.image);
  const std::filesystem::path json = dir / "map.json";
  core::write_map_json(json, info);
  return json;
}

std::optional<double> estimate_ground_z(const LidarCloud& cloud,
                                        const Eigen::Isometry3d& base_from_sensor) {
  constexpr double kNear = 3.0, kFar = 20.0, kBin = 0.1, kLow = -10.0;
  constexpr int kBins = 200;
  constexpr std::size_t kMinPoints = 200;
  std::vector<double> heights;
  std::array<std::size_t, kBins> histogram{};
  for (Eigen::Index i = 0; i < cloud.points.cols(); ++i) {
    const Eigen::Vector3d p = base_from_sensor * cloud.points.col(i).cast<double>();
    const double horizontal = std::hypot(p.x(), p.y());
    const int bin = static_cast<int>(std::floor((p.z() - kLow) / kBin));
    if (horizontal < kNear || horizontal > kFar || bin < 0 || bin >= kBins) continue;
    heights.push_back(p.z());
    ++histogram[static_cast<std::size_t>(bin)];
  }
  if (heights.size() < kMinPoints) return std::nullopt;
  const auto densest = std::max_element(histogram.begin(), histogram.end()) - histogram.begin();
  const double centre = kLow + (static_cast<double>(densest) + 0.5) * kBin;
  std::vector<double> near;
  for (double z : heights)
    if (std::abs(z - centre) <= 0.2) near.push_back(z);
  std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(near.size() / 2),
                   near.end());
  return near[near.size() / 2];
}

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line,
                       const std::string& what) {
  base::throw_input_error(path.string(), line, what);
}

// The whitespace-separated fields of a line.
std::vector<std::string> fields_of(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t at = 0;
  while (true) {
    at = line.find_first_not_of(" \t\r", at);
    if (at == std::string::npos) break;
    const std::size_t end = line.find_first_of(" \t\r", at);
    fields.push_back(line.substr(at, end == std::string::npos ? std::string::npos : end - at));
    if (end == std::string::npos) break;
    at = end;
  }
  return fields;
}

template <typename T>
bool parse_whole(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

StampedPoses read_stamped_poses(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open (expected 'timestamp x y theta' per line)");
  StampedPoses out;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::vector<std::string> f = fields_of(line);
    if (f.empty() || f.front().front() == '#') continue;
    int64_t stamp = 0;
    core::Pose2 pose;
    if (f.size() != 4 || !parse_whole(f[0], stamp) || !parse_whole(f[1], pose.x) ||
        !parse_whole(f[2], pose.y) || !parse_whole(f[3], pose.theta) || !core::is_finite(pose)) {
      fail(path, number,
           "expected 'timestamp x y theta' (an integer timestamp in the sweeps' unit, then three "
           "finite numbers in m, m, rad), got '" +
               line + "'");
    }
    if (!out.stamps.empty() && stamp <= out.stamps.back()) {
      fail(path, number,
           "timestamp " + std::to_string(stamp) + " does not increase on the previous line's " +
               std::to_string(out.stamps.back()));
    }
    out.stamps.push_back(stamp);
    out.poses.push_back(pose);
  }
  if (out.poses.empty()) fail(path, 0, "no poses (expected 'timestamp x y theta' per line)");
  return out;
}

namespace {

StampedPoses robotcar_poses(const std::filesystem::path& path) {
  const std::vector<RobotCarOdometryRow> rows = read_robotcar_radar_odometry(path);
  std::vector<int64_t> stamps;
  for (const RobotCarOdometryRow& row : rows) {
    stamps.push_back(row.source_us);
    stamps.push_back(row.destination_us);
  }
  std::sort(stamps.begin(), stamps.end());
  stamps.erase(std::unique(stamps.begin(), stamps.end()), stamps.end());
  if (stamps.empty()) fail(path, 0, "no rows (expected RobotCar gt/radar_odometry.csv)");
  RobotCarTrajectory trajectory = integrate_robotcar_odometry(rows, stamps);
  return {std::move(trajectory.stamps_us), std::move(trajectory.poses)};
}

}  // namespace

StampedPoses read_map_poses(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path, 0, "cannot open (expected a pose file)");
  std::string first;  // the first line that is neither blank nor a '#' comment
  while (std::getline(in, first)) {
    const std::size_t at = first.find_first_not_of(" \t\r");
    if (at != std::string::npos && first[at] != '#') break;
  }
  in.close();
  if (first.find("source_radar_timestamp") != std::string::npos) return robotcar_poses(path);
  if (first.find(',') != std::string::npos) {
    MulRanGlobalPoses mulran = read_mulran_global_pose(path);
    return {std::move(mulran.stamps_ns), std::move(mulran.poses)};
  }
  return read_stamped_poses(path);
}

std::optional<core::Pose2> interpolate_pose(const StampedPoses& poses, int64_t stamp) {
  const std::vector<int64_t>& t = poses.stamps;
  if (t.empty() || stamp < t.front() || stamp > t.back()) return std::nullopt;
  const auto j = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), stamp) - t.begin());
  if (t[j] == stamp) return poses.poses[j];
  const core::Pose2& a = poses.poses[j - 1];
  const core::Pose2& b = poses.poses[j];
  const double alpha = static_cast<double>(stamp - t[j - 1]) / static_cast<double>(t[j] - t[j - 1]);
  return core::Pose2{a.x + alpha * (b.x - a.x), a.y + alpha * (b.y - a.y),
                     core::wrap_angle(a.theta + alpha * core::wrap_angle(b.theta - a.theta))};
}

}  // namespace rall::datasets
