#!/usr/bin/env bash
# rall dataset init + rall odometry on the real RobotCar sample: ten steps in the release
# format, each moving forward about two metres, and a report that says the radar was real.
set -euo pipefail
rall="$1"; data="$2"; work="$3"
source "$(dirname "$0")/require_data.sh"
require_data "$data/robotcar-sample"
rm -rf "$work"; mkdir -p "$work"
printf '{"image": "map.png", "res_m": 0.25, "convention_abcd": [-800, 1200, -500, 1500]}\n' > "$work/map.json"
ln -sf "$data/rall-official/maps/oxford_laser_map.png" "$work/map.png"
"$rall" dataset init "$data/robotcar-sample" --layout robotcar --map "$work/map.json" --out "$work/seq"
"$rall" odometry --sequence "$work/seq" --out "$work/odom.txt" --report "$work/report.json" \
  --tum "$work/odom.tum" --kitti "$work/odom.kitti"
test "$(wc -l < "$work/odom.txt")" -eq 10
test "$(wc -l < "$work/odom.tum")" -eq 11
test "$(wc -l < "$work/odom.kitti")" -eq 11
# TUM stamps are the sweeps' middles: the first scan is named 1547131046353776 (its first
# azimuth, in microseconds), so its stamp is 125 ms later.
head -1 "$work/odom.tum" | grep -q '^1547131046\.478'
awk 'NR > 1 && $1 <= last { print "stamps must increase"; exit 1 } { last = $1 }' "$work/odom.tum"
awk '{ if ($1 < 1.5 || $1 > 2.6) { print "step " NR " forward " $1 " m"; bad = 1 } } END { exit bad }' "$work/odom.txt"
grep -q '"radar_source": "real"' "$work/report.json"

# rall evaluate --plot on the CFEAR Oxford fixture: the three pictures and their CSVs, one row
# per pose and per KITTI segment length (100-800 m).
cfear="$data/cfear-eval-sample/oxford-job2"
"$rall" evaluate --gt "$cfear/gt.txt" --est "$cfear/est.txt" --format kitti --align se3 \
  --plot "$work/plots" > /dev/null
for f in trajectory_error error_vs_distance kitti_drift; do
  test -s "$work/plots/$f.png" && test -s "$work/plots/$f.csv" || { echo "missing plot $f"; exit 1; }
done
test "$(($(wc -l < "$work/plots/trajectory_error.csv") - 1))" -eq "$(wc -l < "$cfear/gt.txt")"
test "$(($(wc -l < "$work/plots/kitti_drift.csv") - 1))" -eq 8
