#include "rall/datasets/named_sequences.hpp"

#include <cctype>

namespace rall::datasets {

namespace {

// "Oxford-02" -> "oxford-sim-02", "KAIST-01" -> "kaist-sim-01".
std::string sim_name(const std::string& paper_name) {
  const auto dash = paper_name.find('-');
  std::string prefix = paper_name.substr(0, dash);
  for (char& c : prefix) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return prefix + "-sim" + paper_name.substr(dash);
}

}  // namespace

const std::vector<NamedSimSequence>& named_sim_sequences() {
  static const std::vector<NamedSimSequence> list = [] {
    std::vector<NamedSimSequence> out;
    uint64_t seed = 1001;
    for (const ReleaseSequence& r : release_sequences()) {
      const bool robotcar = r.group == "RobotCar";
      out.push_back({sim_name(r.name), r, robotcar ? "cts350x" : "cir204h",
                     robotcar ? SequenceLayout::kRobotCar : SequenceLayout::kMulRan, seed++});
    }
    return out;
  }();
  return list;
}

std::optional<NamedSimSequence> find_named_sim_sequence(const std::string& name) {
  for (const NamedSimSequence& s : named_sim_sequences())
    if (s.name == name) return s;
  return std::nullopt;
}

std::string named_sim_sequence_list() {
  std::string list;
  for (const NamedSimSequence& s : named_sim_sequences())
    list += (list.empty() ? "" : ", ") + s.name;
  return list;
}

}  // namespace rall::datasets
