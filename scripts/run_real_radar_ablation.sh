#!/usr/bin/env bash
# The real-radar ablation of issue #12: arms that each continue results/models/quick-l12 with
# the same seed for the same steps, differing in one change each (scan filter, augmentation,
# radar-branch rate, official embeddings). Resumable: a finished arm is skipped, a killed one
# resumes from its checkpoint.
#   scripts/run_real_radar_ablation.sh SEQ_DIR RUNS_DIR LANE [STEPS]
# SEQ_DIR holds oxford-sim-01 (rall dataset build oxford-sim-01 ... --describe-only); LANE 1 or
# 2 picks half of the arms, so two lanes run side by side at one thread each.
set -euo pipefail
seq="$1"; runs="$2"; lane="$3"; steps="${4:-1000}"
root="$(cd "$(dirname "$0")/.." && pwd)"
rall="$root/build/bin/rall"
data="${RALL_DATA_DIR:-$root/../shared/data}"
mkdir -p "$runs"
printf '{"preset": "quick"}\n' > "$runs/quick.json"
printf '{"preset": "quick", "scan_filter": "k_strongest"}\n' > "$runs/quick-k-strongest.json"

arm() {  # name config init init-mode [extra train flags...]
  local name="$1" config="$2" init="$3" mode="$4"; shift 4
  local out="$runs/$name"
  if [ -f "$out/model.safetensors" ]; then echo "arm $name: done"; return; fi
  local resume=""
  [ -f "$out/checkpoint.json" ] && resume="--resume"
  local full=""
  [ "$mode" = full ] && full="--init-full-model"
  "$rall" train --stage l12 --preset "$config" --train "$seq/oxford-sim-01" --init "$init" $full \
    --out "$out" --steps "$steps" --validate-every 250 --threads 1 --seed 1 $resume "$@" \
    > "$out.log" 2>&1 || { echo "arm $name failed: see $out.log"; return 1; }
  echo "arm $name: trained"
}

warm="$root/results/models/quick-l12/model.safetensors"
official="$data/rall-official/weights/siamese_2020-08-19.safetensors"
if [ "$lane" = 1 ]; then
  arm filter "$runs/quick-k-strongest.json" "$warm" full
  arm filter-augment "$runs/quick-k-strongest.json" "$warm" full --augment both
  arm filter-augment-slow-radar "$runs/quick-k-strongest.json" "$warm" full --augment both \
    --radar-lr-scale 0.1
  arm augment-artefacts "$runs/quick.json" "$warm" full --augment artefacts
else
  arm augment "$runs/quick.json" "$warm" full --augment both
  arm control "$runs/quick.json" "$warm" full
  arm official-filter-augment "$runs/quick-k-strongest.json" "$official" embeddings --augment both
  arm augment-sim-params "$runs/quick.json" "$warm" full --augment sim_params
fi
