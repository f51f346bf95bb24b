#include "rall/metrics/trajectory_io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "number_table.hpp"
#include "rall/base/atomic_write.hpp"
#include "rall/base/input_error.hpp"

namespace rall::metrics {

using detail::NumberRow;
using detail::read_number_rows;
using detail::require_columns;

TrajectoryFormat parse_trajectory_format(const std::string& name) {
  if (name == "rall") return TrajectoryFormat::kRall;
  if (name == "rall-rel") return TrajectoryFormat::kRallRel;
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "tum") return TrajectoryFormat::kTum;
  throw std::invalid_argument("unknown trajectory format '" + name +
                              "' (expected rall, rall-rel, kitti or tum)");
}

std::string format_name(TrajectoryFormat format) {
  switch (format) {
    case TrajectoryFormat::kRall:
      return "rall";
    case TrajectoryFormat::kRallRel:
      return "rall-rel";
    case TrajectoryFormat::kKitti:
      return "kitti";
    case TrajectoryFormat::kTum:
      return "tum";
  }
  return "unknown";
}

TrajectoryFormat detect_trajectory_format(const std::filesystem::path& path) {
  const std::vector<NumberRow> rows = read_number_rows(path);
  const std::size_t columns = rows.front().values.size();
  if (columns == 12) return TrajectoryFormat::kKitti;
  if (columns == 8) return TrajectoryFormat::kTum;
  base::throw_input_error(
      path.string(), rows.front().line,
      std::to_string(columns) +
          " columns do not identify a format (12 = kitti, 8 = tum); pass --format "
          "rall (x y theta) or rall-rel (dx dy dtheta)");
}

namespace {

Pose3 kitti_pose(const NumberRow& row) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = row.values[static_cast<std::size_t>(r * 4 + c)];
  Pose3 pose;
  pose.matrix() = m;
  return pose;
}

Pose3 tum_pose(const std::filesystem::path& path, const NumberRow& row) {
  const auto& v = row.values;
  Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);  // file order qx qy qz qw
  const double norm = q.norm();
  if (norm < 1e-9) base::throw_input_error(path.string(), row.line, "quaternion has zero norm");
  q.normalize();
  Pose3 pose = Pose3::Identity();
  pose.linear() = q.toRotationMatrix();
  pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
  return pose;
}

}  // namespace

Trajectory read_trajectory(const std::filesystem::path& path, TrajectoryFormat format) {
  if (format == TrajectoryFormat::kRallRel) {
    throw std::invalid_argument(
        path.string() + ": rall-rel holds relative steps; read it with read_odometry_steps");
  }
  const std::vector<NumberRow> rows = read_number_rows(path);
  Trajectory trajectory;
  trajectory.poses.reserve(rows.size());
  for (const NumberRow& row : rows) {
    switch (format) {
      case TrajectoryFormat::kRall:
        require_columns(path, row, 3, "rall: x y theta");
        trajectory.poses.push_back(pose_from_xytheta(row.values[0], row.values[1], row.values[2]));
        break;
      case TrajectoryFormat::kKitti:
        require_columns(path, row, 12, "kitti: 3x4 row-major pose");
        trajectory.poses.push_back(kitti_pose(row));
        break;
      case TrajectoryFormat::kTum:
        require_columns(path, row, 8, "tum: t x y z qx qy qz qw");
        trajectory.poses.push_back(tum_pose(path, row));
        trajectory.stamps_s.push_back(row.values[0]);
        break;
      case TrajectoryFormat::kRallRel:
        break;
    }
  }
  return trajectory;
}

std::vector<OdometryStep> read_odometry_steps(const std::filesystem::path& path) {
  const std::vector<NumberRow> rows = read_number_rows(path);
  std::vector<OdometryStep> steps;
  steps.reserve(rows.size());
  for (const NumberRow& row : rows) {
    require_columns(path, row, 3, "rall-rel: dx dy dtheta");
    steps.push_back({row.values[0], row.values[1], row.values[2]});
  }
  return steps;
}

std::vector<Cov3> read_covariances(const std::filesystem::path& path) {
  const std::vector<NumberRow> rows = read_number_rows(path);
  std::vector<Cov3> covariances;
  covariances.reserve(rows.size());
  for (const NumberRow& row : rows) {
    require_columns(path, row, 9, "cov: row-major 3x3 over x, y, theta");
    Cov3 c;
    for (int i = 0; i < 9; ++i) c(i / 3, i % 3) = row.values[static_cast<std::size_t>(i)];
    if (!c.isApprox(c.transpose(), 1e-9)) {
      base::throw_input_error(path.string(), row.line, "covariance is not symmetric");
    }
    covariances.push_back(c);
  }
  return covariances;
}

