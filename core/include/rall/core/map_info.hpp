#pragma once
// A map image and its placement in the world, in the official RaLL pixel convention.
//
// For a world point (x, y) [m] the official cell is
//   col = floor(-y / res) - a / res - 1
//   row = -floor(x / res) + d / res - 1
// with [a, b, c, d] = convention_abcd, so world +x points up the image (row decreasing)
// and world +y points left (column decreasing). Only a and d enter the formula; both must
// be whole multiples of res_m. -y spans about [a, b] and x about [c, d].
//
// Continuous pixel coordinates: pixel (col, row) covers [col, col + 1) x [row, row + 1)
// and its centre is at (col + 0.5, row + 0.5). The map consistent with the formula is
//   col_f = -y / res - a / res - 1
//   row_f = d / res - x / res
// (the asymmetric -1 is the official formula's). floor(col_f) is exactly the official
// col; floor(row_f) is the official row except on the measure-zero lines where x / res is
// a whole number, where the official formula puts the point one row lower.
#include <array>
#include <cmath>
#include <filesystem>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace rall::core {

struct MapInfo {
  std::filesystem::path image;  // the PNG, usable as is (read_map_json resolves it)
  double res_m = 0.0;           // metres per pixel
  std::array<double, 4> convention_abcd{};
  int width_px = 0;  // 0 until the image is loaded or the size is given
  int height_px = 0;
};

// Continuous (col, row) of a world point; see the header comment.
Eigen::Vector2d world_to_pixel(const MapInfo& info, double x, double y);
// The exact inverse of world_to_pixel: world (x, y) of continuous (col, row).
Eigen::Vector2d pixel_to_world(const MapInfo& info, double col, double row);
// The official integer (col, row) of a world point; clamped to the int range.
Eigen::Vector2i world_to_cell(const MapInfo& info, double x, double y);
// World (x, y) of the centre of cell (col, row).
Eigen::Vector2d cell_to_world(const MapInfo& info, int col, int row);
// Whether the cell lies in the image; needs width_px and height_px.
bool cell_in_map(const MapInfo& info, const Eigen::Vector2i& cell);

// world_to_pixel and world_to_cell with the convention's offsets validated once, for loops over
// many points (map crops). They are the same arithmetic: both functions above call these.
struct WorldToPixel {
  double res_m = 0.0;  // metres per pixel
  double a_px = 0.0;   // convention a / res, a whole number
  double d_px = 0.0;   // convention d / res, a whole number
  double col(double y) const { return -y / res_m - a_px - 1.0; }
  double row(double x) const { return d_px - x / res_m; }
  double cell_col(double y) const { return std::floor(-y / res_m) - a_px - 1.0; }
  double cell_row(double x) const { return -std::floor(x / res_m) + d_px - 1.0; }
};
// Throws std::invalid_argument when res_m is not > 0 or a / res, d / res are not whole.
WorldToPixel world_to_pixel_transform(const MapInfo& info);
// A cell coordinate as an int, clamped to the int range; throws on NaN.
int cell_index(double v);

// Reads {"image": "x.png", "res_m": 0.25, "convention_abcd": [a, b, c, d]}; the image
// path is taken relative to the json's folder. Throws base::InputError naming the file
// and the offending key on any problem (unknown or missing key, wrong type, res_m <= 0,
// a or d not a whole number of pixels).
MapInfo read_map_json(const std::filesystem::path& path);
// Writes the same schema atomically (<path>.tmp, then rename); the image path is written
// relative to the json's folder.
void write_map_json(const std::filesystem::path& path, const MapInfo& info);

// Loads info.image as 8-bit single channel (0 free/unknown, 255 occupied in the official
// maps) and fills info.width_px / height_px. Throws std::runtime_error naming the file.
cv::Mat load_map_image(MapInfo& info);

}  // namespace rall::core
