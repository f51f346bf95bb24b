#!/usr/bin/env bash
# Frames per second of `rall track` (KF on the committed quick l12-l3 model, ICP odometry) on a
# 1000-frame demo-world sequence, at 1 and 2 threads, each with --pipeline sequential and
# overlap, one run at a time, then results/bench/track_pipeline.{json,md}.
#   scripts/run_track_pipeline.sh RUNS_DIR
# Resumable: the sequence and every run whose report exists are kept. About 8 min on the
# 2-core VM; run it on an otherwise idle machine.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:?RUNS_DIR}"
rall=./build/bin/rall
weights=results/models/quick-l12-l3/model.safetensors
mkdir -p "$runs"
[ -f "$runs/world/map.json" ] || "$rall" world --out "$runs/world" --seed 7 --frames 1000 > /dev/null
"$rall" simulate --map "$runs/world/map.json" --poses "$runs/world/gt.txt" \
  --odometry "$runs/world/odom.txt" --vegetation "$runs/world/vegetation.png" \
  --sensor cts350x --layout robotcar --seed 7 --quiet --out "$runs/sequence" > /dev/null
for threads in 1 2; do
  for pipeline in sequential overlap; do
    out="$runs/track-$threads-$pipeline"
    [ -f "$out/report.json" ] && continue
    "$rall" track --sequence "$runs/sequence" --weights "$weights" --filter kf \
      --threads "$threads" --pipeline "$pipeline" --quiet --out "$out"
  done
done
python3 scripts/track_pipeline_table.py "$runs"/track-*/report.json --command "$0 $*" \
  --out results/bench/track_pipeline.json
