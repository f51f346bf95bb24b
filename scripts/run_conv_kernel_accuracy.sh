#!/usr/bin/env bash
# What the oneDNN U-Net kernel changes (issue #27's accuracy check): paired runs of rall track
# (KF on the quick l12 and l12-l3 models, first 1000 frames of oxford-sim-02 and dcc-sim-02,
# default precision, one thread each, the two sequences in parallel) and of rall table real
# with --conv-kernel libtorch and onednn, then results/bench/conv_kernel_accuracy.*.
#   scripts/run_conv_kernel_accuracy.sh DATA_DIR SEQ_ROOT RUNS_DIR [CANDIDATE]
# SEQ_ROOT/<name>: sequences from `rall dataset build <name> --frames 0:1000`. Resumable.
# CANDIDATE (default onednn; onednn_int8 for the int8 patch layer) runs against libtorch, the
# default path; its figures go to results/bench/conv_kernel_accuracy[_CANDIDATE].*.
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:?DATA_DIR}"; seqs="${2:?SEQ_ROOT}"; runs="${3:?RUNS_DIR}"; candidate="${4:-onednn}"
suffix=""; [ "$candidate" = onednn ] || suffix="_$candidate"
rall="${RALL:-./build/bin/rall}"  # RALL: a copied binary, for runs beside a rebuild
source scripts/paired_runs.sh
paired_tracks "$seqs" "$runs" --conv-kernel libtorch "$candidate"
for kernel in libtorch "$candidate"; do
  paired_real "$data" "$runs/real-$kernel" --conv-kernel "$kernel"
  paired_real "$data" "$runs/real-fp32-$kernel" --conv-kernel "$kernel" --precision fp32
done
python3 scripts/conv_kernel_accuracy.py --tracks "$runs/track" \
  --real-libtorch "$runs/real-libtorch/real_radar.json" \
  --real-onednn "$runs/real-$candidate/real_radar.json" --candidate "$candidate" \
  --real-fp32 "$runs/real-fp32-libtorch/real_radar.json" "$runs/real-fp32-$candidate/real_radar.json" \
  --out "results/bench/conv_kernel_accuracy$suffix.json"
