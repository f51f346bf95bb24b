#pragma once
// A small synthetic map (a street between two walls and a box) with a straight route along the
// street, written as map.png + map.json, for simulator and sequence tests.
#include <filesystem>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "rall/core/map_info.hpp"
#include "rall/core/png_write.hpp"

namespace rall::test {

struct SimFixture {
  std::filesystem::path dir, map_json;
  cv::Mat map;
  core::MapInfo info;
  std::vector<core::Pose2> route;
};

// World x in [-60, 140], y in [-100, 100] at 0.25 m: walls at y = +8 and y = -8 running along
// x, a box centred at (40, 20); the route drives along +x at 2 m per frame from x = 0.
inline SimFixture make_sim_fixture(const std::filesystem::path& dir, int frames = 8) {
  SimFixture f;
  f.dir = dir;
  std::filesystem::create_directories(dir);
  f.info.res_m = 0.25;
  f.info.convention_abcd = {-100.0, 100.0, -60.0, 140.0};
  f.map = cv::Mat::zeros(800, 800, CV_8UC1);
  f.info.width_px = f.info.height_px = 800;
  auto cell = [&](double x, double y) {
    const Eigen::Vector2i c = core::world_to_cell(f.info, x, y);
    return cv::Point(c.x(), c.y());
  };
  cv::line(f.map, cell(-50, 8), cell(130, 8), 255, 1);
  cv::line(f.map, cell(-50, -8), cell(130, -8), 255, 1);
  cv::rectangle(f.map, cell(36, 24), cell(44, 16), 255, 1);
  f.info.image = dir / "map.png";
  core::write_png_atomically(f.info.image, f.map);
  f.map_json = dir / "map.json";
  core::write_map_json(f.map_json, f.info);
  for (int i = 0; i < frames; ++i) f.route.push_back({2.0 * i, 0.0, 0.0});
  return f;
}

}  // namespace rall::test
