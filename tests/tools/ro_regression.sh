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
