// Reports name their inputs relative to the working directory, never by this machine's folders.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "rall/tools/provenance.hpp"

namespace {

namespace fs = std::filesystem;
using rall::tools::make_provenance;
using rall::tools::provenance_path;

TEST(Provenance, InputsAreNamedRelativeToTheWorkingDirectory) {
  const fs::path cwd = fs::current_path();
  EXPECT_EQ(provenance_path(cwd / "runs/a/report.json"), "runs/a/report.json");
  EXPECT_EQ(provenance_path(cwd.parent_path() / "shared/data/x.csv"), "../shared/data/x.csv");
  EXPECT_EQ(provenance_path("runs/./a/report.json"), "runs/a/report.json");

  const fs::path file = cwd / "rall_provenance_input.txt";
  std::ofstream(file) << "abc";
  const nlohmann::json p = make_provenance({file}, "none");
  ASSERT_EQ(p.at("inputs").size(), 1u);
  EXPECT_EQ(p.at("inputs").begin().key(), "rall_provenance_input.txt");
  // sha256("abc")
  EXPECT_EQ(p.at("inputs").begin().value(),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  fs::remove(file);
}

}  // namespace
