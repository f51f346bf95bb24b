#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, torch-free libraries only), seeds each
# corpus from the real fixtures and runs every target:
#   scripts/run_fuzz.sh OUT [RUNS_PER_TARGET | SECONDS_PER_TARGET s] [DATA]
# e.g. `scripts/run_fuzz.sh out/fuzz 1000000` (the issue's bar) or `... out/fuzz 10s` (CI).
# Writes OUT/fuzz_stats.json (executions, coverage, features, corpus size, findings per
# target); a crash, leak, timeout or sanitizer report is saved under OUT/artifacts and makes
# the script exit 1. The build folder is OUT/build (kept between runs). RALL_FUZZ_TARGETS
# (e.g. "trajectory json_files") runs only those.
set -euo pipefail
out="${1:?OUT}"; budget="${2:-10s}"; data="${3:-$(dirname "$0")/../../shared/data}"
src="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$out"; out="$(cd "$out" && pwd)"
[ -d "$data" ] || { echo "run_fuzz: reference data not found at $data" >&2; exit 2; }
data="$(cd "$data" && pwd)"

CC=clang CXX=clang++ cmake -S "$src" -B "$out/build" -DRALL_FUZZ=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$out/configure.log"
cmake --build "$out/build" -j"${RALL_JOBS:-$(nproc)}" > "$out/build.log"
bin="$out/build/bin"

# Seeds: small real files and pieces of the large ones.
corpus="$out/corpus"; rm -rf "$corpus"; mkdir -p "$corpus"/{trajectory,radar_png,mulran_csv,json_files,tensor_files}
head -30 "$data/cfear-eval-sample/oxford-job2/gt.txt" > "$corpus/trajectory/kitti.txt"
head -30 "$data/rall-official/gt_poses/RobotCar/pose_xy_02.txt" > "$corpus/trajectory/rall.txt"
head -30 "$data/rall-official/odom/MulRan/DCC02_odom.txt" > "$corpus/trajectory/steps.txt"
printf '1547131046.353776 0 0 0 0 0 0 1\n1547131046.6 2.2 0.05 0 0 0 0.005 0.99998\n' > "$corpus/trajectory/tum.txt"
printf '1547131046353776 1\n1547131046606586 1\n' > "$corpus/trajectory/stamps.txt"
"$bin/fuzz_make_seeds" "$corpus/radar_png" "$corpus/json_files"
real_csv=$(ls "$data"/mulran-sample/ray/*.csv | head -1)
head -c 2000 "$real_csv" > "$corpus/mulran_csv/real_prefix.csv"
for a in 0 1 2 3; do echo "156471897591163841$a,$(( a * 90 )).0,$(( a * 1400 )),7,1,2,3,40,250,0"; done > "$corpus/mulran_csv/small.csv"
cp "$src"/results/paper/short/runs/sequences/oxford-sim-02/sequence.json "$corpus/json_files/sequence.json"
cp "$src"/results/paper/short/runs/sequences/oxford-sim-02/map.json "$corpus/json_files/map.json"
cp "$src"/results/models/quick-l12/config.json "$corpus/json_files/model_config.json"
head -c 4096 "$src"/results/models/quick-l12/model.safetensors > "$corpus/tensor_files/head.safetensors"
head -c 600 "$data/rall-official/golden/mask.npy" > "$corpus/tensor_files/mask_head.npy"
# Inputs of fixed findings are replayed first (tests/fuzz/regressions/<target>/).
for d in "$src"/tests/fuzz/regressions/*/; do
  [ -d "$d" ] && cp "$d"* "$corpus/$(basename "$d")/"
done

case "$budget" in
  *s) limit=(-max_total_time="${budget%s}") ;;
  *) limit=(-runs="$budget") ;;
esac
# Findings are this run's: an earlier run's artifacts would count again.
rm -rf "$out/artifacts"; mkdir -p "$out/artifacts" "$out/logs"
# The targets write each input to a scratch file: on tmpfs that is 4x faster than on disk. A
# smaller ASan quarantine and allocation context halve the time of the readers' allocations.
[ -d /dev/shm ] && [ -w /dev/shm ] && export TMPDIR=/dev/shm
export ASAN_OPTIONS="${ASAN_OPTIONS:-quarantine_size_mb=8:malloc_context_size=2}"
status=0
echo "{" > "$out/fuzz_stats.json.tmp"
first=1
for target in ${RALL_FUZZ_TARGETS:-trajectory radar_png mulran_csv json_files tensor_files}; do
  log="$out/logs/$target.log"
  set +e
  (cd "$out" && "$bin/fuzz_$target" "${limit[@]}" -max_len=20000 -timeout=10 -rss_limit_mb=2048 \
     -print_final_stats=1 -artifact_prefix="$out/artifacts/$target-" "$corpus/$target") > "$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | awk '{print $2}' | tail -1)
  cov=$(grep -Eo 'cov: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  ft=$(grep -Eo 'ft: [0-9]+' "$log" | tail -1 | awk '{print $2}')
  findings=$(find "$out/artifacts" -name "$target-*" | wc -l)
  [ "$rc" -eq 0 ] && [ "$findings" -eq 0 ] || status=1
  [ "$first" -eq 1 ] || echo "," >> "$out/fuzz_stats.json.tmp"
  first=0
  printf '  "%s": {"executions": %s, "coverage_edges": %s, "features": %s, "corpus_files": %s, "findings": %s, "exit_code": %s}' \
    "$target" "${runs:-0}" "${cov:-0}" "${ft:-0}" "$(ls "$corpus/$target" | wc -l)" "$findings" "$rc" >> "$out/fuzz_stats.json.tmp"
  echo "fuzz_$target: ${runs:-0} executions, coverage ${cov:-0}, findings $findings (exit $rc)"
done
printf '\n}\n' >> "$out/fuzz_stats.json.tmp"
mv "$out/fuzz_stats.json.tmp" "$out/fuzz_stats.json"
exit "$status"
