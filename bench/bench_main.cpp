// Google Benchmark's main, with the provenance of the run in the JSON context (commit of the
// source tree and the command line), so a saved --benchmark_out record says what it measured.
#include <benchmark/benchmark.h>

#include <string>

#include "rall/core/allocator_tuning.hpp"
#include "rall/tools/provenance.hpp"

int main(int argc, char** argv) {
  const bool tuned = rall::core::keep_freed_memory_for_reuse();
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("git_commit", rall::tools::git_commit());
  benchmark::AddCustomContext("command", command);
  benchmark::AddCustomContext(
      "allocator", tuned ? "glibc, freed memory kept (no mmap, no trim)" : "system defaults");
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
