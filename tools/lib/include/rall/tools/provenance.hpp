#pragma once
// Where a report came from: tool version, source commit, the exact command, a SHA-256 of every
// input file, the time it was made, and whether its radar was real or simulated.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace rall::tools {

std::string sha256_file(const std::filesystem::path& path);  // lowercase hex; throws if unreadable
std::string version_line();   // "rall <version> (commit <commit>)", for --version
std::string git_commit();     // commit the binary was built from (with "-dirty"), or "unknown"
std::string utc_timestamp();  // ISO 8601, e.g. 2026-12-14T03:08:05Z
std::string command_line();   // as recorded by set_command_line

void set_command_line(int argc, char** argv);

// {"cpu": the model name from /proc/cpuinfo, "logical_cores": N}: where a timing was measured.
nlohmann::json machine_description();

// An input's name in a report: relative to the working directory (the form the command line
// gave it, "../shared/data/..." from the repository root), so no report names this machine's
// folders.
std::string provenance_path(const std::filesystem::path& path);

// radar_source: "real", "simulated" or "none" (no radar involved, e.g. trajectory files only).
// The inputs are keyed by provenance_path, each with its sha256.
nlohmann::json make_provenance(const std::vector<std::filesystem::path>& inputs,
                               const std::string& radar_source);

}  // namespace rall::tools
