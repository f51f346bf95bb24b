#!/usr/bin/env bash
# The accuracy cost of bf16 inference: paired fp32 / bf16 runs of rall track (KF on the quick
# l12 and l12-l3 models, first 1000 frames of oxford-sim-02 and dcc-sim-02, one thread each,
# the two sequences in parallel) and of rall table real, then results/bench/bf16_accuracy.*.
#   scripts/run_bf16_accuracy.sh DATA_DIR SEQ_ROOT RUNS_DIR
# DATA_DIR: the folder holding rall-official/, robotcar-sample/, mulran-sample/;
# SEQ_ROOT/<name>: sequences from `rall dataset build <name> --frames 0:1000`. Resumable: runs
# whose report exists are kept. About 25 min on the 2-core VM.
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:?DATA_DIR}"; seqs="${2:?SEQ_ROOT}"; runs="${3:?RUNS_DIR}"
rall=./build/bin/rall
mkdir -p "$runs/track"
lane() {  # SEQUENCE
  for precision in fp32 bf16; do
    for model in l12 l12-l3; do
      local out="$runs/track/$1-$model-kf-$precision"
      [ -f "$out/report.json" ] && continue
      "$rall" track --sequence "$seqs/$1" --frames 0:1000 --filter kf \
        --weights "results/models/quick-$model/model.safetensors" --threads 1 \
        --precision "$precision" --quiet --out "$out"
    done
  done
}
lane oxford-sim-02 & lane dcc-sim-02 & wait
for precision in fp32 bf16; do
  [ -f "$runs/real-$precision/real_radar.json" ] && continue
  "$rall" table real --data "$data" --weights results/models/quick-l12-l3/model.safetensors \
    results/models/quick-l12/model.safetensors --precision "$precision" --quiet \
    --out "$runs/real-$precision"
done
python3 scripts/bf16_accuracy.py --tracks "$runs/track" --real-fp32 "$runs/real-fp32/real_radar.json" \
  --real-bf16 "$runs/real-bf16/real_radar.json" --out results/bench/bf16_accuracy.json
