// The radar odometry's state for checkpoints: restored into a new odometry after any sweep of
// the real RobotCar sample (the first included, whose de-skewing waits for the second sweep),
// it continues with the steps of the odometry that was never stopped, bit for bit.
#include <gtest/gtest.h>

#include <vector>

#include "rall/core/odometry/radar_odometry.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "shared_data.hpp"

using namespace rall;

TEST(RadarOdometryState, RestoredAfterAnySweepItContinuesBitForBit) {
  RALL_REQUIRE_SHARED_DATA(radar, "robotcar-sample/radar");
  std::vector<core::PolarScan> scans;
  for (const auto& f : datasets::list_robotcar_scans(radar))
    scans.push_back(datasets::read_robotcar_scan(f.path));
  ASSERT_EQ(scans.size(), 11u);
  core::RadarOdometry whole;
  std::vector<core::OdometryStep> steps;
  for (const core::PolarScan& s : scans) steps.push_back(whole.process(s));
  for (std::size_t k : {1u, 2u, 6u}) {
    core::RadarOdometry first;
    for (std::size_t i = 0; i < k; ++i) first.process(scans[i]);
    const auto bytes = nlohmann::json::to_cbor(first.state());
    core::RadarOdometry resumed;
    resumed.restore(nlohmann::json::from_cbor(bytes));
    EXPECT_EQ(resumed.frames(), static_cast<int>(k));
    for (std::size_t i = k; i < scans.size(); ++i) {
      const core::OdometryStep s = resumed.process(scans[i]);
      EXPECT_EQ(s.step.x, steps[i].step.x) << "restored after " << k << ", sweep " << i;
      EXPECT_EQ(s.step.y, steps[i].step.y) << "restored after " << k << ", sweep " << i;
      EXPECT_EQ(s.step.theta, steps[i].step.theta) << "restored after " << k << ", sweep " << i;
      EXPECT_EQ(s.covariance, steps[i].covariance) << "restored after " << k << ", sweep " << i;
      EXPECT_EQ(s.keyframe, steps[i].keyframe) << "restored after " << k << ", sweep " << i;
    }
  }
  core::RadarOdometry broken;
  nlohmann::json state = whole.state();
  state["keyframes"][0]["points"].push_back(1.0);  // an x without its y
  EXPECT_THROW(broken.restore(state), std::invalid_argument);
  state.erase("velocity");
  EXPECT_THROW(broken.restore(state), std::invalid_argument);
}
