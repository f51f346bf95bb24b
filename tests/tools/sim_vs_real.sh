#!/usr/bin/env bash
# The simulator against the real samples: every threshold met, the naive baseline missing, and
# the committed results/sim_vs_real.json reproduced (same numbers, key by key).
set -euo pipefail
rall="$1"; data="$2"; src="$3"; work="$4"
if [ ! -d "$data/mulran-sample" ] || [ ! -d "$data/robotcar-sample" ]; then
  if [ "${CI:-}" != "" ] && [ "${CI:-}" != "false" ]; then echo "missing $data (CI)"; exit 1; fi
  echo "skipping: $data not found"; exit 77
fi
rm -rf "$work"; mkdir -p "$work"
"$rall" sim compare --data "$data" --out "$work"
grep -q '"naive_fails_some": true' "$work/sim_vs_real.json"
"$rall" check --baseline "$src/results/sim_vs_real.json" --report "$work/sim_vs_real.json" \
  --rel-tol 1e-6 --abs-tol 1e-9
