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
source scripts/paired_runs.sh
paired_tracks "$seqs" "$runs" --precision fp32 bf16
for precision in fp32 bf16; do paired_real "$data" "$runs/real-$precision" --precision "$precision"; done
python3 scripts/bf16_accuracy.py --tracks "$runs/track" --real-fp32 "$runs/real-fp32/real_radar.json" \
  --real-bf16 "$runs/real-bf16/real_radar.json" --out results/bench/bf16_accuracy.json
