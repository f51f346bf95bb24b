#pragma once
// A JSON file read whole, or base::InputError naming the file: "<what> not found or
// unreadable" or "not valid JSON: ..." (exit 2 from the command line).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace rall::tools {

nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& what = "file");

}  // namespace rall::tools
