#!/usr/bin/env bash
# rall train on real radar: the RobotCar sample as a sequence from `rall dataset init`, placed
# on the Oxford map at its refined first pose (rall sim compare's), three l12 steps from the
# committed quick model. The loss must be finite, the weights must change and the training
# record must say the radar was real.
set -euo pipefail
rall="$1"; data="$2"; src="$3"; work="$4"
source "$(dirname "$0")/require_data.sh"
require_data "$data/robotcar-sample"
data="$(cd "$data" && pwd)"
rm -rf "$work"; mkdir -p "$work"
printf '{"image": "map.png", "res_m": 0.25, "convention_abcd": [-800, 1200, -500, 1500]}\n' > "$work/map.json"
ln -sf "$data/rall-official/maps/oxford_laser_map.png" "$work/map.png"
"$rall" dataset init "$data/robotcar-sample" --layout robotcar --map "$work/map.json" \
  --gt-to-map 451.35382976821467 -289.193765449915 -0.363779 --out "$work/seq" > /dev/null
init="$src/results/models/quick-l12/model.safetensors"
"$rall" train --stage l12 --preset quick --train "$work/seq" --train-frames 0:8 --val-frames 8:11 \
  --init "$init" --init-full-model --augment artefacts --out "$work/train" --steps 3 \
  --validate-every 3 --validation-samples 4 --threads 2 2> /dev/null > /dev/null
test "$(grep -c '"loss"' "$work/train/log.jsonl")" -eq 3
# Every logged loss is a finite number (jq-free: a loss field followed by a digit or a sign).
if grep '"loss"' "$work/train/log.jsonl" | grep -qiE '"loss":(null|nan|inf|-?inf)'; then
  echo "a non-finite loss"; exit 1
fi
grep -q '"radar_source": "real"' "$work/train/training.json"
if cmp -s "$init" "$work/train/model.safetensors"; then echo "the weights did not change"; exit 1; fi
