#include "rall/datasets/sweep_instant.hpp"

#include <stdexcept>

namespace rall::datasets {

const NamedChoices<SweepStamp>& sweep_stamps() {
  static const NamedChoices<SweepStamp> choices = {{"mid-sweep", SweepStamp::kMidSweep},
                                                   {"first-azimuth", SweepStamp::kFirstAzimuth},
                                                   {"last-azimuth", SweepStamp::kLastAzimuth}};
  return choices;
}

SweepStamp parse_sweep_stamp(const std::string& name) {
  if (const SweepStamp* stamp = base::value_in(sweep_stamps(), name)) return *stamp;
  throw std::invalid_argument("unknown sweep stamp '" + name +
                              "' (expected mid-sweep, first-azimuth or last-azimuth)");
}

const std::string& sweep_stamp_name(SweepStamp stamp) {
  return name_in(sweep_stamps(), stamp);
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
