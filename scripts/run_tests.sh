#!/usr/bin/env bash
# Quick start 2: set up, build and run every test (unit tests, the real-data fixtures in
# ../shared/data and the RO-table regression check). CI runs exactly this.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
cd build
ctest --output-on-failure -j"${RALL_JOBS:-$(nproc)}"
