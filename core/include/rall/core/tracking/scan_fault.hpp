#pragma once
// Injected sensor faults, for users and tests (`rall track --fault KIND:A:B`): over frames
// [A, B) the radar reads as
//   blank: all-zero sweeps (a blinded sensor);
//   noise: each sweep's own bins shuffled, so its intensity distribution stays and its
//          structure goes (interference);
//   drop:  no sweep at all (a dropout): the odometry bridges the gap at constant velocity and
//          the next sweep is matched against the last keyframe; the filter only predicts.
#include <cstdint>
#include <string>
#include <vector>

#include "rall/core/radar/polar_scan.hpp"

namespace rall::core {

enum class FaultKind { kBlank, kNoise, kDrop };
const char* fault_kind_name(FaultKind kind);

struct ScanFault {
  FaultKind kind = FaultKind::kBlank;
  int first = 0, end = 0;  // frames [first, end)
};

// "KIND:A:B"; throws std::invalid_argument naming the spec and what was expected.
ScanFault parse_scan_fault(const std::string& spec);
std::string to_string(const ScanFault& fault);  // the spec again

// Throws std::invalid_argument when a fault does not lie within frames (first, end): the run's
// first frame is its starting point and cannot be faulted.
void check_faults(const std::vector<ScanFault>& faults, int first, int end);
// The fault on `frame` (the first listed, where several overlap), or nullptr.
const ScanFault* fault_at(const std::vector<ScanFault>& faults, int frame);

// blank and noise change the sweep in place (noise from the stream (seed, frame), so a frame
// reads the same in any run); drop leaves it alone, since its sweep is never read.
void apply_fault(FaultKind kind, PolarScan& sweep, uint64_t seed, int frame);

}  // namespace rall::core
