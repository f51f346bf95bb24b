#include "map_build.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>
#include <stdexcept>

#include "rall/datasets/lidar_cloud_io.hpp"
#include "rall/datasets/lidar_map_builder.hpp"

namespace rall::tools {

namespace {

using datasets::LidarFormat;

constexpr std::size_t kGroundSweeps = 20;
constexpr double kBandAboveGround[2] = {0.5, 3.5};

struct Sweep {
  const datasets::LidarCloudFile* file;
  core::Pose2 pose;
};

datasets::RobotCarVelodyne velodyne_side(const MapBuildArgs& args) {
  if (args.velodyne == "left") return datasets::RobotCarVelodyne::kLeft;
  if (args.velodyne == "right") return datasets::RobotCarVelodyne::kRight;
  if (args.velodyne != "auto") {
    throw std::invalid_argument("--velodyne must be left, right or auto, got '" + args.velodyne +
                                "'");
  }
  std::filesystem::path folder = std::filesystem::path(args.clouds).lexically_normal();
  if (folder.filename().empty()) folder = folder.parent_path();
  return folder.filename().string().find("right") != std::string::npos
             ? datasets::RobotCarVelodyne::kRight
             : datasets::RobotCarVelodyne::kLeft;
}

datasets::SensorExtrinsic extrinsic_for(const MapBuildArgs& args, LidarFormat format,
                                        std::string& described) {
  if (!args.extrinsic.empty()) {
    if (args.extrinsic.size() != 6) {
      throw std::invalid_argument("--extrinsic needs 6 numbers (x y z roll pitch yaw), got " +
                                  std::to_string(args.extrinsic.size()));
    }
    const auto& e = args.extrinsic;
    described = "given";
    return {e[0], e[1], e[2], e[3], e[4], e[5]};
  }
  if (format == LidarFormat::kMulRanOuster) {
    described = "MulRan base -> Ouster calibration";
    return datasets::mulran_ouster_extrinsic();
  }
  const datasets::RobotCarVelodyne side = velodyne_side(args);
  described = std::string("RobotCar SDK velodyne_") +
              (side == datasets::RobotCarVelodyne::kLeft ? "left" : "right") +
              " in the radar frame";
  return datasets::robotcar_velodyne_extrinsic(side);
}

// The median ground height over the first sweeps; throws when none shows enough ground.
double estimate_ground(const std::vector<Sweep>& sweeps, LidarFormat format,
                       const Eigen::Isometry3d& base_from_sensor) {
  std::vector<double> heights;
  for (std::size_t i = 0; i < sweeps.size() && i < kGroundSweeps; ++i) {
    const auto cloud = datasets::read_lidar_cloud(sweeps[i].file->path, format);
    if (const auto z = datasets::estimate_ground_z(cloud, base_from_sensor)) heights.push_back(*z);
  }
  if (heights.empty()) {
    throw std::invalid_argument(
        "cannot estimate the ground from the first sweeps (too few points 3..20 m away); pass "
        "--z-min and --z-max");
  }
  std::nth_element(heights.begin(),
                   heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 2),
                   heights.end());
  return heights[heights.size() / 2];
}

}  // namespace

int run_map_build(const MapBuildArgs& args) {
  const LidarFormat format = datasets::parse_lidar_format(args.format);
  if (args.every < 1) throw std::invalid_argument("--every must be >= 1");
  if (args.z_min.has_value() != args.z_max.has_value()) {
    throw std::invalid_argument("give both --z-min and --z-max, or neither (ground estimated)");
  }
  std::string extrinsic_source;
  const datasets::SensorExtrinsic extrinsic = extrinsic_for(args, format, extrinsic_source);
  const Eigen::Isometry3d base_from_sensor = datasets::to_isometry(extrinsic);

  datasets::LidarMapParams params;
  params.res_m = args.res;
  params.min_hits = args.min_hits;
  params.min_range_m = args.min_range;
  params.max_range_m = args.max_range;
  params.margin_m = args.margin;
  datasets::validate(params);  // before reading anything; the band is checked once it is known

  const std::vector<datasets::LidarCloudFile> files = datasets::list_lidar_clouds(args.clouds);
  const datasets::StampedPoses poses = datasets::read_map_poses(args.poses);
  std::vector<Sweep> sweeps;
  std::size_t outside = 0, in_span = 0;
  for (const datasets::LidarCloudFile& file : files) {
    const auto pose = datasets::interpolate_pose(poses, file.stamp);
    if (!pose) {
      ++outside;
      continue;
    }
    if (in_span++ % static_cast<std::size_t>(args.every) == 0) sweeps.push_back({&file, *pose});
  }
  std::cout << "rall map build: " << files.size() << " " << datasets::lidar_format_name(format)
            << " sweeps, " << poses.poses.size() << " poses; " << outside
            << " sweeps outside the pose span skipped, using " << sweeps.size() << " (every "
            << args.every << ")\n"
            << "  extrinsic (" << extrinsic_source << "): x " << extrinsic.x << " y " << extrinsic.y
            << " z " << extrinsic.z << " m, roll " << extrinsic.roll << " pitch " << extrinsic.pitch
            << " yaw " << extrinsic.yaw << " rad\n";
  if (sweeps.empty()) throw std::invalid_argument("no sweep lies inside the poses' time span");

  if (args.z_min) {
    params.z_min_m = *args.z_min;
    params.z_max_m = *args.z_max;
  } else {
    const double ground = estimate_ground(sweeps, format, base_from_sensor);
    params.z_min_m = ground + kBandAboveGround[0];
    params.z_max_m = ground + kBandAboveGround[1];
    std::cout << "  ground at z = " << ground << " m in the base frame (median of the first "
              << std::min(sweeps.size(), kGroundSweeps) << " sweeps)\n";
  }
  std::cout << "  height band [" << params.z_min_m << ", " << params.z_max_m << "] m, range ["
            << params.min_range_m << ", " << params.max_range_m << "] m, " << params.res_m
            << " m/px, occupied from " << params.min_hits << " points\n";

  datasets::LidarMapAccumulator accumulator(params);
  const auto start = std::chrono::steady_clock::now();
  const std::size_t report_every = (sweeps.size() + 9) / 10;  // ten lines at most
  std::size_t non_finite = 0;
  for (std::size_t i = 0; i < sweeps.size(); ++i) {
    const auto cloud = datasets::read_lidar_cloud(sweeps[i].file->path, format);
    non_finite += cloud.dropped_non_finite;
    accumulator.add(cloud, sweeps[i].pose, base_from_sensor);
    if ((i + 1) % report_every == 0 || i + 1 == sweeps.size()) {
      const double s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cout << "  " << i + 1 << " / " << sweeps.size() << " sweeps (" << static_cast<long>(s)
                << " s)" << std::endl;
    }
  }

  const datasets::LidarMap map = accumulator.finish();
  const std::filesystem::path json = datasets::write_lidar_map(args.out, map);
  const datasets::LidarMapStats& st = accumulator.stats();
  const auto& abcd = map.info.convention_abcd;
  std::cout << "  points: " << st.points << " read, " << st.kept << " kept, " << st.below_band
            << " below and " << st.above_band << " above the band, " << st.out_of_range
            << " out of range, " << non_finite << " non-finite skipped\n"
            << "  map " << map.info.width_px << " x " << map.info.height_px << " px, "
            << map.occupied_cells << " occupied, convention_abcd [" << abcd[0] << ", " << abcd[1]
            << ", " << abcd[2] << ", " << abcd[3] << "]: " << json.string() << "\n";
  return 0;
}

}  // namespace rall::tools
