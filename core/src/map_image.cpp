#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "rall/core/map_info.hpp"

namespace rall::core {

cv::Mat load_map_image(MapInfo& info) {
  const std::string file = info.image.string();
  cv::Mat image = cv::imread(file, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw std::runtime_error("map image " + file + ": missing or unreadable");
  if (image.type() != CV_8UC1) {
    throw std::runtime_error("map image " + file + ": expected 8-bit single channel, got " +
                             cv::typeToString(image.type()));
  }
  if ((info.width_px != 0 || info.height_px != 0) &&
      (info.width_px != image.cols || info.height_px != image.rows)) {
    throw std::runtime_error("map image " + file + ": is " + std::to_string(image.cols) + "x" +
                             std::to_string(image.rows) + " but MapInfo says " +
                             std::to_string(info.width_px) + "x" + std::to_string(info.height_px));
  }
  info.width_px = image.cols;
  info.height_px = image.rows;
  return image;
}

}  // namespace rall::core
