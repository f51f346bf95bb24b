#!/usr/bin/env bash
# Regenerates the RO table from the release data and checks it against the committed baseline.
# Exit 77 (skipped) when the data is missing outside CI; a failure in CI.
set -euo pipefail
rall="$1"; data="$2"; source="$3"; out="$4"
release="$data/rall-official"
if [ ! -d "$release" ]; then
  if [ "${CI:-}" = "true" ] || [ "${CI:-}" = "1" ]; then
    echo "FAIL: reference data missing in CI: $release" >&2
    exit 1
  fi
  echo "SKIP: reference data not found at $release"
  exit 77
fi
"$rall" table ro --data "$release" --out "$out" --paper "$source/results/paper_values.json"
"$rall" check --baseline "$source/results/baselines/ro_table.json" --report "$out/ro_table.json"

# The check must also fail when a baseline value moves: tamper with a copy and expect exit 3.
tampered="$out/ro_table.tampered.json"
sed '0,/"trans_rmse_m": [0-9.e+-]*/s//"trans_rmse_m": 1.0/' \
  "$source/results/baselines/ro_table.json" > "$tampered"
if cmp -s "$tampered" "$source/results/baselines/ro_table.json"; then
  echo "FAIL: could not tamper with the baseline copy" >&2; exit 1
fi
set +e
"$rall" check --baseline "$tampered" --report "$out/ro_table.json" > "$out/tampered_check.log"
status=$?
set -e
cat "$out/tampered_check.log"
if [ "$status" -ne 3 ]; then
  echo "FAIL: rall check accepted a changed baseline value (exit $status)" >&2; exit 1
fi
grep -q "MOVED rows\..*trans_rmse_m" "$out/tampered_check.log"
echo "rall check rejects a moved value, as it must"
