#!/usr/bin/env bash
# The smoke profile end to end through GNU parallel: plan, every stage with `parallel`, merge,
# the localization figures against results/baselines/reproduce_smoke.json, a second plan that
# finds everything finished, and the Slurm scripts checked for syntax and for what they say
# without Slurm (exit 2) and with nothing left to run (exit 0). tests/tools/slurm_smoke.sh runs
# the same profile through a real one-node Slurm.
set -euo pipefail
rall="$1"; data="$2"; src="$3"; work="$4"
source "$(dirname "$0")/require_data.sh"
require_data "$data/rall-official"
command -v parallel > /dev/null || { echo "FAIL: GNU parallel missing (scripts/setup.sh installs it)" >&2; exit 1; }
rm -rf "$work"; mkdir -p "$work"
runs="$work/runs"
"$rall" reproduce plan --data "$data" --profile smoke --out "$runs" --threads 1
# Without Slurm, submit.sh says so and exits 2 (not bash's 127).
"$rall" reproduce slurm --runs "$runs"
mkdir -p "$work/no-slurm-bin"
for t in bash dirname; do ln -sf "$(command -v $t)" "$work/no-slurm-bin/$t"; done
set +e
PATH="$work/no-slurm-bin" "$runs/slurm/submit.sh" 2> "$work/no-slurm.txt"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q 'sbatch not found' "$work/no-slurm.txt" || {
  echo "FAIL: submit.sh without Slurm exited $rc:" >&2; cat "$work/no-slurm.txt" >&2; exit 1; }
stages=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['stages'])" "$runs/plan.json")
for k in $(seq 0 $((stages - 1))); do
  parallel --will-cite -j 2 --halt now,fail=1 < "$runs/jobs-$k.txt" || {
    echo "FAIL: stage $k; logs:" >&2; tail -n 5 "$runs"/logs/*.log >&2; exit 1; }
done
"$rall" reproduce tables --runs "$runs" --out "$work/tables"
for t in global_trajectory odometric_drift relative_error timing efficiency; do
  for ext in json md tex; do test -s "$work/tables/$t.$ext" || { echo "FAIL: no $t.$ext" >&2; exit 1; }; done
done
grep -q '"finished": 6' "$work/tables/missing_runs.json"
grep -q 'Simulated radar' "$work/tables/global_trajectory.md"
grep -q '\\toprule' "$work/tables/global_trajectory.tex"
test -s "$work/tables/plots/global_trajectory_rmse.png"
test -s "$runs/track/dcc-sim-02-l12-kf/track_error.png"
# bf16 where the CPU has it, fp32 elsewhere: 50 frames move by a few centimetres between them.
"$rall" check --baseline "$src/results/baselines/reproduce_smoke.json" \
  --report "$work/tables/global_trajectory.json" --rel-tol 0 --abs-tol 0.3 \
  --ignore 'inputs*' --ignore '*timing*' --ignore '*run' --ignore 'real_radar_beside'
# Rerun: every job is finished, nothing is left to run.
"$rall" reproduce plan --data "$data" --profile smoke --out "$runs" --threads 1 | tee "$work/replan.txt"
test ! -s "$runs/jobs.txt" || { echo "FAIL: the rerun plan has jobs left:" >&2; cat "$runs/jobs.txt" >&2; exit 1; }
"$rall" reproduce slurm --runs "$runs"
for f in "$runs"/slurm/*; do bash -n "$f"; done
"$runs/slurm/submit.sh" | tee "$work/submit-nothing.txt"
grep -q 'nothing left to run' "$work/submit-nothing.txt"
echo "reproduce smoke: ok"
