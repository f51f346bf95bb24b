#!/usr/bin/env bash
# The command-line conventions every subcommand shares (tools/README.md): --version, the exit
# codes (0 ok, 1 internal error, 2 bad input, 3 a check failed) and progress output (a live line
# only on a terminal, log lines when redirected, nothing with --quiet).
set -uo pipefail
rall="$1"; work="$2"
rm -rf "$work"; mkdir -p "$work"
failures=0
expect_rc() {  # expected code, description, then the command
  local want="$1" what="$2"; shift 2
  "$@" > "$work/out.txt" 2> "$work/err.txt"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $what: exit $got, expected $want"; sed 's/^/  /' "$work/err.txt" | head -5
    failures=$((failures + 1))
  fi
}

# --version: the version and the commit the binary was built from.
expect_rc 0 "--version" "$rall" --version
grep -Eq '^rall [0-9]+\.[0-9]+\.[0-9]+ \(commit ([0-9a-f]{40}(-dirty)?|unknown)\)$' "$work/out.txt" ||
  { echo "FAIL: --version printed '$(cat "$work/out.txt")'"; failures=$((failures + 1)); }

# 2: every CLI11 parse or validation error, and every bad input file or argument.
printf '0 0 0\n1 0 0\n2 0 0\n' > "$work/gt.txt"
printf '0 0 0\n1 0 0\nnot a number\n' > "$work/bad.txt"
echo '{"truncated": ' > "$work/bad.json"
printf 'not safetensors' > "$work/bad.safetensors"
expect_rc 2 "no subcommand" "$rall"
expect_rc 2 "unknown subcommand" "$rall" no-such-command
expect_rc 2 "unknown option" "$rall" evaluate --gt "$work/gt.txt" --est "$work/gt.txt" --no-such-option
expect_rc 2 "missing input file" "$rall" evaluate --gt "$work/missing.txt" --est "$work/gt.txt"
expect_rc 2 "non-numeric option" "$rall" search --sequence "$work" --samples abc --out "$work/s.json"
expect_rc 2 "option outside its set" "$rall" track --sequence "$work" --filter nope --out "$work/t"
grep -q "'nope' is not one of kf|mcl|ro" "$work/err.txt" ||
  { echo "FAIL: the error does not list the choices: $(cat "$work/err.txt")"; failures=$((failures + 1)); }
expect_rc 2 "malformed trajectory line" "$rall" evaluate --format rall --gt "$work/gt.txt" --est "$work/bad.txt"
grep -q "bad.txt" "$work/err.txt" || { echo "FAIL: the error does not name bad.txt"; failures=$((failures + 1)); }
expect_rc 2 "unknown sequence name" "$rall" dataset build no-such-sequence --data "$work" --out "$work/ds"
expect_rc 2 "bad JSON" "$rall" check --baseline "$work/bad.json" --report "$work/bad.json"
echo '{"speckle_kernel": "fast"}' > "$work/bad_sim.json"
expect_rc 2 "simulator parameters out of their set" "$rall" simulate --map "$work/gt.txt" \
  --poses "$work/gt.txt" --params "$work/bad_sim.json" --out "$work/sim"
grep -q "bad_sim.json.*speckle_kernel" "$work/err.txt" ||
  { echo "FAIL: the error does not name bad_sim.json and its key"; failures=$((failures + 1)); }
expect_rc 2 "an image that is not one" \
  "$rall" embed --weights "$work/bad.safetensors" --scan "$work/gt.txt" --map "$work/gt.txt" --out "$work/e"

# rall evaluate pairs TUM poses by stamp: an estimate at half the GT's rate, 30 ms late, pairs
# 3 of 5 and measures zero error; with a --t-max-diff below the lag too few pair (exit 2).
printf '0 0 0 0 0 0 0 1\n0.25 1 0 0 0 0 0 1\n0.5 2 0 0 0 0 0 1\n0.75 3 0 0 0 0 0 1\n1.0 4 0 0 0 0 0 1\n' > "$work/gt.tum"
printf '0.03 0 0 0 0 0 0 1\n0.53 2 0 0 0 0 0 1\n1.03 4 0 0 0 0 0 1\n' > "$work/est.tum"
expect_rc 0 "evaluate by stamp" "$rall" evaluate --gt "$work/gt.tum" --est "$work/est.tum" --out "$work/by_stamp.json"
grep -q '"by": "timestamp"' "$work/by_stamp.json" && grep -q '"matched": 3' "$work/by_stamp.json" &&
  grep -q '"gt_unmatched": 2' "$work/by_stamp.json" && grep -m1 '"trans_rmse_m"' "$work/by_stamp.json" | grep -q ': 0.0' ||
  { echo "FAIL: TUM pairing by stamp"; failures=$((failures + 1)); }
