#pragma once
// One instant per radar sweep. The datasets name a sweep by different instants: a RobotCar
// scan by its first azimuth's time, a MulRan ray file or polar image by its last, and the
// first two columns of RobotCar's radar_odometry.csv carry mid-sweep times. Every stamp the
// project emits or compares (SequenceFrame::stamp_ns, rall track's est.tum, rall odometry --tum,
// the GT stamps rall evaluate pairs by) is the sweep's middle: the centre of the revolution,
// first azimuth + period / 2. The azimuths are spread evenly over the revolution, so the last
// one comes (azimuths - 1) / azimuths of a period after the first.
#include <cstdint>
#include <string>

#include "rall/datasets/sequence_kinds.hpp"

namespace rall::datasets {

// Which instant of a sweep a stamp names.
enum class SweepStamp {
  kMidSweep,      // "mid-sweep": the instant the project uses (no shift)
  kFirstAzimuth,  // "first-azimuth": RobotCar scan file names, radar.timestamps
  kLastAzimuth,   // "last-azimuth": MulRan ray files and polar images
};

// Every value with its name (for the CLI), in declaration order.
const NamedChoices<SweepStamp>& sweep_stamps();
SweepStamp parse_sweep_stamp(const std::string& name);  // throws std::invalid_argument
const std::string& sweep_stamp_name(SweepStamp stamp);

struct SweepTiming {
  int64_t period_ns = 250'000'000;  // one revolution (both datasets' radars turn at 4 Hz)
  int azimuths = 400;               // rows per sweep
};

// What to add to a stamp naming `named` to reach mid-sweep, ns (0 for kMidSweep).
int64_t mid_sweep_offset_ns(SweepStamp named, const SweepTiming& timing = {});
// The mid-sweep instant of a sweep whose stamp names `named`, and back; exact inverses.
int64_t to_mid_sweep_ns(int64_t stamp_ns, SweepStamp named, const SweepTiming& timing = {});
int64_t from_mid_sweep_ns(int64_t mid_ns, SweepStamp named, const SweepTiming& timing = {});

}  // namespace rall::datasets
