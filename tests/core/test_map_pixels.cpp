#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "rall/core/map_info.hpp"

namespace rall::core {
namespace {

MapInfo oxford_info() {
  MapInfo info;
  info.image = "oxford_laser_map.png";
  info.res_m = 0.25;
  info.convention_abcd = {-800, 1200, -500, 1500};
  info.width_px = 8000;
  info.height_px = 8000;
  return info;
}

// The official formula, written out independently of the library.
Eigen::Vector2i official_cell(const MapInfo& m, double x, double y) {
  const double a = m.convention_abcd[0];
  const double d = m.convention_abcd[3];
  return {static_cast<int>(std::floor(-y / m.res_m) - a / m.res_m - 1),
          static_cast<int>(-std::floor(x / m.res_m) + d / m.res_m - 1)};
}

TEST(MapPixels, HandComputedCells) {
  const MapInfo info = oxford_info();
  // col = floor(-0.4) + 3200 - 1 = 3198, row = -floor(0.4) + 6000 - 1 = 5999.
  EXPECT_EQ(world_to_cell(info, 0.1, 0.1), Eigen::Vector2i(3198, 5999));
  // col = floor(0.4) + 3199 = 3199, row = -floor(-0.4) + 5999 = 6000.
  EXPECT_EQ(world_to_cell(info, -0.1, -0.1), Eigen::Vector2i(3199, 6000));
  const Eigen::Vector2d p = world_to_pixel(info, 0.1, 0.1);
  EXPECT_NEAR(p.x(), 3198.6, 1e-9);
  EXPECT_NEAR(p.y(), 5999.6, 1e-9);
}

TEST(MapPixels, AxesXUpYLeft) {
  const MapInfo info = oxford_info();
  const Eigen::Vector2d p0 = world_to_pixel(info, 10.0, 20.0);
  const Eigen::Vector2d px = world_to_pixel(info, 11.0, 20.0);
  const Eigen::Vector2d py = world_to_pixel(info, 10.0, 21.0);
  EXPECT_NEAR(px.y() - p0.y(), -4.0, 1e-9);  // +x: up, 4 px per metre
  EXPECT_NEAR(px.x() - p0.x(), 0.0, 1e-9);
  EXPECT_NEAR(py.x() - p0.x(), -4.0, 1e-9);  // +y: left
  EXPECT_NEAR(py.y() - p0.y(), 0.0, 1e-9);
}

TEST(MapPixels, CellAgreesWithOfficialFormulaAndFloorOfContinuous) {
  std::mt19937 rng(3);
  const MapInfo maps[] = {
      oxford_info(),
      {"dcc.png", 0.25, {-200, 600, -200, 600}, 3275, 3200},
      {"kaist.png", 0.25, {-200, 800, -500, 500}, 4000, 4000},
      {"riverside.png", 0.25, {-1100, 1100, -400, 1800}, 8800, 8800},
      {"coarse.png", 0.5, {-10, 10, -7, 13}, 40, 40},
  };
  std::uniform_real_distribution<double> coord(-2500.0, 2500.0);
  for (const MapInfo& info : maps) {
    for (int i = 0; i < 20000; ++i) {
      const double x = coord(rng);
      const double y = coord(rng);
      const Eigen::Vector2i cell = world_to_cell(info, x, y);
      ASSERT_EQ(cell, official_cell(info, x, y)) << x << " " << y;
      const Eigen::Vector2d p = world_to_pixel(info, x, y);
      ASSERT_EQ(static_cast<int>(std::floor(p.x())), cell.x()) << x << " " << y;
      ASSERT_EQ(static_cast<int>(std::floor(p.y())), cell.y()) << x << " " << y;
    }
  }
}

TEST(MapPixels, ContinuousRoundTrip) {
  const MapInfo info = oxford_info();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(-1000.0, 1000.0);
  std::uniform_real_distribution<double> pix(-100.0, 8100.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = coord(rng);
    const double y = coord(rng);
    const Eigen::Vector2d p = world_to_pixel(info, x, y);
    const Eigen::Vector2d w = pixel_to_world(info, p.x(), p.y());
    ASSERT_NEAR(w.x(), x, 1e-9);
    ASSERT_NEAR(w.y(), y, 1e-9);
    const double col = pix(rng);
    const double row = pix(rng);
    const Eigen::Vector2d q = pixel_to_world(info, col, row);
    const Eigen::Vector2d back = world_to_pixel(info, q.x(), q.y());
    ASSERT_NEAR(back.x(), col, 1e-9);
    ASSERT_NEAR(back.y(), row, 1e-9);
  }
}

TEST(MapPixels, CellCentresMapBackToTheirCell) {
  const MapInfo info = oxford_info();
  for (int col : {0, 1, 3199, 3200, 7999}) {
    for (int row : {0, 5999, 6000, 7999}) {
      const Eigen::Vector2d w = cell_to_world(info, col, row);
      EXPECT_EQ(world_to_cell(info, w.x(), w.y()), Eigen::Vector2i(col, row));
      const Eigen::Vector2d p = world_to_pixel(info, w.x(), w.y());
      EXPECT_NEAR(p.x(), col + 0.5, 1e-9);
      EXPECT_NEAR(p.y(), row + 0.5, 1e-9);
    }
  }
}

TEST(MapPixels, CellInMap) {
  MapInfo info = oxford_info();
  EXPECT_TRUE(cell_in_map(info, {0, 0}));
  EXPECT_TRUE(cell_in_map(info, {7999, 7999}));
  EXPECT_FALSE(cell_in_map(info, {-1, 0}));
  EXPECT_FALSE(cell_in_map(info, {0, 8000}));
  info.width_px = 0;
  EXPECT_THROW(cell_in_map(info, {0, 0}), std::logic_error);
}

TEST(MapPixels, RejectsOffsetsThatAreNotWholePixels) {
  MapInfo info = oxford_info();
  info.convention_abcd[0] = -800.1;
  EXPECT_THROW(world_to_cell(info, 0, 0), std::invalid_argument);
  info = oxford_info();
  info.res_m = 0.0;
  EXPECT_THROW(world_to_pixel(info, 0, 0), std::invalid_argument);
}

TEST(MapPixels, FarPointsClampInsteadOfOverflowing) {
  const MapInfo info = oxford_info();
  const Eigen::Vector2i cell = world_to_cell(info, 1e300, -1e300);
  EXPECT_FALSE(cell_in_map(info, cell));
}

}  // namespace
}  // namespace rall::core
