#!/usr/bin/env bash
# Issue #26's stage-l3 variants, chosen on oxford-sim-01 alone: each variant trains STEPS l3 steps
# from the l12 model (frames 0:7580), then the l12 model and every variant track the validation
# frames 7580:8866 with the KF (fp32, one thread: the same figures on every CPU), and
# scripts/l3_variants_table.py compares them with l12 (NEES against 3, RMSE).
#   scripts/run_l3_variants.sh RALL SEQ L12_MODEL RUNS [STEPS] [VARIANTS...]
# Variants (default: l12 and all four; two lanes side by side take disjoint lists, e.g.
# "l12 det det-pn" and "nll nll-pn", each at RALL_THREADS=1):
#   l12     no training: the reference track of the l12 model
#   det     the paper's L3 (beta det Sigma, beta 10), the model config's process noise 1 m / 5 deg
#   nll     --l3-form nll (Mahalanobis + log det Sigma, the likelihood L3 comes from)
#   det-pn  the paper's L3, process noise 0.05 m / 0.25 deg per step: the size of the odometry's
#           per-step error on the training frames (ICP x 0.028, y 0.035 m, 0.26 deg; the
#           sequence's odometry, which stage l3 predicts with, 0.059, 0.026 m, 0.095 deg)
#   nll-pn  both
# Trained variants and finished tracks are kept (a rerun resumes); RALL_THREADS (default 2) sets
# the training threads, RALL_LR (default 1e-5) the learning rate. The early-stop options are the
# plan's for stage l3 (the l12 rule scaled by 1/10: no stop before step 1000, a 200-step window),
# so the kept variant's run resumes to its full length with a larger STEPS (rm its
# train_report.json first).
set -euo pipefail
cd "$(dirname "$0")/.."
rall="${1:?RALL}"; seq="${2:?SEQ}"; l12="${3:?L12_MODEL}"; runs="${4:?RUNS}"
steps="${5:-300}"
shift $(($# < 5 ? $# : 5))
variants=("$@")
[ ${#variants[@]} -gt 0 ] || variants=(l12 det nll det-pn nll-pn)
mkdir -p "$runs/train" "$runs/track"
python3 - "$l12" "$runs/config-pn.json" << 'EOF'
import json, os, pathlib, sys
config = json.loads((pathlib.Path(sys.argv[1]).parent / "config.json").read_text())
config.update(odom_sigma_m=0.05, odom_sigma_deg=0.25)
tmp = sys.argv[2] + f".{os.getpid()}"  # two lanes write it at once: same bytes, atomic rename
pathlib.Path(tmp).write_text(json.dumps(config, indent=1) + "\n")
os.replace(tmp, sys.argv[2])
EOF
track() {  # track NAME WEIGHTS
  local out="$runs/track/$1"
  [ -f "$out/report.json" ] && return 0
  "$rall" track --sequence "$seq" --frames 7580:8866 --filter kf --weights "$2" --threads 1 \
    --precision fp32 --resume --quiet --out "$out" > "$out.log" 2>&1
}
for v in "${variants[@]}"; do
  options=(--preset quick)
  case "$v" in
    l12) track l12 "$l12"; continue ;;
    det) ;;
    nll) options+=(--l3-form nll) ;;
    det-pn) options=(--preset "$runs/config-pn.json") ;;
    nll-pn) options=(--preset "$runs/config-pn.json" --l3-form nll) ;;
    *) echo "run_l3_variants: unknown variant $v (l12, det, nll, det-pn, nll-pn)" >&2; exit 2 ;;
  esac
  out="$runs/train/$v"
  if [ ! -f "$out/train_report.json" ]; then
    "$rall" train --stage l3 "${options[@]}" --train "$seq" --init "$l12" --init-full-model \
      --out "$out" --steps "$steps" --lr "${RALL_LR:-1e-5}" --validate-every 100 \
      --early-stop-min-steps 1000 --early-stop-window 200 \
      --threads "${RALL_THREADS:-2}" --resume > "$out.log" 2>&1
  fi
  track "$v" "$out/model.safetensors"
done
if [ -f "$runs/track/l12/report.json" ]; then
  python3 scripts/l3_variants_table.py "$runs/track" --reference l12 --json "$runs/table.json" \
    > "$runs/table.md"
  cat "$runs/table.md"
fi
