#include <chrono>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "rall/base/input_error.hpp"
#include "rall/tools/data_home.hpp"
#include "rall/tools/provenance.hpp"
#include "rall/tools/ro_table.hpp"

namespace rall::tools {

namespace fs = std::filesystem;

namespace {

nlohmann::json load_paper_values(const std::string& requested, std::vector<fs::path>& inputs) {
  const fs::path path = requested.empty() ? results_file("paper_values.json") : fs::path(requested);
  if (!fs::exists(path)) {
    if (!requested.empty()) throw std::runtime_error("paper values not found: " + path.string());
    std::cerr << "rall table ro: no paper_values.json at " << path
              << "; writing the table without paper columns\n";
    return nullptr;
  }
  std::ifstream in(path);
  try {
    nlohmann::json values = nlohmann::json::parse(in);
    inputs.push_back(path);
    return values;
  } catch (const nlohmann::json::exception& e) {
    base::throw_input_error(path.string(), 0, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace

int run_table_ro(const TableRoArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  RoTableOptions options;
  options.release_root = args.data;
  options.threads = args.threads;
  nlohmann::json table = build_ro_table(options);

  std::vector<fs::path> inputs;
  for (const auto& rel : table["inputs"])
    inputs.push_back(options.release_root / rel.get<std::string>());
  const nlohmann::json paper = load_paper_values(args.paper, inputs);
  table["provenance"] = make_provenance(inputs, "none");
  table.erase("inputs");

  const fs::path out(args.out);
  write_table_files(out, "ro_table", table, ro_table_document(table, paper));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "rall table ro: " << table["rows"].size() << " rows, "
            << table["rows"]["All"]["frames"] << " frames in " << seconds << " s -> "
            << (out / "ro_table.json").string() << ", .md, .tex\n";
  return 0;
}

}  // namespace rall::tools
