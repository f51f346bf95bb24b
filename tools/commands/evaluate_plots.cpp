#include "evaluate_plots.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "rall/base/atomic_write.hpp"
#include "rall/core/map_info.hpp"
#include "rall/metrics/ate.hpp"
#include "rall/metrics/trajectory_io.hpp"
#include "rall/tools/line_plot.hpp"
#include "rall/tools/map_overlay.hpp"
#include "rall/tools/picture_file.hpp"

namespace rall::tools {
namespace {

namespace fs = std::filesystem;

std::vector<core::Pose2> planar(const metrics::Trajectory& t, std::size_t n) {
  std::vector<core::Pose2> poses;
  for (std::size_t i = 0; i < n; ++i)
    poses.push_back(
        {t.poses[i].translation().x(), t.poses[i].translation().y(), metrics::yaw_of(t.poses[i])});
  return poses;
}

// A black map in the official convention covering every pose plus a margin, for plots
// without --map (about 1000 px on the long side).
cv::Mat blank_map(const std::vector<core::Pose2>& a, const std::vector<core::Pose2>& b,
                  core::MapInfo& info) {
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
  for (const auto* poses : {&a, &b})
    for (const core::Pose2& p : *poses) {
      x_lo = std::min(x_lo, p.x), x_hi = std::max(x_hi, p.x);
      y_lo = std::min(y_lo, p.y), y_hi = std::max(y_hi, p.y);
    }
  const double margin = 0.1 * std::max({x_hi - x_lo, y_hi - y_lo, 10.0});
  const double span = std::max(x_hi - x_lo, y_hi - y_lo) + 2 * margin;
  info.res_m = std::max(0.01, std::ceil(span / 1000.0 * 100.0) / 100.0);
  const auto snap = [&](double v) { return std::floor(v / info.res_m) * info.res_m; };
  const double a_m = snap(-y_hi - margin), d_m = snap(x_hi + margin) + info.res_m;
  info.convention_abcd = {a_m, snap(-y_lo + margin) + info.res_m, snap(x_lo - margin), d_m};
  info.width_px = static_cast<int>(std::lround((info.convention_abcd[1] - a_m) / info.res_m)) + 2;
  info.height_px = static_cast<int>(std::lround((d_m - info.convention_abcd[2]) / info.res_m)) + 2;
  return cv::Mat::zeros(info.height_px, info.width_px, CV_8UC1);
}

void write_csv(const fs::path& path, const std::string& header,
               const std::vector<std::vector<double>>& columns) {
  std::ostringstream s;
  s.precision(10);
  s << header << "\n";
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) s << (c ? "," : "") << columns[c][r];
    s << "\n";
  }
  base::write_text_atomically(path, s.str());
}

}  // namespace

std::vector<fs::path> write_evaluation_plots(const fs::path& dir, const metrics::Trajectory& gt,
                                             const metrics::Trajectory& est,
                                             metrics::Alignment align, const nlohmann::json& report,
                                             const std::string& map_json) {
  fs::create_directories(dir);
  const std::size_t n = metrics::common_length(gt, est);
  metrics::Trajectory est_n, gt_n;
  est_n.poses.assign(est.poses.begin(), est.poses.begin() + static_cast<std::ptrdiff_t>(n));
  gt_n.poses.assign(gt.poses.begin(), gt.poses.begin() + static_cast<std::ptrdiff_t>(n));
  const metrics::Trajectory aligned =
      align == metrics::Alignment::kNone
          ? est_n
          : metrics::apply_alignment(est_n, metrics::fit_alignment(gt_n, est_n, align));
  const metrics::AteErrors errors = metrics::ate_errors(gt_n, aligned, metrics::Alignment::kNone);
  const std::vector<core::Pose2> gt_poses = planar(gt_n, n), est_poses = planar(aligned, n);
  std::vector<fs::path> written;

  core::MapInfo info;
  cv::Mat map;
  if (!map_json.empty()) {
    info = core::read_map_json(map_json);
    map = core::load_map_image(info);
  } else {
    map = blank_map(gt_poses, est_poses, info);
  }
  MapTrack coloured{"estimate (colour: translation error)", est_poses, cv::Scalar(0, 0, 230)};
  coloured.colour_values = errors.trans_m;
  const double worst = errors.trans_m.empty()
                           ? 0.0
                           : *std::max_element(errors.trans_m.begin(), errors.trans_m.end());
  coloured.colour_max = std::max(worst, 1e-6);
  coloured.colour_label = "translation error [m]";
  const cv::Mat picture = draw_tracks_on_map(
      map, info, {{"ground truth", gt_poses, cv::Scalar(150, 150, 150)}, coloured},
      "trajectory error (ATE alignment: " + metrics::alignment_name(align) + ")");
  write_picture_png(dir / "trajectory_error.png", picture);
  std::vector<double> gx, gy, ex, ey;
  for (std::size_t i = 0; i < n; ++i) {
    gx.push_back(gt_poses[i].x), gy.push_back(gt_poses[i].y);
    ex.push_back(est_poses[i].x), ey.push_back(est_poses[i].y);
  }
  write_csv(dir / "trajectory_error.csv", "gt_x_m,gt_y_m,est_x_m,est_y_m,trans_error_m",
            {gx, gy, ex, ey, errors.trans_m});
  written.insert(written.end(), {dir / "trajectory_error.png", dir / "trajectory_error.csv"});

  const std::vector<double> distance = metrics::path_distances(gt_n);
  plot_lines(dir / "error_vs_distance.png",
             {{"translation error [m]", distance, errors.trans_m, {200, 80, 0}},
              {"rotation error [deg]", distance, errors.rot_deg, {0, 0, 220}}},
             {"absolute error along the distance travelled", "distance travelled [m]", "error",
              false, 1000, 450});
  write_csv(dir / "error_vs_distance.csv", "distance_m,trans_error_m,rot_error_deg",
            {distance, errors.trans_m, errors.rot_deg});
  written.insert(written.end(), {dir / "error_vs_distance.png", dir / "error_vs_distance.csv"});

  std::vector<double> lengths, trans_pct, rot_100m;
  for (const auto& [length, stats] : report.at("kitti").at("per_length").items()) {
    if (stats.value("segments", 0) == 0) continue;
    lengths.push_back(std::stod(length));
    trans_pct.push_back(stats.at("trans_pct").get<double>());
    rot_100m.push_back(stats.at("rot_deg_per_100m").get<double>());
  }
  if (!lengths.empty()) {
    std::vector<std::size_t> order(lengths.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return lengths[a] < lengths[b]; });
    std::vector<double> l, t, r;
    for (std::size_t i : order)
      l.push_back(lengths[i]), t.push_back(trans_pct[i]), r.push_back(rot_100m[i]);
    plot_lines(
        dir / "kitti_drift.png",
        {{"translation drift [%]", l, t, {200, 80, 0}},
         {"rotation drift [deg / 100 m]", l, r, {0, 0, 220}}},
        {"KITTI drift against segment length", "segment length [m]", "drift", false, 1000, 450});
    write_csv(dir / "kitti_drift.csv", "segment_length_m,trans_pct,rot_deg_per_100m", {l, t, r});
    written.insert(written.end(), {dir / "kitti_drift.png", dir / "kitti_drift.csv"});
  }
  return written;
}

}  // namespace rall::tools
