#!/usr/bin/env bash
# Copies what a reproduce profile's tables are made from, without radar frames or model files,
# into a folder to commit (results/paper/<profile>/runs):
#   scripts/collect_paper_runs.sh RUNS DEST
# plan.json; per sequence build_report.json, sequence.json and map.json (small, and hashed by
# the track reports); per track run report.json, est.txt, cov.txt, errors.csv and
# track_error.png; the table real, search and train reports (train: its records and loss curve,
# not checkpoints); the ablation's model configs. `rall reproduce tables --runs DEST` then
# regenerates the tables from the copy.
set -euo pipefail
runs="${1:?RUNS}"
dest="${2:?DEST}"
[ -f "$runs/plan.json" ] || { echo "collect: no plan.json in $runs" >&2; exit 2; }
mkdir -p "$dest"
dest=$(cd "$dest" && pwd)
cp "$runs/plan.json" "$dest/"
copy() {  # RELATIVE_PATH...: those that exist, keeping their place under RUNS
  local f
  for f in "$@"; do
    [ -f "$runs/$f" ] || continue
    mkdir -p "$dest/$(dirname "$f")"
    cp "$runs/$f" "$dest/$f"
  done
}
cd "$runs"
shopt -s nullglob
for d in sequences/*/; do copy "${d}build_report.json" "${d}sequence.json" "${d}map.json"; done
for d in track/*/; do
  copy "${d}report.json" "${d}est.txt" "${d}cov.txt" "${d}errors.csv" \
    "${d}track_error.png"
done
for d in real/*/; do copy "${d}real_radar.json" "${d}real_radar.md" "${d}real_radar.tex"; done
for f in search/*/report.json configs/*.json; do copy "$f"; done
for d in train/*/; do
  copy "${d}train_report.json" "${d}training.json" "${d}config.json" "${d}log.jsonl" \
    "${d}loss_curve.png"
done
echo "collect: $(find "$dest" -type f | wc -l) files, $(du -sh "$dest" | cut -f1) in $dest"