Trajectory integrate_odometry(const Pose3& start, const std::vector<OdometryStep>& steps) {
  Trajectory trajectory;
  trajectory.poses.reserve(steps.size() + 1);
  double x = start.translation().x();
  double y = start.translation().y();
  double theta = yaw_of(start);
  trajectory.poses.push_back(start);
  for (const OdometryStep& s : steps) {
    x += std::cos(theta) * s.dx - std::sin(theta) * s.dy;
    y += std::sin(theta) * s.dx + std::cos(theta) * s.dy;
    theta += s.dtheta;
    trajectory.poses.push_back(pose_from_xytheta(x, y, theta));
  }
  return trajectory;
}

namespace {

void append_numbers(std::string& out, std::initializer_list<double> values) {
  char buffer[32];
  bool first = true;
  for (double v : values) {
    if (!first) out.push_back(' ');
    first = false;
    const int n = std::snprintf(buffer, sizeof buffer, "%.15g", v);
    out.append(buffer, static_cast<std::size_t>(n));
  }
  out.push_back('\n');
}

}  // namespace

void write_trajectory(const std::filesystem::path& path, const Trajectory& trajectory,
                      TrajectoryFormat format) {
  std::string out;
  out.reserve(trajectory.size() * 64);
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    const Pose3& p = trajectory.poses[i];
    const Eigen::Vector3d t = p.translation();
    switch (format) {
      case TrajectoryFormat::kRall:
        append_numbers(out, {t.x(), t.y(), yaw_of(p)});
        break;
      case TrajectoryFormat::kKitti: {
        const Eigen::Matrix4d m = p.matrix();
        append_numbers(out, {m(0, 0), m(0, 1), m(0, 2), m(0, 3), m(1, 0), m(1, 1), m(1, 2), m(1, 3),
                             m(2, 0), m(2, 1), m(2, 2), m(2, 3)});
        break;
      }
      case TrajectoryFormat::kTum: {
        const Eigen::Quaterniond q(p.linear());
        const double stamp =
            trajectory.stamps_s.empty() ? static_cast<double>(i) : trajectory.stamps_s[i];
        // Fixed to the nanosecond: 15 significant digits would keep only 10 us of an epoch stamp.
        char buffer[40];
        out.append(buffer,
                   static_cast<std::size_t>(std::snprintf(buffer, sizeof buffer, "%.9f ", stamp)));
        append_numbers(out, {t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w()});
        break;
      }
      case TrajectoryFormat::kRallRel: {
        if (i == 0) continue;
        const Pose3& prev = trajectory.poses[i - 1];
        const double th = yaw_of(prev);
        const Eigen::Vector3d d = t - prev.translation();
        append_numbers(out,
                       {std::cos(th) * d.x() + std::sin(th) * d.y(),
                        -std::sin(th) * d.x() + std::cos(th) * d.y(), wrap_angle(yaw_of(p) - th)});
        break;
      }
    }
  }
  base::write_text_atomically(path, out);
}

void write_covariances(const std::filesystem::path& path, const std::vector<Cov3>& covariances) {
  std::string out;
  out.reserve(covariances.size() * 120);
  for (const Cov3& c : covariances) {
    append_numbers(
        out, {c(0, 0), c(0, 1), c(0, 2), c(1, 0), c(1, 1), c(1, 2), c(2, 0), c(2, 1), c(2, 2)});
  }
  base::write_text_atomically(path, out);
}

const base::NamedChoices<StampUnit>& stamp_units() {
  static const base::NamedChoices<StampUnit> choices = {{"s", StampUnit::kSeconds},
                                                        {"ms", StampUnit::kMilliseconds},
                                                        {"us", StampUnit::kMicroseconds},
                                                        {"ns", StampUnit::kNanoseconds}};
  return choices;
}

double seconds_per(StampUnit unit) {
  switch (unit) {
    case StampUnit::kSeconds:
      return 1.0;
    case StampUnit::kMilliseconds:
      return 1e-3;
    case StampUnit::kMicroseconds:
      return 1e-6;
    case StampUnit::kNanoseconds:
      return 1e-9;
  }
  return 1.0;
}

std::vector<double> read_stamps_file(const std::filesystem::path& path, double seconds_per_unit) {
  std::ifstream in(path);
  if (!in) base::throw_input_error(path.string(), 0, "cannot open the stamps file");
  std::vector<double> stamps;
  std::string line;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double stamp = 0.0;
    if (!(fields >> stamp) || !std::isfinite(stamp))
      base::throw_input_error(path.string(), number, "expected a stamp as the first number");
    stamps.push_back(stamp * seconds_per_unit);
  }
  return stamps;
}

void attach_stamps(Trajectory& trajectory, const std::filesystem::path& path,
                   double seconds_per_unit) {
  std::vector<double> stamps = read_stamps_file(path, seconds_per_unit);
  if (stamps.size() != trajectory.size())
    base::throw_input_error(path.string(), 0,
                            std::to_string(stamps.size()) + " stamps for " +
                                std::to_string(trajectory.size()) + " poses");
  trajectory.stamps_s = std::move(stamps);
}

}  // namespace rall::metrics
