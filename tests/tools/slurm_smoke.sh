#!/usr/bin/env bash
# The smoke profile through a real one-node Slurm (scripts/slurm_local.sh): plan, `rall reproduce
# slurm`, submit.sh --wait (stage arrays chained by afterany), merge, no missing run, and each
# job's `sacct --completion` record. Starts the cluster when it is not up, and stops only what it
# started. Needs root or password-less sudo (for the daemons); outside CI a run without either
# is skipped (77), in CI it fails.
set -euo pipefail
rall="$1"; data="$2"; src="$3"; work="$4"
source "$(dirname "$0")/require_data.sh"
require_data "$data/rall-official"
in_ci() { [ "${CI:-}" != "" ] && [ "${CI:-}" != "false" ] && [ "${CI:-}" != "0" ]; }
as_root=()
if [ "$(id -u)" -ne 0 ]; then
  if sudo -n true 2> /dev/null; then
    as_root=(sudo -n --preserve-env=RALL_SLURM_STATE)  # the daemons as root, jobs as this user
  elif in_ci; then
    echo "FAIL: the Slurm test needs root (or password-less sudo) in CI" >&2; exit 1
  else
    echo "skip: the one-node Slurm needs root"; exit 77
  fi
fi
cluster="$src/scripts/slurm_local.sh"
export RALL_SLURM_STATE="${RALL_SLURM_STATE:-/var/tmp/rall-slurm}"
started=0
if ! "${as_root[@]}" bash "$cluster" status > /dev/null 2>&1; then
  "${as_root[@]}" bash "$cluster" start
  started=1
fi
stop_if_started() { [ "$started" = 1 ] && "${as_root[@]}" bash "$cluster" stop || true; }
trap stop_if_started EXIT
eval "$(bash "$cluster" env)"

rm -rf "$work"; mkdir -p "$work"
runs="$work/runs"
"$rall" reproduce plan --data "$data" --profile smoke --out "$runs" --threads 1
"$rall" reproduce slurm --runs "$runs"
since=$(date +%Y-%m-%dT%H:%M:%S)
timeout 600 "$runs/slurm/submit.sh" --wait | tee "$work/submit.txt"
# One record per array task. `sacct --completion` reads the job-completion log; it ignores --name
# and --starttime there and warns about the log's array fields, so the rows are picked here.
sacct --completion \
  --format=JobID,JobName%16,State,ExitCode,Start,End,Elapsed,NodeList,NCPUS 2> /dev/null |
  awk -v since="$since" 'NR <= 2 || ($2 ~ /^rall-stage-/ && $5 >= since)' | tee "$work/sacct.txt"
completed=$(awk '$2 ~ /^rall-stage-/ && $3 == "COMPLETED"' "$work/sacct.txt" | wc -l)
[ "$completed" -eq 6 ] || {
  echo "FAIL: $completed of 6 Slurm tasks completed; logs:" >&2; tail -n 5 "$runs"/logs/*.log >&2
  exit 1; }
"$rall" reproduce tables --runs "$runs" --out "$work/tables"
grep -q '"finished": 6' "$work/tables/missing_runs.json" || {
  echo "FAIL: missing runs after Slurm:" >&2; cat "$work/tables/missing_runs.json" >&2; exit 1; }
test -s "$work/tables/global_trajectory.json"
# Nothing left: the replanned submit.sh says so and submits nothing.
"$rall" reproduce plan --data "$data" --profile smoke --out "$runs" --threads 1 > /dev/null
"$rall" reproduce slurm --runs "$runs" > /dev/null
"$runs/slurm/submit.sh" | grep -q 'nothing left to run'
echo "slurm smoke: ok"
