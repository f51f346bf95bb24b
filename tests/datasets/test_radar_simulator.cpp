// The radar simulator: geometry in the project's conventions, determinism per (seed, frame),
// each effect doing what its parameter says, and the texture statistics it is judged by.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "rall/base/input_error.hpp"
#include "rall/datasets/radar_texture_stats.hpp"
#include "rall/sim/radar_simulator.hpp"
#include "rall/sim/sim_params.hpp"
#include "sim_fixture.hpp"

namespace {

using namespace rall;
namespace fs = std::filesystem;

struct Rendered {
  test::SimFixture fixture;
  core::PolarScan scan;
};

sim::RadarSimParams quiet_params() {
  // No world edits, traffic, streaks or ghosts: only the map's structure and the noise floor.
  sim::RadarSimParams p = sim::without_world_changes({});
  p.interference_streak_prob = 0.0;
  p.ghost_db = -200.0;
  p.streak_db = -200.0;
  p.facet_sigma_db = 0.0;  // equally bright facets: the geometry alone decides
  return p;
}

// Mean intensity over the bins of one azimuth between two ranges.
double mean_level(const core::PolarScan& s, int azimuth, double r0, double r1) {
  const int j0 = static_cast<int>(r0 / s.range_res_m), j1 = static_cast<int>(r1 / s.range_res_m);
  double sum = 0;
  for (int j = j0; j < j1; ++j) sum += s.intensities.at<uint8_t>(azimuth, j);
  return sum / (j1 - j0);
}

int azimuth_row(const core::PolarScan& s, double azimuth_deg) {
  int best = 0;
  for (int a = 0; a < s.azimuth_count(); ++a)
    if (std::abs(s.azimuths_rad[a] - azimuth_deg * M_PI / 180) <
        std::abs(s.azimuths_rad[best] - azimuth_deg * M_PI / 180))
      best = a;
  return best;
}

TEST(RadarSimulator, WallsAppearAtTheirRangeOnTheClockwiseAzimuths) {
  const auto f = test::make_sim_fixture(fs::temp_directory_path() / "rall_sim_geometry");
  const auto params = quiet_params();
  const sim::SimWorld world(f.map, f.info, f.route, params, 3);
  const sim::RadarSimulator sim(world, core::cts350x(), params, 3);
  const core::PolarScan scan = sim.render(0, {0, 0, 0}, 0.0, 0);
  ASSERT_EQ(scan.azimuth_count(), 400);
  ASSERT_EQ(scan.bin_count(), 3768);
  // Walls 8 m to the left (azimuth 270 deg, clockwise from forward) and right (90 deg).
  const int left = azimuth_row(scan, 270), right = azimuth_row(scan, 90);
  for (int row : {left, right}) {
    EXPECT_GT(mean_level(scan, row, 7.6, 8.4), mean_level(scan, row, 3.0, 7.0) + 25) << row;
    EXPECT_GT(mean_level(scan, row, 7.6, 8.4), 40.0) << row;
  }
  // The box spans x 36..44, y 16..24: the ray 26.6 deg to the left (azimuth 333.4 deg) meets
  // its near face x = 36 at y = 18, 40.2 m away.
  const int box = azimuth_row(scan, 360 - 26.57);
  EXPECT_GT(mean_level(scan, box, 39.9, 40.6), mean_level(scan, box, 25.0, 35.0) + 15);
  // Forward along the street nothing is hit: the level stays at the noise floor.
  EXPECT_LT(mean_level(scan, azimuth_row(scan, 0), 20, 100), 15.0);
  // Encoder azimuths as the real sample: 13 + 14 i ticks of 5600.
  EXPECT_NEAR(scan.azimuths_rad[1] - scan.azimuths_rad[0], 2 * M_PI * 14 / 5600, 1e-12);
  EXPECT_NEAR(scan.azimuths_rad[0], 2 * M_PI * 13 / 5600, 1e-12);
}

TEST(RadarSimulator, FrameBytesDependOnlyOnSeedAndFrame) {
  const auto f = test::make_sim_fixture(fs::temp_directory_path() / "rall_sim_determinism");
  const sim::RadarSimParams params;  // all effects on
  const sim::SimWorld world(f.map, f.info, f.route, params, 11);
  const sim::RadarSimulator sim(world, core::cir204h(), params, 11);
  const auto a = sim.render(5, f.route[5], 1.25, 0);
  sim.render(2, f.route[2], 0.5, 0);  // another frame in between changes nothing
  const auto b = sim.render(5, f.route[5], 1.25, 0);
  EXPECT_EQ(cv::norm(a.intensities, b.intensities, cv::NORM_INF), 0.0);
  const sim::SimWorld world2(f.map, f.info, f.route, params, 11);
  const sim::RadarSimulator again(world2, core::cir204h(), params, 11);
  EXPECT_EQ(cv::norm(a.intensities, again.render(5, f.route[5], 1.25, 0).intensities, cv::NORM_INF),
            0.0);
  const sim::RadarSimulator other_seed(world2, core::cir204h(), params, 12);
  EXPECT_GT(
      cv::norm(a.intensities, other_seed.render(5, f.route[5], 1.25, 0).intensities, cv::NORM_L1),
      0.0);
  const auto other_frame = sim.render(6, f.route[5], 1.25, 0);
  EXPECT_GT(cv::norm(a.intensities, other_frame.intensities, cv::NORM_L1), 0.0);
}

TEST(RadarSimulator, EachEffectMovesWhatItShould) {
  const auto f = test::make_sim_fixture(fs::temp_directory_path() / "rall_sim_effects");
  const auto base = quiet_params();
  auto render = [&](const sim::RadarSimParams& p) {
    const sim::SimWorld world(f.map, f.info, f.route, p, 5);
    return sim::RadarSimulator(world, core::cts350x(), p, 5).render(0, {0, 0, 0}, 0, 0);
  };
  const auto quiet = render(base);
  const int left = azimuth_row(quiet, 270), fwd = azimuth_row(quiet, 0);
  // Noise floor: a higher floor raises empty space.
  auto noisy = base;
  noisy.noise_floor_db += 20;
  EXPECT_GT(mean_level(render(noisy), fwd, 20, 100), mean_level(quiet, fwd, 20, 100) + 10);
  // Saturation caps every level.
  auto capped = base;
  capped.saturation_level = 30;
  double mx = 0;
  cv::minMaxLoc(render(capped).intensities, nullptr, &mx);
  EXPECT_LE(mx, 30.0);
  // Penetration: with walls that pass everything, returns behind the left wall rise above
  // those behind an opaque wall.
  auto opaque = base, clear = base;
  opaque.structure_transmission = 0.0;
  clear.structure_transmission = 1.0;
  clear.ground_clutter_db = opaque.ground_clutter_db = -30;
  const auto through = render(clear), blocked = render(opaque);
  EXPECT_GT(mean_level(through, left, 12, 40), mean_level(blocked, left, 12, 40) + 5);
  // Multipath: a ghost of the left wall further out.
  auto ghost = base;
  ghost.ghost_db = -3;
  ghost.ghost_extra_range_min_m = ghost.ghost_extra_range_max_m = 10;
  EXPECT_GT(mean_level(render(ghost), left, 17.6, 18.4), mean_level(quiet, left, 17.6, 18.4) + 10);
  // Attenuation: a steeper fall-off darkens the wall.
  auto steep = base;
  steep.attenuation_exponent = 4;
  steep.attenuation_ref_m = 2;
  EXPECT_LT(mean_level(render(steep), left, 7.6, 8.4), mean_level(quiet, left, 7.6, 8.4) - 10);
}

TEST(RadarSimulator, WorldEditsAndTrafficChangeTheWorldNotTheMap) {
  const auto f = test::make_sim_fixture(fs::temp_directory_path() / "rall_sim_world", 40);
  sim::RadarSimParams p;
  p.removed_structures_per_km = p.added_structures_per_km = 100;
  p.vegetation_clumps_per_km = 100;
  p.traffic_per_km = 100;
  const sim::SimWorld world(f.map, f.info, f.route, p, 9);
  EXPECT_GT(world.edits().removed, 0);
  EXPECT_GT(world.edits().added, 0);
  EXPECT_GT(world.edits().vegetation_clumps, 0);
  EXPECT_GT(world.edits().moving_cars, 0);
  const cv::Mat differs = (world.materials() > 0) != (f.map > 0);
  EXPECT_GT(cv::countNonZero(differs), 100);
  // Edits keep off the road: the route's cells stay free.
  for (const auto& pose : f.route) {
    const Eigen::Vector2i c = core::world_to_cell(f.info, pose.x, pose.y);
    EXPECT_EQ(world.materials().at<uint8_t>(c.y(), c.x()), sim::kFree);
  }
  EXPECT_EQ(
      sim::SimWorld(f.map, f.info, f.route, sim::without_world_changes(p), 9).edits().moving_cars,
      0);
}

TEST(RadarSimulator, NaiveBaselineIsTheMapOnThePolarGrid) {
  const auto f = test::make_sim_fixture(fs::temp_directory_path() / "rall_sim_naive");
  const auto scan = sim::render_map_as_radar(f.map, f.info, core::cts350x(), {0, 0, 0});
  const int left = azimuth_row(scan, 270);
  const int wall_bin = static_cast<int>(7.9 / scan.range_res_m);  // the wall cell: y in (7.75, 8]
  EXPECT_EQ(scan.intensities.at<uint8_t>(left, wall_bin), 255);
  EXPECT_EQ(scan.intensities.at<uint8_t>(left, wall_bin / 2), 0);
}

TEST(SimParams, JsonRoundTripAndUnknownKeys) {
  sim::RadarSimParams p;
  p.gain_db = 71.5;
  p.subrays_per_azimuth = 3;
  const auto back = sim::sim_params_from_json(sim::to_json(p));
  EXPECT_EQ(sim::to_json(back), sim::to_json(p));
  EXPECT_THROW(sim::sim_params_from_json({{"gain_dB", 3}}), base::InputError);
  try {
    sim::sim_params_from_json({{"structure_transmission", 2.0}});
    FAIL();
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("structure_transmission"), std::string::npos);
  }
}