expect_rc 2 "too few poses pair" "$rall" evaluate --gt "$work/gt.tum" --est "$work/est.tum" --t-max-diff 0.01

# rall convert: release steps with stamps to TUM and back, the steps unchanged to 1e-9; TUM
# without stamps is refused; rall evaluate --rpe-delta in metres on the TUM files.
printf '1 0 0.1\n1 0 0.1\n1 0 0.1\n' > "$work/steps.txt"
printf '100\n200\n300\n400\n' > "$work/stamps_ms.txt"
expect_rc 0 "convert rall-rel -> tum" "$rall" convert --in "$work/steps.txt" --from rall-rel --to tum \
  --stamps "$work/stamps_ms.txt" --stamps-unit ms --start 5 0 90 --out "$work/steps.tum"
head -1 "$work/steps.tum" | grep -q '^0.100000000 5 0 0 ' || { echo "FAIL: convert's first TUM line"; failures=$((failures + 1)); }
expect_rc 0 "convert tum -> rall-rel" "$rall" convert --in "$work/steps.tum" --to rall-rel --out "$work/steps_back.txt"
paste "$work/steps.txt" "$work/steps_back.txt" | awk '{ for (k = 1; k <= 3; ++k) if ((d = $k - $(k + 3)) > 1e-9 || d < -1e-9) bad = 1 } END { exit bad }' ||
  { echo "FAIL: convert round trip"; failures=$((failures + 1)); }
expect_rc 2 "TUM without stamps" "$rall" convert --in "$work/steps.txt" --from rall-rel --to tum --out "$work/x.tum"
expect_rc 0 "RPE in metres" "$rall" evaluate --gt "$work/gt.tum" --est "$work/gt.tum" --rpe-delta 2 --rpe-unit m --out "$work/rpe.json"
grep -q '"delta_unit": "m"' "$work/rpe.json" && grep -q '"pairs": 1' "$work/rpe.json" ||
  { echo "FAIL: RPE over 2 m"; failures=$((failures + 1)); }

# 3: a check failed.
echo '{"ate": {"rmse_m": 1.0}}' > "$work/base.json"
echo '{"ate": {"rmse_m": 2.0}}' > "$work/moved.json"
expect_rc 0 "check within tolerance" "$rall" check --baseline "$work/base.json" --report "$work/base.json"
expect_rc 3 "check that moved" "$rall" check --baseline "$work/base.json" --report "$work/moved.json"

# 1: an internal or environment error (here an output that cannot be written).
expect_rc 1 "unwritable output" "$rall" evaluate --format rall --gt "$work/gt.txt" --est "$work/gt.txt" --out /proc/rall-cannot-write/report.json

# Progress: log lines when stderr is redirected, a live line when asked for, nothing with --quiet.
"$rall" world --out "$work/world" --seed 3 --frames 300 > /dev/null
"$rall" simulate --map "$work/world/map.json" --poses "$work/world/gt.txt" --sensor cts350x \
  --frames 0:6 --seed 5 --out "$work/seq" --threads 1 > /dev/null 2> "$work/simulate.log"
expect_rc 2 "weights that are not safetensors" \
  "$rall" track --sequence "$work/seq" --weights "$work/bad.safetensors" --frames 0:2 --out "$work/t" --quiet
odometry() { "$rall" odometry --sequence "$work/seq" --out "$work/odom.txt" "$@" > /dev/null; }
odometry 2> "$work/log.txt"
RALL_PROGRESS=live odometry 2> "$work/live.txt"
odometry --quiet 2> "$work/quiet.txt"
for f in simulate.log log.txt; do
  if grep -q $'\r' "$work/$f"; then echo "FAIL: $f (redirected) holds carriage returns"; failures=$((failures + 1)); fi
done
grep -q "simulate: frame 6/6" "$work/simulate.log" || { echo "FAIL: no final simulate line"; failures=$((failures + 1)); }
grep -q "odometry: frame 6/6" "$work/log.txt" || { echo "FAIL: no final odometry log line"; failures=$((failures + 1)); }
grep -q $'\r' "$work/live.txt" || { echo "FAIL: RALL_PROGRESS=live wrote no live line"; failures=$((failures + 1)); }
if grep -q "odometry: frame" "$work/quiet.txt"; then echo "FAIL: --quiet printed progress"; failures=$((failures + 1)); fi

[ "$failures" -eq 0 ] && echo "cli conventions: all checks passed"
exit "$failures"
