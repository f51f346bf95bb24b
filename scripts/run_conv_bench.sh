#!/usr/bin/env bash
# The conv-kernel records of results/bench/ (issue #27), on an otherwise idle machine:
#   conv_layers.{json,md}     every conv layer of the quick and paper models, each kernel beside
#                             LibTorch (BM_ConvLayer, scripts/conv_layer_table.py)
#   conv_kernels.{json,md}    whole U-Nets and measurement models per kernel and thread count
#                             (BM_UNet, BM_UNetKernel, BM_MeasurementModel*, the roofline),
#                             medians of 3 repetitions, ratios within the one run
#   scripts/run_conv_bench.sh [OUT_DIR=results/bench] [RALL_BENCH=build/bin/rall_bench]
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-results/bench}"; bench="${2:-build/bin/rall_bench}"
mkdir -p "$out"
"$bench" --benchmark_filter='BM_ConvLayer' --benchmark_out_format=json \
  --benchmark_out="$out/conv_layers_record.json" > /dev/null
python3 scripts/bench_table.py --conv-layers "$out/conv_layers_record.json" --out "$out/conv_layers"
"$bench" --benchmark_filter='BM_UNet|BM_MeasurementModel|BM_Roofline_Conv' \
  --benchmark_repetitions=3 --benchmark_report_aggregates_only=true --benchmark_out_format=json \
  --benchmark_out="$out/conv_kernels.json" > /dev/null
python3 scripts/bench_table.py "$out/conv_kernels.json" --out "$out/conv_kernels.md"
echo "wrote $out/conv_layers.{json,md} and $out/conv_kernels.{json,md}"