TEST(TextureStats, DistancesAndAutocorrelationsOnKnownImages) {
  std::array<double, 256> a{}, b{};
  a[0] = 1.0;
  b[255] = 1.0;
  EXPECT_NEAR(datasets::histogram_jsd_bits(a, a), 0.0, 1e-12);
  EXPECT_NEAR(datasets::histogram_jsd_bits(a, b), 1.0, 1e-12);
  // Constant along azimuth, alternating along range: azimuth autocorrelation 1, range lag 1
  // negative, the empty fraction one half.
  core::PolarScan s;
  s.range_res_m = 0.05;
  s.intensities = cv::Mat(40, 400, CV_8UC1);
  for (int r = 0; r < 40; ++r)
    for (int c = 0; c < 400; ++c) s.intensities.at<uint8_t>(r, c) = c % 2 ? 100 : 0;
  for (int r = 0; r < 40; ++r) s.azimuths_rad.push_back(2 * M_PI * r / 40);
  const auto st = datasets::compute_texture_stats({s}, {0.0, 0.0});
  EXPECT_NEAR(st.azimuth_autocorr[0], 1.0, 1e-9);
  EXPECT_LT(st.range_autocorr[0], -0.9);
  EXPECT_NEAR(st.empty_fraction, 0.5, 1e-9);
  const auto same = datasets::compare_texture(st, st);
  EXPECT_TRUE(same.all_ok());
}

}  // namespace

