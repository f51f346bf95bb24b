// The route's corridor (route_corridor.hpp): the simulator frees the occupied cells within
// route_clearance_m of the route's centre line and no others, counts them, and a sequence.json
// written before the key existed renders as it did (clearance 0).
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "rall/sim/route_corridor.hpp"
#include "rall/sim/sim_params.hpp"
#include "rall/sim/sim_world.hpp"
#include "sim_fixture.hpp"

namespace {

using namespace rall;
namespace fs = std::filesystem;

// The fixture's street with a 12 x 2 m strip of structure across the lane at x = 20..32,
// y = -1.5..0.5 (the route runs along y = 0), as the lidar map holds under an overpass.
test::SimFixture street_with_a_strip(const fs::path& dir) {
  test::SimFixture f = test::make_sim_fixture(dir, 30);
  for (double x = 20.0; x < 32.0; x += 0.125)
    for (double y = -1.5; y < 0.5; y += 0.125) {
      const Eigen::Vector2i c = core::world_to_cell(f.info, x, y);
      f.map.at<uint8_t>(c.y(), c.x()) = 255;
    }
  return f;
}

double distance_to_route(const test::SimFixture& f, int col, int row) {
  const Eigen::Vector2d p = core::cell_to_world(f.info, col, row);
  // The route is the segment y = 0, x in [0, 58].
  const double x = std::clamp(p.x(), 0.0, 2.0 * (f.route.size() - 1));
  return std::hypot(p.x() - x, p.y());
}

}  // namespace

TEST(RouteCorridor, FreesExactlyTheOccupiedCellsWithinTheClearanceAndCountsThem) {
  const auto f = street_with_a_strip(fs::temp_directory_path() / "rall_route_corridor");
  sim::RadarSimParams p = sim::without_world_changes({});
  p.route_clearance_m = 1.0;
  const sim::SimWorld world(f.map, f.info, f.route, p, 3);
  long expected = 0;
  for (int row = 0; row < f.map.rows; ++row)
    for (int col = 0; col < f.map.cols; ++col) {
      if (f.map.at<uint8_t>(row, col) == 0) continue;
      const bool inside = distance_to_route(f, col, row) <= 1.0;
      expected += inside;
      EXPECT_EQ(world.materials().at<uint8_t>(row, col) == sim::kFree, inside) << col << " " << row;
    }
  EXPECT_GT(expected, 250);  // 48 x 6 of the strip's 48 x 8 cells
  EXPECT_EQ(world.edits().route_cleared_cells, expected);
  // The walls at y = ±8 stay.
  const Eigen::Vector2i wall = core::world_to_cell(f.info, 10.0, 8.0);
  EXPECT_EQ(world.materials().at<uint8_t>(wall.y(), wall.x()), sim::kStructure);
  p.route_clearance_m = 0.0;
  EXPECT_EQ(sim::SimWorld(f.map, f.info, f.route, p, 3).edits().route_cleared_cells, 0);
}

TEST(RouteCorridor, TheProfileSaysHowCloseTheRouteDrivesToStructure) {
  const auto f = street_with_a_strip(fs::temp_directory_path() / "rall_route_profile");
  const sim::RouteClearanceProfile profile =
      sim::route_clearance_profile(f.map, f.info, f.route, 3.0);
  ASSERT_EQ(profile.pose_clearance_m.size(), f.route.size());
  EXPECT_LT(profile.pose_clearance_m[12], 0.2);        // x = 24, inside the strip
  EXPECT_DOUBLE_EQ(profile.pose_clearance_m[2], 3.0);  // x = 4: the walls are 8 m off
  for (double d : profile.cell_distance_m) EXPECT_LE(d, 3.0);
  EXPECT_TRUE(std::is_sorted(profile.cell_distance_m.begin(), profile.cell_distance_m.end()));
  EXPECT_THROW(sim::route_clearance_profile(f.map, f.info, {}, 3.0), std::invalid_argument);
}

TEST(RouteCorridor, ASequenceWrittenBeforeTheKeyRendersWithoutClearance) {
  sim::RadarSimParams p;
  EXPECT_GT(p.route_clearance_m, 0.0);
  EXPECT_LE(p.route_clearance_m, 2.0);
  nlohmann::json written = sim::to_json(p);
  EXPECT_EQ(written.at("route_clearance_m").get<double>(), p.route_clearance_m);
  EXPECT_EQ(sim::sim_params_as_written(written, "s").route_clearance_m, p.route_clearance_m);
  written.erase("route_clearance_m");
  EXPECT_EQ(sim::sim_params_as_written(written, "s").route_clearance_m, 0.0);
  EXPECT_EQ(sim::sim_params_from_json(written, "s").route_clearance_m, p.route_clearance_m);
  EXPECT_THROW(sim::sim_params_from_json({{"route_clearance_m", -1.0}}), std::exception);
}
