#!/usr/bin/env bash
# rall table real with the committed demo model on the real RobotCar sample and MulRan frame
# (and simulated scans at the same poses): its figures against results/baselines/real_radar.json.
set -euo pipefail
rall="$1"; data="$2"; src="$3"; work="$4"
source "$(dirname "$0")/require_data.sh"
require_data "$data/robotcar-sample" "$data/mulran-sample"
rm -rf "$work"; mkdir -p "$work"
"$rall" table real --data "$data" --weights "$src/results/models/quick-l12-l3/model.safetensors" \
  --out "$work" --quiet
test -s "$work/real_radar.md" && test -s "$work/real_radar.png"
grep -q '"radar_source": "real"' "$work/real_radar.json"
# One offset whose estimate flips between neighbouring candidates moves a mean by about 0.02.
"$rall" check --baseline "$src/results/baselines/real_radar.json" --report "$work/real_radar.json" \
  --rel-tol 0 --abs-tol 0.05
