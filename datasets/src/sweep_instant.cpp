#include "rall/datasets/sweep_instant.hpp"

#include <stdexcept>

namespace rall::datasets {

SweepStamp parse_sweep_stamp(const std::string& name) {
  for (SweepStamp s : {SweepStamp::kMidSweep, SweepStamp::kFirstAzimuth, SweepStamp::kLastAzimuth})
    if (name == sweep_stamp_name(s)) return s;
  throw std::invalid_argument("unknown sweep stamp '" + name +
                              "' (expected mid-sweep, first-azimuth or last-azimuth)");
}

const char* sweep_stamp_name(SweepStamp stamp) {
  switch (stamp) {
    case SweepStamp::kMidSweep:
      return "mid-sweep";
    case SweepStamp::kFirstAzimuth:
      return "first-azimuth";
    case SweepStamp::kLastAzimuth:
      return "last-azimuth";
  }
  return "?";
}

int64_t mid_sweep_offset_ns(SweepStamp named, const SweepTiming& timing) {
  if (timing.period_ns <= 0 || timing.azimuths <= 0)
    throw std::invalid_argument("SweepTiming: period and azimuths must be positive");
  const int64_t half = timing.period_ns / 2;
  const int64_t first_to_last = (timing.azimuths - 1) * timing.period_ns / timing.azimuths;
  switch (named) {
    case SweepStamp::kMidSweep:
      return 0;
    case SweepStamp::kFirstAzimuth:
      return half;
    case SweepStamp::kLastAzimuth:
      return half - first_to_last;
  }
  return 0;
}

int64_t to_mid_sweep_ns(int64_t stamp_ns, SweepStamp named, const SweepTiming& timing) {
  return stamp_ns + mid_sweep_offset_ns(named, timing);
}

int64_t from_mid_sweep_ns(int64_t mid_ns, SweepStamp named, const SweepTiming& timing) {
  return mid_ns - mid_sweep_offset_ns(named, timing);
}

}  // namespace rall::datasets
