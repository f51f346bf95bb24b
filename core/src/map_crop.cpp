#include "rall/core/map_crop.hpp"

#include <cmath>
#include <cstring>

#include "rall/core/map_crop_reference.hpp"

namespace rall::core {

namespace {

// Where crop pixel (r, k) samples the map: the arithmetic of map_crop_reference.cpp with the
// convention's offsets computed once, so the coordinates, and the bytes, are the same.
class SamplePoints {
 public:
  SamplePoints(const MapInfo& info, const Pose2& pose, int height_px, int width_px, double res)
      : t_(world_to_pixel_transform(info)),
        pose_(pose),
        c_(std::cos(pose.theta)),
        s_(std::sin(pose.theta)),
        height_px_(height_px),
        width_px_(width_px),
        res_(res) {}
  // World point of pixel (r, k).
  void world(int r, int k, double* wx, double* wy) const {
    const double forward = (height_px_ / 2.0 - (r + 0.5)) * res_;
    const double left = (width_px_ / 2.0 - (k + 0.5)) * res_;
    *wx = pose_.x + c_ * forward - s_ * left;
    *wy = pose_.y + s_ * forward + c_ * left;
  }
  const WorldToPixel& to_pixel() const { return t_; }

 private:
  WorldToPixel t_;
  Pose2 pose_;
  double c_, s_;
  int height_px_, width_px_;
  double res_;
};

// kNearest reads exactly one cell per pixel, so the crop is a gather: what remap would return
// for integer coordinates, without the coordinate maps.
CropResult nearest_crop(const cv::Mat& map, const SamplePoints& points, int height_px, int width_px,
                        int out_type) {
  CropResult result;
  result.image = cv::Mat::zeros(height_px, width_px, map.type());
  const WorldToPixel& t = points.to_pixel();
  const std::size_t elem = map.elemSize();
  for (int r = 0; r < height_px; ++r) {
    uchar* out = result.image.ptr(r);
    for (int k = 0; k < width_px; ++k) {
      double wx, wy;
      points.world(r, k, &wx, &wy);
      const int col = cell_index(t.cell_col(wy)), row = cell_index(t.cell_row(wx));
      if (col < 0 || row < 0 || col >= map.cols || row >= map.rows) {
        ++result.outside_px;
        continue;
      }
      std::memcpy(out + k * elem, map.ptr(row) + col * elem, elem);
    }
  }
  // Converting the gathered pixels equals gathering converted ones (elementwise, 0 stays 0).
  if (out_type != map.type()) result.image.convertTo(result.image, out_type);
  return result;
}

}  // namespace

CropResult crop_map(const cv::Mat& map, const MapInfo& info, const Pose2& pose, int height_px,
                    int width_px, double res_m_per_px, Sampling sampling, CropType type) {
  if (sampling == Sampling::kBilinear)
    return crop_map_reference(map, info, pose, height_px, width_px, res_m_per_px, sampling, type);
  check_crop_inputs(map, info, pose, height_px, width_px, res_m_per_px);
  const int out_type = type == CropType::kFloat32 ? CV_32FC1 : map.type();
  return nearest_crop(map, SamplePoints(info, pose, height_px, width_px, res_m_per_px), height_px,
                      width_px, out_type);
}

}  // namespace rall::core
