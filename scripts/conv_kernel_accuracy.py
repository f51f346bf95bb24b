#!/usr/bin/env python3
"""What a conv kernel changes in results, from paired runs that differ only in --conv-kernel
(scripts/run_conv_kernel_accuracy.sh): simulated tracking ATE and the real-radar table, libtorch
(the current default) against the candidate (onednn unless --candidate names another).

  scripts/conv_kernel_accuracy.py --tracks DIR --real-libtorch A/real_radar.json
                                  --real-onednn B/real_radar.json --out results/bench/conv_kernel_accuracy.json
  ... --candidate onednn_int8 --real-onednn C/real_radar.json --out results/bench/conv_kernel_accuracy_onednn_int8.json
"""
import argparse
import json
import os

from atomic_file import write_text_atomically
from bf16_accuracy import paired_report, real_rows, sha256


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tracks", required=True)
    ap.add_argument("--real-libtorch", required=True)
    ap.add_argument("--real-onednn", required=True, help="the candidate's table")
    ap.add_argument("--candidate", default="onednn", help="the candidate kernel's name")
    ap.add_argument("--real-fp32", nargs=2, metavar=("LIBTORCH", "ONEDNN"),
                    help="the same table at --precision fp32 by each kernel")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    titles = {"onednn": "The oneDNN U-Net kernel", "onednn_int8": "The int8 patch layer (onednn_int8)"}
    paired_report(args.tracks, ("libtorch", args.candidate), "conv_kernels",
                  (args.real_libtorch, args.real_onednn), args.out,
                  f"{titles.get(args.candidate, args.candidate)}: what it changes in results",
                  "--conv-kernel",
                  # dc0409b's binary recorded the int8 kernel under a longer name
                  also_recorded={"onednn_int8": ["onednn + int8 patch layer"]})
    if not args.real_fp32:
        return
    # At fp32 both kernels compute the same sums in another order: the change is rounding.
    with open(args.out) as f:
        report = json.load(f)
    with open(args.real_fp32[0]) as f:
        a = real_rows(json.load(f))
    with open(args.real_fp32[1]) as f:
        b = real_rows(json.load(f))
    worst = max(max(abs(b[k][0] / a[k][0] - 1), abs(b[k][1] / a[k][1] - 1)) for k in a if k in b)
    report["real_radar_table_fp32_max_relative_change"] = worst
    for path in args.real_fp32:
        report["provenance"]["inputs"][os.path.relpath(path)] = sha256(path)
    write_text_atomically(args.out, json.dumps(report, indent=2) + "\n")
    md_path = os.path.splitext(args.out)[0] + ".md"
    with open(md_path) as f:
        md = f.read()
    write_text_atomically(md_path, md + f"\nAt `--precision fp32` the real-radar table moves by at "
                          f"most {100 * worst:.4f} % (every row, both radars)" +
                          (": the kernels differ only in rounding; the changes above are bf16's.\n"
                           if args.candidate == "onednn" else ".\n"))


if __name__ == "__main__":
    main()
