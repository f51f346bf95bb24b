#!/usr/bin/env bash
# Quick start 1: set up, build and run the main job on the built-in default (no downloads,
# no ../shared). Output lands in out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh rall  # the demo needs only the command-line tool
./build/bin/rall demo --out out/demo "$@"
