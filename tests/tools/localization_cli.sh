#!/usr/bin/env bash
# rall train (two steps, then resumed to three), rall track with every filter and the MAD
# baseline, rall search and rall table tracking, on a small generated world with simulated radar.
# Checks that each writes what it promises; numbers are the unit tests' business.
set -euo pipefail
rall="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
"$rall" world --out "$work/world" --seed 3 --frames 300 > /dev/null
"$rall" simulate --map "$work/world/map.json" --poses "$work/world/gt.txt" \
  --odometry "$work/world/odom.txt" --sensor cts350x --frames 0:40 --seed 5 \
  --out "$work/seq" --describe-only > /dev/null

"$rall" train --stage l12 --preset quick --train "$work/seq" --train-frames 0:30 \
  --out "$work/train" --steps 2 --validate-every 2 --checkpoint-every 1 --validation-samples 4 --threads 2 2> /dev/null
test "$(grep -c '"loss"' "$work/train/log.jsonl")" -eq 2
if "$rall" train --stage l12 --preset quick --train "$work/seq" --train-frames 0:30 \
     --out "$work/train" --steps 3 --validation-samples 4 2> /dev/null; then
  echo "a second run into a trained folder without --resume must be refused"; exit 1
fi
"$rall" train --stage l12 --preset quick --train "$work/seq" --train-frames 0:30 \
  --out "$work/train" --steps 3 --validate-every 2 --checkpoint-every 1 --validation-samples 4 --threads 2 --resume 2> /dev/null
test "$(grep -c '"loss"' "$work/train/log.jsonl")" -eq 3
for f in model.safetensors best.safetensors checkpoint.json loss_curve.png config.json; do
  test -s "$work/train/$f" || { echo "missing $work/train/$f"; exit 1; }
done

track() {  # name, then rall track options
  local name="$1"; shift
  "$rall" track --sequence "$work/seq" --frames 0:12 --out "$work/runs/$name" --quiet "$@" > /dev/null
  for f in est.txt est.tum est.kitti cov.txt timings.csv track.png error.png report.json; do
    test -s "$work/runs/$name/$f" || { echo "missing $work/runs/$name/$f"; exit 1; }
  done
  test "$(wc -l < "$work/runs/$name/est.txt")" -eq 12
  test "$(wc -l < "$work/runs/$name/est.tum")" -eq 12
  # est.tum and est.kitti are the same estimate: rall evaluate reads both back to one ATE.
  "$rall" evaluate --gt "$work/runs/$name/est.kitti" --est "$work/runs/$name/est.tum" \
    --out "$work/runs/$name/self.json" > /dev/null
  grep -m1 '"trans_rmse_m"' "$work/runs/$name/self.json" | grep -Eq ': (0(\.0)?|[0-9.]+e-[0-9]+),?$'
  grep -q '"radar_source": "simulated"' "$work/runs/$name/report.json"
}
track ro --filter ro
track mad-kf --filter kf --measurement mad
track mcl --filter mcl --measurement net --weights "$work/train/model.safetensors" --particles 100
track net-kf --filter kf --measurement net --weights "$work/train/model.safetensors" --no-recovery
grep -q '"label": "RaLL(F_L1+L2)"' "$work/runs/net-kf/report.json"
grep -q '"training": "l12"' "$work/runs/net-kf/report.json"

"$rall" search --sequence "$work/seq" --measurement mad --samples 1 --range-m 8 --range-deg 8 \
  --out "$work/search.json" 2> /dev/null > /dev/null
grep -q '"x_mean_abs_m"' "$work/search.json"

"$rall" table tracking --runs "$work/runs" --out "$work/table" > /dev/null
grep -q "Simulated radar" "$work/table/tracking_table.md"
grep -q '"RaLL(F_L1+L2)"' "$work/table/tracking_table.json"
