#!/usr/bin/env bash
# What results/robust_localization/ keeps of scripts/run_robust_localization.sh's runs: per run
# report.json, errors.csv and odometry.csv (where the binary writes it), and track.png for runs
# that recovered; no radar frames, no estimates beyond errors.csv.
#   scripts/collect_robust_runs.sh RUNS/LABEL DEST/LABEL
set -euo pipefail
src="${1:?RUNS/LABEL}"; dest="${2:?DEST/LABEL}"
for run in "$src"/*/; do
  [ -f "$run/report.json" ] || continue
  name=$(basename "$run")
  mkdir -p "$dest/$name"
  for f in report.json errors.csv odometry.csv; do
    [ -f "$run/$f" ] && cp "$run/$f" "$dest/$name/$f"
  done
  if python3 -c "import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))['recovery']['frames'] else 1)" \
       "$run/report.json"; then
    cp "$run/track.png" "$dest/$name/track.png"
  fi
done
echo "collected $(ls "$dest" | wc -l) runs into $dest"
