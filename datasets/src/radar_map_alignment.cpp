#include "rall/datasets/radar_map_alignment.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "rall/core/map_crop.hpp"
#include "rall/datasets/polar_to_cartesian.hpp"

namespace rall::datasets {

namespace {
constexpr double kBlurPx = 2.0;  // so a metre of misalignment still correlates
}

double zncc(const cv::Mat& a, const cv::Mat& b) {
  cv::Scalar mean_a, std_a, mean_b, std_b;
  cv::meanStdDev(a, mean_a, std_a);
  cv::meanStdDev(b, mean_b, std_b);
  if (std_a[0] <= 0.0 || std_b[0] <= 0.0) return 0.0;
  const cv::Mat za = (a - mean_a[0]) / std_a[0];
  const cv::Mat zb = (b - mean_b[0]) / std_b[0];
  return cv::mean(za.mul(zb))[0];
}

cv::Mat alignment_scan_image(const core::PolarScan& scan, const AlignmentSearch& search) {
  CartesianGrid grid;
  grid.size_px = search.image_px;
  grid.res_m = search.res_m;
  cv::Mat image, kept, blurred;
  polar_to_cartesian(scan, grid).convertTo(image, CV_32F);
  cv::threshold(image, kept, search.floor_level, 255, cv::THRESH_TOZERO);
  cv::GaussianBlur(kept, blurred, cv::Size(0, 0), kBlurPx);
  return blurred;
}

cv::Mat alignment_map_image(const cv::Mat& map, const core::MapInfo& info, const core::Pose2& pose,
                            const AlignmentSearch& search) {
  const auto crop = core::crop_map(map, info, pose, search.image_px, search.image_px, search.res_m,
                                   core::Sampling::kBilinear, core::CropType::kFloat32);
  cv::Mat blurred;
  cv::GaussianBlur(crop.image, blurred, cv::Size(0, 0), kBlurPx);
  return blurred;
}

AlignmentResult align_scan_to_map(const core::PolarScan& scan, const cv::Mat& map,
                                  const core::MapInfo& info, const core::Pose2& start,
                                  const AlignmentSearch& search) {
  const cv::Mat radar = alignment_scan_image(scan, search);
  AlignmentResult best;
  best.pose = start;
  best.zncc = best.zncc_start = zncc(radar, alignment_map_image(map, info, start, search));
  const int nxy = static_cast<int>(std::floor(search.range_m / search.step_m + 1e-9));
  const int nth = static_cast<int>(std::floor(search.range_deg / search.step_deg + 1e-9));
  for (int it = -nth; it <= nth; ++it)
    for (int ix = -nxy; ix <= nxy; ++ix)
      for (int iy = -nxy; iy <= nxy; ++iy) {
        const core::Pose2 offset{ix * search.step_m, iy * search.step_m,
                                 it * search.step_deg * M_PI / 180.0};
        const core::Pose2 pose = core::compose(start, offset);
        const double score = zncc(radar, alignment_map_image(map, info, pose, search));
        if (score > best.zncc) {
          best.zncc = score;
          best.pose = pose;
          best.offset = offset;
        }
      }
  return best;
}

std::vector<core::Pose2> move_chain(const std::vector<core::Pose2>& chain, const core::Pose2& d) {
  std::vector<core::Pose2> out;
  const core::Pose2 first = core::compose(chain.at(0), d);
  for (const core::Pose2& p : chain)
    out.push_back(core::compose(first, core::between(chain[0], p)));
  return out;
}

AlignmentResult align_chain_to_map(const std::vector<core::PolarScan>& scans, const cv::Mat& map,
                                   const core::MapInfo& info, const std::vector<core::Pose2>& chain,
                                   const AlignmentSearch& search) {
  if (scans.empty() || scans.size() != chain.size())
    throw std::invalid_argument("align_chain_to_map: one pose per scan, at least one");
  std::vector<cv::Mat> radar;
  for (const core::PolarScan& s : scans) radar.push_back(alignment_scan_image(s, search));
  auto score = [&](const core::Pose2& d) {
    const std::vector<core::Pose2> moved = move_chain(chain, d);
    double sum = 0.0;
    for (std::size_t i = 0; i < radar.size(); ++i)
      sum += zncc(radar[i], alignment_map_image(map, info, moved[i], search));
    return sum / static_cast<double>(radar.size());
  };
  AlignmentResult best;
  best.pose = chain[0];
  best.zncc = best.zncc_start = score({});
  auto grid = [&](const core::Pose2& centre, double range_m, double step_m, double range_deg,
                  double step_deg) {
    const int nxy = static_cast<int>(std::floor(range_m / step_m + 1e-9));
    const int nth = static_cast<int>(std::floor(range_deg / step_deg + 1e-9));
    AlignmentResult found = best;
    for (int it = -nth; it <= nth; ++it)
      for (int ix = -nxy; ix <= nxy; ++ix)
        for (int iy = -nxy; iy <= nxy; ++iy) {
          const core::Pose2 d{centre.x + ix * step_m, centre.y + iy * step_m,
                              centre.theta + it * step_deg * M_PI / 180.0};
          const double s = score(d);
          if (s > found.zncc) {
            found.zncc = s;
            found.offset = d;
          }
        }
    best = found;
  };
  grid({}, search.range_m, search.step_m, search.range_deg, search.step_deg);
  grid(best.offset, search.step_m, search.step_m / 4, search.step_deg, search.step_deg / 4);
  best.pose = core::compose(chain[0], best.offset);
  return best;
}

}  // namespace rall::datasets
