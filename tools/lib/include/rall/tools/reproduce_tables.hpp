#pragma once
// `rall reproduce tables`: every table of the paper from whatever runs of a plan have finished,
// as DIR/<table>.json, .md and .tex, overview plots, and the list of runs still missing. Never
// fails because runs are absent.
#include <filesystem>
#include <string>
#include <vector>

namespace rall::tools {

struct ReproduceTablesSummary {
  int planned = 0, finished = 0;
  std::vector<std::string> missing;  // "job id: why"
  std::vector<std::string> tables;   // files written
};

// A run counts as finished when its report exists and was made by the planned command; an
// input that exists here and changed makes it stale (missing); inputs absent here (a copy of
// the reports without the sequences) are not checked.
ReproduceTablesSummary reproduce_tables(const std::filesystem::path& runs,
                                        const std::filesystem::path& out,
                                        const std::filesystem::path& paper_values, bool plots);

}  // namespace rall::tools
