#include "rall/core/tracking/scan_fault.hpp"

#include <stdexcept>

#include "rall/base/named_choices.hpp"
#include "rall/base/random.hpp"

namespace rall::core {

namespace {

const base::NamedChoices<FaultKind> kFaultKinds = {
    {"blank", FaultKind::kBlank}, {"noise", FaultKind::kNoise}, {"drop", FaultKind::kDrop}};
constexpr uint64_t kNoiseStream = 41;

int parse_frame(const std::string& text, const std::string& spec) {
  std::size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::invalid_argument("--fault '" + spec + "': '" + text + "' is not a frame number");
  return v;
}

}  // namespace

const char* fault_kind_name(FaultKind kind) {
  return base::name_in(kFaultKinds, kind).c_str();
}

ScanFault parse_scan_fault(const std::string& spec) {
  const std::size_t a = spec.find(':');
  const std::size_t b = a == std::string::npos ? a : spec.find(':', a + 1);
  if (b == std::string::npos || spec.find(':', b + 1) != std::string::npos)
    throw std::invalid_argument("--fault '" + spec +
                                "': expected KIND:A:B (KIND blank, noise or drop; frames [A, B))");
  const FaultKind* kind = base::value_in(kFaultKinds, spec.substr(0, a));
  if (!kind)
    throw std::invalid_argument("--fault '" + spec + "': '" + spec.substr(0, a) +
                                "' is not one of blank|noise|drop");
  ScanFault f;
  f.kind = *kind;
  f.first = parse_frame(spec.substr(a + 1, b - a - 1), spec);
  f.end = parse_frame(spec.substr(b + 1), spec);
  if (f.end <= f.first)
    throw std::invalid_argument("--fault '" + spec + "': frames [A, B) must not be empty");
  return f;
}

std::string to_string(const ScanFault& f) {
  return std::string(fault_kind_name(f.kind)) + ":" + std::to_string(f.first) + ":" +
         std::to_string(f.end);
}

void check_faults(const std::vector<ScanFault>& faults, int first, int end) {
  for (const ScanFault& f : faults)
    if (f.first <= first || f.end > end)
      throw std::invalid_argument("--fault " + to_string(f) + ": frames must lie within (" +
                                  std::to_string(first) + ", " + std::to_string(end) +
                                  "): the run's frames, less its first, where the filter starts");
}

const ScanFault* fault_at(const std::vector<ScanFault>& faults, int frame) {
  for (const ScanFault& f : faults)
    if (frame >= f.first && frame < f.end) return &f;
  return nullptr;
}

void apply_fault(FaultKind kind, PolarScan& sweep, uint64_t seed, int frame) {
  if (kind == FaultKind::kDrop) return;
  cv::Mat& m = sweep.intensities;
  if (kind == FaultKind::kBlank) {
    m.setTo(0);
    return;
  }
  if (!m.isContinuous()) m = m.clone();
  // Fisher-Yates with the project's generator: the same bytes with any standard library.
  base::Random rng(base::stream_seed(seed, kNoiseStream, static_cast<uint64_t>(frame)));
  uint8_t* bins = m.ptr<uint8_t>();
  const std::size_t n = m.total() * m.elemSize();
  for (std::size_t i = n; i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng.next() % i);
    std::swap(bins[i - 1], bins[j]);
  }
}

}  // namespace rall::core
