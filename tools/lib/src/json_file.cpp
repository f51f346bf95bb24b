#include "rall/tools/json_file.hpp"

#include <fstream>

#include "rall/base/input_error.hpp"

namespace rall::tools {

nlohmann::json read_json_file(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) base::throw_input_error(path.string(), 0, what + " not found or unreadable");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    base::throw_input_error(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace rall::tools
