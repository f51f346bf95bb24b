#!/usr/bin/env bash
# Configures and builds the project into build/ (Release). Used by run_demo.sh and run_tests.sh.
#   scripts/build.sh [TARGET...]   # default: everything (tests, benchmarks, Python module)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${RALL_JOBS:-$(nproc)}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.configure.log 2>&1 || {
  cat build.configure.log; exit 1; }
targets=()
for target in "$@"; do targets+=(--target "$target"); done
cmake --build build -j"$jobs" "${targets[@]}"
