// One instant per sweep: the offsets from each dataset's naming instant to the sweep's middle,
// checked against the real scans' own azimuth stamps.
#include <gtest/gtest.h>

#include <stdexcept>

#include "rall/datasets/mulran_radar.hpp"
#include "rall/datasets/robotcar_radar.hpp"
#include "rall/datasets/sweep_instant.hpp"
#include "shared_data.hpp"

namespace {

using namespace rall::datasets;

TEST(SweepInstant, OffsetsForTheDatasetsFourHertzRadars) {
  EXPECT_EQ(mid_sweep_offset_ns(SweepStamp::kMidSweep), 0);
  EXPECT_EQ(mid_sweep_offset_ns(SweepStamp::kFirstAzimuth), 125'000'000);
  // The last of 400 azimuths comes 399/400 of 250 ms after the first.
  EXPECT_EQ(mid_sweep_offset_ns(SweepStamp::kLastAzimuth), -124'375'000);
  SweepTiming timing;
  timing.azimuths = 4;
  EXPECT_EQ(mid_sweep_offset_ns(SweepStamp::kLastAzimuth, timing), 125'000'000 - 187'500'000);
  timing.period_ns = 0;
  EXPECT_THROW(mid_sweep_offset_ns(SweepStamp::kFirstAzimuth, timing), std::invalid_argument);
}

TEST(SweepInstant, ToAndFromMidSweepAreInverses) {
  for (SweepStamp s : {SweepStamp::kMidSweep, SweepStamp::kFirstAzimuth, SweepStamp::kLastAzimuth})
    for (int64_t t : {int64_t{0}, int64_t{1547131046353776000}, int64_t{-7}}) {
      EXPECT_EQ(from_mid_sweep_ns(to_mid_sweep_ns(t, s), s), t);
      EXPECT_EQ(parse_sweep_stamp(sweep_stamp_name(s)), s);
    }
  EXPECT_THROW(parse_sweep_stamp("middle"), std::invalid_argument);
}

// Each dataset's naming instant moved to mid-sweep lands within 3 ms of the middle of the
// scan's own first and last azimuth stamps.
TEST(SweepInstant, MidSweepOfTheRealScansIsTheMiddleOfTheirAzimuthStamps) {
  RALL_REQUIRE_SHARED_DATA(ray, "mulran-sample/ray/1564718976161407002.csv");
  RALL_REQUIRE_SHARED_DATA(robotcar, "robotcar-sample/radar/1547131046353776.png");
  const rall::core::PolarScan mulran = read_mulran_ray_csv(ray);
  const int64_t mulran_mid = to_mid_sweep_ns(mulran.stamp_ns, SweepStamp::kLastAzimuth);
  EXPECT_NEAR(static_cast<double>(mulran_mid - mulran.azimuth_stamps_ns.front()), 125e6, 1e6);
  const rall::core::PolarScan oxford = read_robotcar_scan(robotcar);
  const int64_t oxford_mid = to_mid_sweep_ns(oxford.stamp_ns, SweepStamp::kFirstAzimuth);
  const int64_t oxford_middle =
      (oxford.azimuth_stamps_ns.front() + oxford.azimuth_stamps_ns.back()) / 2;
  EXPECT_NEAR(static_cast<double>(oxford_mid - oxford_middle), 0.0, 3e6);
}

}  // namespace
