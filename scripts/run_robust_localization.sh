#!/usr/bin/env bash
# The robust-localization runs (issue #25): RaLL(F_L1+L2), RaLL(F_L1+L2,L3) on the KF and
# MCL(F_L1+L2) on each sequence, by one rall binary, into RUNS/LABEL/<sequence>-<method>.
#   scripts/run_robust_localization.sh SEQ_ROOT RUNS LABEL RALL [FRAMES] [SEQUENCES...]
# SEQ_ROOT/<name> is built with build/bin/rall (the current simulator and its default
# route_clearance_m) when it has no sequence.json. FRAMES: A:B (default 0:1000, and the build
# renders those frames; "all" builds and tracks every frame). The default sequences are the ten
# that tracked before the issue. Runs whose report exists are kept (a rerun resumes); two run
# side by side at one torch thread each, fp32 (the same figures on every CPU; RALL_PRECISION=auto
# runs the default path instead, bf16 where the CPU has it, about twice as fast). RALL_JOBS_ONLY=1
# builds the sequences and writes RUNS/LABEL/jobs.txt without running it (to interleave the
# jobs of two binaries).
#   no regression:  run once with the binary of the issue's start, once with the current one,
#                   then scripts/robust_localization_table.py
set -euo pipefail
cd "$(dirname "$0")/.."
seq_root="${1:?SEQ_ROOT}"; runs="${2:?RUNS}"; label="${3:?LABEL}"; rall="${4:?RALL}"
frames="${5:-0:1000}"
shift $(($# < 5 ? $# : 5))
sequences=("$@")
[ ${#sequences[@]} -gt 0 ] || sequences=(oxford-sim-02 oxford-sim-03 oxford-sim-04 oxford-sim-05
  oxford-sim-06 dcc-sim-01 dcc-sim-02 dcc-sim-03 kaist-sim-02 riverside-sim-02)
l12=results/models/quick-l12/model.safetensors
l3=results/models/quick-l12-l3/model.safetensors
span=(--frames "$frames"); [ "$frames" = all ] && span=()
mkdir -p "$runs/$label" "$seq_root"
jobs="$runs/$label/jobs.txt"
: > "$jobs"
for s in "${sequences[@]}"; do
  if [ ! -f "$seq_root/$s/sequence.json" ]; then
    build/bin/rall dataset build "$s" --data ../shared/data/rall-official "${span[@]}" \
      --out "$seq_root/$s" --quiet
  fi
  for m in "l12-kf --filter kf --weights $l12" "l12-l3-kf --filter kf --weights $l3" \
           "l12-mcl --filter mcl --weights $l12"; do
    name="${m%% *}"; options="${m#* }"
    out="$runs/$label/$s-$name"
    [ -f "$out/report.json" ] && continue
    echo "$rall track --sequence $seq_root/$s ${span[*]} --out $out $options --threads 1 --precision ${RALL_PRECISION:-fp32} --resume --quiet > $out.log 2>&1" >> "$jobs"
  done
done
echo "$(wc -l < "$jobs") runs left in $jobs"
[ "${RALL_JOBS_ONLY:-0}" = 1 ] && exit 0
parallel --will-cite -j "${RALL_JOBS:-2}" < "$jobs"
