#!/usr/bin/env bash
# Regenerates results/tracking_table.{json,md}: for each sequence, odometry alone (RO), the KF on
# the mean-absolute-difference baseline (MAD-KF), MCL and the KF on the stage-1 model, and the KF
# on the stage-2 model, then `rall table tracking` over the runs.
#   scripts/run_tracking_table.sh DATA_ROOT RUNS_DIR [FRAMES] [SEQUENCES...]
# DATA_ROOT holds the sequence folders (rall dataset build NAME ... --out DATA_ROOT/NAME);
# FRAMES is A:B (default 0:1000); the default sequences are oxford-sim-02 and dcc-sim-02.
# RALL_THREADS (default 2) sets the torch threads of each run, RALL_PRECISION (default fp32:
# the same figures on every CPU, where auto would pick bf16 on some) the networks'. The models are
# results/models/quick-l12/model.safetensors and
# results/models/quick-l12-l3/model.safetensors (skipped when absent).
set -euo pipefail
cd "$(dirname "$0")/.."
data="${1:?DATA_ROOT}"
runs="${2:?RUNS_DIR}"
frames="${3:-0:1000}"
shift $(($# < 3 ? $# : 3))
sequences=("$@")
[ ${#sequences[@]} -gt 0 ] || sequences=(oxford-sim-02 dcc-sim-02)
rall=./build/bin/rall
l12=results/models/quick-l12/model.safetensors
l3=results/models/quick-l12-l3/model.safetensors
mkdir -p "$runs"
track() {  # NAME ARGS...: one run, skipped when its report exists (rerun to resume)
  local name="$1"
  shift
  if [ -f "$runs/$name/report.json" ]; then
    echo "kept $runs/$name"
    return
  fi
  "$rall" track --frames "$frames" --out "$runs/$name" --threads "${RALL_THREADS:-2}" \
    --precision "${RALL_PRECISION:-fp32}" --resume --quiet "$@"
  echo "wrote $runs/$name"
}
for s in "${sequences[@]}"; do
  seq_dir="$data/$s"
  track "$s-ro" --sequence "$seq_dir" --filter ro
  track "$s-mad-kf" --sequence "$seq_dir" --filter kf --measurement mad
  if [ -f "$l12" ]; then
    track "$s-l12-kf" --sequence "$seq_dir" --filter kf --weights "$l12"
    track "$s-l12-mcl" --sequence "$seq_dir" --filter mcl --weights "$l12"
  fi
  if [ -f "$l3" ]; then
    track "$s-l12-l3-kf" --sequence "$seq_dir" --filter kf --weights "$l3"
  fi
done
"$rall" table tracking --runs "$runs" --out results
