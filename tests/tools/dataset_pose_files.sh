#!/usr/bin/env bash
# rall evaluate and rall convert on the datasets' own pose files: the real RobotCar
# radar_odometry.csv chained from --gt-start (stamps: the sweeps' middles, 125 ms after the
# scans' file names), a MulRan
# global_pose.csv, and a radar_odometry.csv whose rows break the chain (exit 2 naming the line).
set -euo pipefail
rall="$1"; data="$2"; work="$3"
source "$(dirname "$0")/require_data.sh"
require_data "$data/robotcar-sample"
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
ro="$data/robotcar-sample/gt/radar_odometry.csv"
rows=$(($(wc -l < "$ro") - 1))

# The chain as TUM: one pose per scan, stamped at its sweep's middle, from the given start.
"$rall" convert --in "$ro" --from robotcar-ro --to tum --start 10 5 30 --out "$work/ro.tum" > /dev/null
test "$(wc -l < "$work/ro.tum")" -eq $((rows + 1)) || fail "expected $((rows + 1)) poses"
first_scan=$(awk -F, 'NR == 2 { print $10 }' "$ro")
read -r t x y _ < "$work/ro.tum"
python3 -c "import sys; t, x, y, s = map(float, sys.argv[1:]); \
assert abs(t - (s * 1e-6 + 0.125)) < 1e-6 and abs(x - 10) < 1e-9 and abs(y - 5) < 1e-9, (t, x, y)" \
  "$t" "$x" "$y" "$first_scan" || fail "the first pose is not the start at the first sweep's middle"

# Against itself by stamp, half the poses thinned out of the estimate: all of those pair, ATE 0.
awk 'NR % 2 == 1' "$work/ro.tum" > "$work/half.tum"
"$rall" evaluate --gt "$ro" --gt-format robotcar-ro --gt-start 10 5 30 --est "$work/half.tum" \
  --format tum --out "$work/ro.json" > /dev/null
python3 - "$work/ro.json" "$(wc -l < "$work/half.tum")" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
a = r["association"]
assert a["by"] == "timestamp" and a["matched"] == int(sys.argv[2]), a
assert r["ate"]["trans_rmse_m"] < 1e-6, r["ate"]
assert r["formats"]["gt"] == "robotcar-ro" and r["formats"]["gt_start"]["theta_deg"] == 30, r["formats"]
PY

# An estimate stamped by the scans' names (first azimuth, as some tools write): without
# --est-stamps-at it is half a sweep early and no pose lies within 0.1 s; with it, all pair.
awk '{ printf "%.6f", $1 - 0.125; for (i = 2; i <= NF; ++i) printf " %s", $i; print "" }' \
  "$work/half.tum" > "$work/named.tum"
set +e
"$rall" evaluate --gt "$ro" --gt-format robotcar-ro --gt-start 10 5 30 --est "$work/named.tum" \
  --format tum --t-max-diff 0.1 > /dev/null 2> "$work/err.txt"
rc=$?
set -e
test "$rc" -eq 2 || fail "stamps half a sweep off paired (exit $rc, expected 2)"
"$rall" evaluate --gt "$ro" --gt-format robotcar-ro --gt-start 10 5 30 --est "$work/named.tum" \
  --format tum --t-max-diff 0.1 --est-stamps-at first-azimuth --out "$work/named.json" > /dev/null
python3 - "$work/named.json" "$(wc -l < "$work/half.tum")" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
a = r["association"]
assert a["matched"] == int(sys.argv[2]) and a["est_stamps_at"] == "first-azimuth", a
assert a["gt_stamps_at"] == "mid-sweep" and a["paired_at"] == "mid-sweep", a
assert r["ate"]["trans_rmse_m"] < 1e-5, r["ate"]
PY

# MulRan global_pose.csv (ns stamps, 3x4 rows in UTM): the origin is the first position.
cat > "$work/global_pose.csv" <<'CSV'
1566535940000000000,1,0,0,353000.0,0,1,0,4026000.0,0,0,1,19.0
1566535940250000000,1,0,0,353002.5,0,1,0,4026000.0,0,0,1,19.0
1566535940500000000,0,-1,0,353005.0,1,0,0,4026000.5,0,0,1,19.0
CSV
"$rall" convert --in "$work/global_pose.csv" --from mulran-global --to tum --out "$work/mulran.tum" > /dev/null
python3 -c "import sys; rows = [l.split() for l in open(sys.argv[1])]; \
assert len(rows) == 3 and float(rows[2][1]) == 5.0 and float(rows[2][2]) == 0.5, rows; \
assert abs(float(rows[1][0]) - 1566535940.25) < 1e-6, rows" "$work/mulran.tum" ||
  fail "global_pose.csv read wrong"
"$rall" evaluate --gt "$work/global_pose.csv" --gt-format mulran-global --est "$work/mulran.tum" \
  --format tum --out "$work/mulran.json" > /dev/null
python3 -c "import json, sys; r = json.load(open(sys.argv[1])); \
assert r['association']['matched'] == 3 and r['ate']['trans_rmse_m'] < 1e-9, r" "$work/mulran.json"

# Rows that do not join consecutive scans: exit 2, the error names the file and the line.
{ head -3 "$ro"; sed -n 5p "$ro"; } > "$work/gap.csv"
set +e
"$rall" evaluate --gt "$work/gap.csv" --gt-format robotcar-ro --est "$work/half.tum" \
  --format tum > /dev/null 2> "$work/err.txt"
rc=$?
set -e
test "$rc" -eq 2 || fail "a broken chain exited $rc, expected 2"
grep -q "gap.csv:4" "$work/err.txt" || fail "the error does not name gap.csv:4: $(cat "$work/err.txt")"
echo "dataset pose files: ok"