// The vectorised speckle kernel changes the bytes, not the radar: against the reference kernel,
// a frame's statistics move no more than between two seeds of one kernel.
TEST(RadarSimulator, SpeckleKernelsDrawOneDistribution) {
  const auto f = test::make_sim_fixture(fs::temp_directory_path() / "rall_sim_speckle_kernels");
  sim::RadarSimParams vectorised, reference;
  reference.speckle_kernel = sim::SpeckleKernel::kReference;
  const sim::SimWorld world(f.map, f.info, f.route, vectorised, 11);
  auto stats = [&](const sim::RadarSimParams& p, uint64_t seed) {
    const sim::RadarSimulator sim(world, core::cts350x(), p, seed);
    return datasets::compute_texture_stats({sim.render(5, f.route[5], 1.25, 0)}, {});
  };
  const auto fast = stats(vectorised, 11), slow = stats(reference, 11),
             slow2 = stats(reference, 12);
  const double across_seeds = datasets::histogram_jsd_bits(slow.histogram, slow2.histogram);
  EXPECT_GT(datasets::histogram_jsd_bits(fast.histogram, slow.histogram), 0.0);  // other bytes
  EXPECT_LT(datasets::histogram_jsd_bits(fast.histogram, slow.histogram), 3 * across_seeds + 1e-4);
  EXPECT_NEAR(fast.mean_intensity, slow.mean_intensity,
              3 * std::abs(slow.mean_intensity - slow2.mean_intensity) + 0.05);
  EXPECT_NEAR(fast.empty_fraction, slow.empty_fraction,
              3 * std::abs(slow.empty_fraction - slow2.empty_fraction) + 1e-3);
  EXPECT_NEAR(fast.range_autocorr[0], slow.range_autocorr[0], 0.01);
  EXPECT_NEAR(fast.azimuth_autocorr[0], slow.azimuth_autocorr[0], 0.01);
  std::printf("JSD fast/reference %.2e bits, reference seeds 11/12 %.2e; mean %.3f / %.3f / %.3f\n",
              datasets::histogram_jsd_bits(fast.histogram, slow.histogram), across_seeds,
              fast.mean_intensity, slow.mean_intensity, slow2.mean_intensity);
}

TEST(SimParams, SpeckleKernelByName) {
  sim::RadarSimParams p;
  EXPECT_EQ(sim::to_json(p).at("speckle_kernel"), "vectorised");
  p.speckle_kernel = sim::SpeckleKernel::kReference;
  EXPECT_EQ(sim::sim_params_from_json(sim::to_json(p)).speckle_kernel,
            sim::SpeckleKernel::kReference);
  EXPECT_THROW(sim::sim_params_from_json({{"speckle_kernel", "fast"}}), base::InputError);
  EXPECT_THROW(sim::sim_params_from_json({{"speckle_kernel", 1}}), base::InputError);
}
