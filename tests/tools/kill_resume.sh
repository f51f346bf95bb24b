#!/usr/bin/env bash
# Killed with SIGKILL and rerun (tools/README.md, "the resume convention"): rall simulate,
# rall train --resume and rall track --resume, each killed at three points (seeded), finish
# with the bytes of a run that was never interrupted, and each rerun starts past the start.
set -euo pipefail
rall="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
tree_hash() {  # every file below DIR but leftover temporaries and timings, by relative path
  (cd "$1" && find . -type f ! -name '*.tmp*' ! -name timings.csv ! -name report.json |
     LC_ALL=C sort | xargs sha256sum)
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
# Three distinct kill points from CHOICES (space-separated), the same on every run.
kill_points() { python3 -c "import random,sys; c=sys.argv[2:]; random.Random(int(sys.argv[1])).shuffle(c); print(' '.join(sorted(c[:3], key=int)))" "$@"; }
# A checkpoint's progress: train's "step" (JSON), track's "next_frame" (CBOR: the key, then an
# unsigned integer of 1, 2 or 3 bytes).
train_step() { python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['step'])" "$1" 2> /dev/null || echo 0; }
track_next_frame() {
  python3 - "$1" 2> /dev/null <<'PY' || echo 0
import sys
b = open(sys.argv[1], "rb").read()
i = b.index(b"\x6anext_frame") + 11
h = b[i]
print(h if h < 24 else b[i + 1] if h == 24 else int.from_bytes(b[i + 1:i + 3], "big"))
PY
}

"$rall" world --out "$work/w" --seed 3 --frames 300 > /dev/null
sim=("$rall" simulate --map "$work/w/map.json" --poses "$work/w/gt.txt" --odometry "$work/w/odom.txt"
     --frames 0:60 --seed 5 --threads 1 --name killed-or-not --quiet)
"${sim[@]}" --out "$work/sim_whole" > /dev/null
for k in $(kill_points 11 $(seq 5 5 50)); do
  out="$work/sim_killed_$k"
  kill_when "[ \"\$(ls '$out/radar' 2> /dev/null | wc -l)\" -ge $k ]" "${sim[@]}" --out "$out"
  [ ! -f "$out/sequence.json" ] || fail "simulate finished before the kill at frame $k"
  kept=$(ls "$out/radar" | grep -vc tmp || true)
  [ "$kept" -ge "$k" ] || fail "simulate kept $kept frames of the $k written"
  "${sim[@]}" --out "$out" > /dev/null
  diff <(tree_hash "$work/sim_whole") <(tree_hash "$out") ||
    fail "simulate killed after $k frames and rerun differs from the uninterrupted run"
  echo "simulate: killed after frame $k ($kept frames kept), rerun repeats the bytes"
done

train=("$rall" train --stage l12 --preset quick --train "$work/sim_whole" --train-frames 0:50
       --val-frames 50:60 --validation-samples 2 --validate-every 100 --steps 8 --checkpoint-every 2
       --threads 1 --quiet)
"${train[@]}" --out "$work/train_whole" > /dev/null
for k in $(kill_points 12 2 4 6); do
  out="$work/train_killed_$k"
  kill_when "[ \"\$(train_step '$out/checkpoint.json')\" -ge $k ]" "${train[@]}" --out "$out"
  [ ! -f "$out/model.safetensors" ] || fail "train finished before the kill at step $k"
  from=$(train_step "$out/checkpoint.json")
  [ "$from" -gt 0 ] || fail "train killed at step $k left no checkpoint"
  "${train[@]}" --out "$out" --resume > /dev/null
  cmp "$work/train_whole/model.safetensors" "$out/model.safetensors" ||
    fail "train killed at step $k and resumed ends with other weights"
  python3 - "$work/train_whole/log.jsonl" "$out/log.jsonl" <<'PY' || fail "train killed at step $k: other losses"
import json, sys
def losses(path):
    return [(r["step"], r["loss"]) for r in map(json.loads, open(path)) if "loss" in r]
a, b = losses(sys.argv[1]), losses(sys.argv[2])
assert a == b, (a, b)
PY
  echo "train: killed at the step-$from checkpoint, resumed to the same weights and losses"
done

track=("$rall" track --sequence "$work/sim_whole" --measurement mad --filter kf --frames 0:60
       --checkpoint-every 5 --threads 1 --quiet)
"${track[@]}" --out "$work/track_whole" > /dev/null
[ ! -f "$work/track_whole/track_checkpoint.cbor" ] || fail "a finished track kept its checkpoint"
for k in $(kill_points 13 $(seq 5 5 55)); do
  out="$work/track_killed_$k"
  kill_when "[ \"\$(track_next_frame '$out/track_checkpoint.cbor')\" -ge $k ]" "${track[@]}" --out "$out"
  [ ! -f "$out/report.json" ] || fail "track finished before the kill at frame $k"
  if "${track[@]}" --out "$out" > "$out.refused.log" 2>&1; then
    fail "track without --resume took over a killed run's checkpoint"
  else
    rc=$?; [ "$rc" -eq 2 ] || fail "track refused the checkpoint with exit $rc, not 2"
  fi
  "${track[@]}" --out "$out" --resume > /dev/null 2> "$out.resume.log"
  from=$(sed -n 's/.*resuming at frame \([0-9]*\).*/\1/p' "$out.resume.log")
  [ -n "$from" ] && [ "$from" -ge "$k" ] || fail "track killed at frame $k did not resume past it"
  diff <(tree_hash "$work/track_whole") <(tree_hash "$out") ||
    fail "track killed at frame $k and resumed differs from the uninterrupted run"
  "$rall" check --baseline "$work/track_whole/report.json" --report "$out/report.json" \
    --rel-tol 0 --abs-tol 0 --ignore 'timing_ms_per_frame*' > /dev/null ||
    fail "track killed at frame $k: report.json moved"
  echo "track: killed once checkpointed at frame >= $k, resumed at frame $from: the same estimates and report"
done
echo "kill and resume: simulate, train and track repeat the uninterrupted bytes"
