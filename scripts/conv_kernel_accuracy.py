#!/usr/bin/env python3
"""What the oneDNN U-Net kernel changes in results, from paired runs that differ only in
--conv-kernel (scripts/run_conv_kernel_accuracy.sh): simulated tracking ATE and the real-radar
table, libtorch against onednn.

  scripts/conv_kernel_accuracy.py --tracks DIR --real-libtorch A/real_radar.json
                                  --real-onednn B/real_radar.json --out results/bench/conv_kernel_accuracy.json
"""
import argparse

from bf16_accuracy import paired_report


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tracks", required=True)
    ap.add_argument("--real-libtorch", required=True)
    ap.add_argument("--real-onednn", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    paired_report(args.tracks, ("libtorch", "onednn"), "conv_kernels",
                  (args.real_libtorch, args.real_onednn), args.out,
                  "The oneDNN U-Net kernel: what it changes in results", "--conv-kernel")


if __name__ == "__main__":
    main()
