#!/usr/bin/env bash
# Killed with SIGKILL and rerun (tools/README.md, "the resume convention"): rall simulate and
# rall train --resume finish with the bytes of a run that was never interrupted.
set -euo pipefail
rall="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
tree_hash() {  # every file below DIR but leftover temporaries, by relative path
  (cd "$1" && find . -type f ! -name '*.tmp*' | LC_ALL=C sort | xargs sha256sum)
}
# Starts the command in the background, waits until CONDITION holds, then kills it with -9.
kill_when() {  # CONDITION, then the command
  local condition="$1"; shift
  "$@" > /dev/null 2>&1 &
  local pid=$! waited=0
  until eval "$condition"; do
    kill -0 "$pid" 2> /dev/null || fail "'$*' ended before it could be killed"
    sleep 0.05; waited=$((waited + 1))
    [ "$waited" -lt 1200 ] || { kill -9 "$pid"; fail "'$condition' never held"; }
  done
  kill -9 "$pid"; wait "$pid" 2> /dev/null || true
}

"$rall" world --out "$work/w" --seed 3 --frames 300 > /dev/null
sim=("$rall" simulate --map "$work/w/map.json" --poses "$work/w/gt.txt" --odometry "$work/w/odom.txt"
     --frames 0:60 --seed 5 --threads 1 --name killed-or-not --quiet)
"${sim[@]}" --out "$work/sim_whole" > /dev/null
kill_when '[ "$(ls "$work/sim_killed/radar" 2> /dev/null | wc -l)" -ge 12 ]' "${sim[@]}" --out "$work/sim_killed"
[ ! -f "$work/sim_killed/sequence.json" ] || fail "simulate finished before the kill"
"${sim[@]}" --out "$work/sim_killed" > /dev/null
diff <(tree_hash "$work/sim_whole") <(tree_hash "$work/sim_killed") ||
  fail "simulate killed and rerun differs from the uninterrupted run"

train=("$rall" train --stage l12 --preset quick --train "$work/sim_whole" --train-frames 0:50
       --val-frames 50:60 --validation-samples 2 --validate-every 100 --steps 8 --checkpoint-every 2
       --threads 1 --quiet)
"${train[@]}" --out "$work/train_whole" > /dev/null
kill_when "grep -qs '\"step\": *[4-6]\\b' '$work/train_killed/checkpoint.json'" "${train[@]}" --out "$work/train_killed"
[ ! -f "$work/train_killed/model.safetensors" ] || fail "train finished before the kill"
"${train[@]}" --out "$work/train_killed" --resume > /dev/null
cmp "$work/train_whole/model.safetensors" "$work/train_killed/model.safetensors" ||
  fail "train killed and resumed ends with other weights"
python3 - "$work/train_whole/log.jsonl" "$work/train_killed/log.jsonl" <<'PY'
import json, sys
def losses(path):
    return [(r["step"], r["loss"]) for r in map(json.loads, open(path)) if "loss" in r]
a, b = losses(sys.argv[1]), losses(sys.argv[2])
assert a == b, (a, b)
PY
echo "kill and resume: simulate and train repeat the uninterrupted bytes"
