#!/usr/bin/env bash
# The committed paper tables regenerate from the committed run reports to the same figures:
# `rall reproduce tables` on each results/paper/<profile>/runs, then `rall check` of every table
# against the committed results/paper/<profile>/<table>.json.
set -euo pipefail
rall="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
checked=0
for runs in "$src"/results/paper/*/runs; do
  [ -f "$runs/plan.json" ] || continue
  profile=$(basename "$(dirname "$runs")")
  "$rall" reproduce tables --runs "$runs" --out "$work/$profile" --no-plots > "$work/$profile.log"
  for table in "$work/$profile"/*.json; do
    name=$(basename "$table")
    [ "$name" = missing_runs.json ] && continue
    committed="$src/results/paper/$profile/$name"
    [ -f "$committed" ] || { echo "FAIL: $table has no committed counterpart $committed" >&2; exit 1; }
    # inputs: the report paths, which name where the clone is (their hashes are in provenance).
    "$rall" check --baseline "$committed" --report "$table" --rel-tol 1e-9 --abs-tol 1e-9 \
      --ignore inputs --ignore "inputs[*"
    checked=$((checked + 1))
  done
done
[ "$checked" -gt 0 ] || { echo "FAIL: no committed profile under $src/results/paper" >&2; exit 1; }
echo "paper tables: $checked tables regenerate from the committed reports"
