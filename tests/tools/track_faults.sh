#!/usr/bin/env bash
# rall track --fault and --kidnap-frame on a simulated drive through a generated world with the
# committed quick model: after a 20-frame blank, noise or drop fault at speed (frames 50-70, a
# straight at 1.6-1.9 m per frame between two 90-degree turns; the run is frames 45:101, so
# each large-offset search, ~20 s here, is the fault's own), and after a kidnapping of 15 m /
# 10 deg or 10 m / 25 deg there, the track is back within 1 m within 30 frames and stays there
# to the end; faults are reported, and malformed specs exit 2.
set -euo pipefail
rall="$1"; work="$2"; model="$3"
rm -rf "$work"; mkdir -p "$work"
"$rall" world --out "$work/world" --seed 3 --frames 300 > /dev/null
"$rall" simulate --map "$work/world/map.json" --poses "$work/world/gt.txt" \
  --odometry "$work/world/odom.txt" --sensor cts350x --frames 0:110 --seed 5 \
  --out "$work/seq" --threads 2 --quiet > /dev/null
# Frames 45:101 only are read; the rest render on demand if ever asked for.

track() {  # name, then rall track options
  local name="$1"; shift
  "$rall" track --sequence "$work/seq" --filter kf --weights "$model" --frames 45:101 \
    --threads 1 --precision fp32 --out "$work/runs/$name" --quiet "$@" > /dev/null
}
# Back within 1 m by frame END + 30 and within it from then on; the run's report is sane.
back_within() {  # name, frame the disturbance ends
  python3 - "$work/runs/$1" "$2" <<'PY'
import csv, json, sys
run, end = sys.argv[1], int(sys.argv[2])
errors = {int(r["frame"]): float(r["trans_error_m"]) for r in csv.DictReader(open(run + "/errors.csv"))}
last = max(errors)
settled = next((f for f in range(end, last + 1) if all(errors[g] < 1.0 for g in range(f, last + 1))), None)
report = json.load(open(run + "/report.json"))
print(f"{run}: back within 1 m at frame {settled} (disturbance ends {end}), "
      f"recoveries {report['recovery']['count']}, ATE {report['ate']['trans_rmse_m']:.2f} m")
assert settled is not None and settled <= end + 30, "not back within 1 m within 30 frames"
assert "status_counts" in report["odometry"] and "process_sigma" in report["odometry"]
assert report["ate"]["fraction_within_4m"] >= report["ate"]["fraction_within_1m"]
PY
}

for kind in blank noise drop; do
  track "$kind" --fault "$kind:50:70"
  back_within "$kind" 70
  grep -q "\"spec\": \"$kind:50:70\"" "$work/runs/$kind/report.json"
  test "$(wc -l < "$work/runs/$kind/odometry.csv")" -eq 57
done
grep -q ',no_scan,' "$work/runs/drop/odometry.csv"
grep -q ',degenerate,' "$work/runs/blank/odometry.csv"
track kidnap-15m --kidnap-frame 50
back_within kidnap-15m 50
track kidnap-25deg --kidnap-frame 50 --kidnap 10 0 25
back_within kidnap-25deg 50

for bad in fog:50:60 blank:50 blank:0:5 blank:100:120 blank:a:b; do
  rc=0
  "$rall" track --sequence "$work/seq" --filter ro --frames 0:110 --out "$work/runs/bad" \
    --fault "$bad" --quiet > /dev/null 2> "$work/bad.err" || rc=$?
  test "$rc" -eq 2 || { echo "--fault $bad: exit $rc, expected 2"; exit 1; }
  grep -q -- "--fault" "$work/bad.err" || { cat "$work/bad.err"; exit 1; }
done
