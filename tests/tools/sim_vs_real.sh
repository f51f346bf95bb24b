#!/usr/bin/env bash
# The simulator against the real samples: every threshold met, the naive baseline missing, and
# the committed results/sim_vs_real.json reproduced (same numbers, key by key).
set -euo pipefail
rall="$1"; data="$2"; src="$3"; work="$4"
source "$(dirname "$0")/require_data.sh"
require_data "$data/mulran-sample" "$data/robotcar-sample"
rm -rf "$work"; mkdir -p "$work"
"$rall" sim compare --data "$data" --out "$work"
grep -q '"naive_fails_some": true' "$work/sim_vs_real.json"
"$rall" check --baseline "$src/results/sim_vs_real.json" --report "$work/sim_vs_real.json" \
  --rel-tol 1e-6 --abs-tol 1e-9
