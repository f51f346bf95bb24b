#!/usr/bin/env python3
"""The stage-l3 variants table: for each `rall track` run folder under RUNS (report.json and
cov.txt), the ATE, the filter's mean standard deviation per axis (mean over frames of the square
roots of cov.txt's diagonal) and NEES, as markdown.

    scripts/l3_variants_table.py RUNS [--reference NAME] [--json OUT.json] > table.md

With --reference (the run of the l12 model), each other run is checked against issue #26's rule
for L3: NEES closer to 3 than the reference's and translation RMSE no worse (within 1 %). The
variant kept is, among those that meet the rule, the one of least translation RMSE (the tables'
measure); none is kept when none meets it. --json writes the rows, the verdicts and the kept
variant as JSON (atomically).
"""
import argparse
import json
import math
import pathlib
import sys

from atomic_file import write_text_atomically

NEES_TARGET = 3.0  # the expectation of a chi-square with 3 degrees of freedom (x, y, heading)
RMSE_SLACK = 0.01  # "no worse": within 1 % of the reference's translation RMSE


def mean_sigma(cov_path):
    rows = [
        [float(v) for v in line.split()]
        for line in cov_path.read_text().splitlines()
        if line.strip() and not line.startswith("#")
    ]
    if not rows or any(len(r) != 9 for r in rows):
        sys.exit(f"{cov_path}: expected lines of 9 numbers (a row-major 3x3 covariance)")
    n = len(rows)
    return [sum(math.sqrt(r[k]) for r in rows) / n for k in (0, 4, 8)]


def read_run(folder):
    report = json.loads((folder / "report.json").read_text())
    sx, sy, st = mean_sigma(folder / "cov.txt")
    ate = report["ate"]
    return {
        "run": folder.name,
        "weights": pathlib.Path(report["method"]["weights"]).parent.name,
        "frame_range": report.get("frame_range"),
        "trans_rmse_m": ate["trans_rmse_m"],
        "rot_rmse_deg": ate["rot_rmse_deg"],
        "trans_median_m": ate["trans_median_m"],
        "rot_median_deg": ate["rot_median_deg"],
        "mean_sigma_x_m": sx,
        "mean_sigma_y_m": sy,
        "mean_sigma_theta_deg": math.degrees(st),
        "nees_mean": report["nees"]["mean"],
        "diverged": report.get("diverged", False),
        "radar_source": report.get("radar_source", "simulated"),
        "git_commit": report.get("provenance", {}).get("git_commit"),
    }


def judge(row, reference):
    closer = abs(row["nees_mean"] - NEES_TARGET) < abs(reference["nees_mean"] - NEES_TARGET)
    no_worse = row["trans_rmse_m"] <= reference["trans_rmse_m"] * (1 + RMSE_SLACK)
    row["nees_closer_to_3_than_reference"] = closer
    row["trans_rmse_no_worse_than_reference"] = no_worse
    row["meets_rule"] = closer and no_worse and not row["diverged"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", type=pathlib.Path)
    parser.add_argument("--reference", help="run folder name of the l12 model")
    parser.add_argument("--json", type=pathlib.Path, help="also write the rows as JSON")
    args = parser.parse_args()
    rows = [read_run(p) for p in sorted(args.runs.iterdir()) if (p / "report.json").is_file()]
    if not rows:
        sys.exit(f"{args.runs}: no run folders with report.json")
    reference = None
    if args.reference:
        reference = next((r for r in rows if r["run"] == args.reference), None)
        if reference is None:
            sys.exit(f"{args.runs}: no run {args.reference} (the --reference)")
        for r in rows:
            if r is not reference:
                judge(r, reference)
    rule = " | NEES nearer 3, RMSE no worse" if reference else ""
    print(f"| run | weights | ATE RMSE (m / °) | median (m / °) | mean σ x / y (m), θ (°) | NEES{rule} |")
    print("|---|---|---|---|---|---:" + ("|---" if reference else "") + "|")
    for r in rows:
        verdict = ""
        if reference:
            verdict = " | reference" if r is reference else (
                " | " + ("yes" if r["meets_rule"] else "no") +
                f" ({'nearer' if r['nees_closer_to_3_than_reference'] else 'farther'}, "
                f"{'no worse' if r['trans_rmse_no_worse_than_reference'] else 'worse'})")
        print(
            f"| {r['run']} | {r['weights']} | {r['trans_rmse_m']:.3f} / {r['rot_rmse_deg']:.3f} "
            f"| {r['trans_median_m']:.3f} / {r['rot_median_deg']:.3f} "
            f"| {r['mean_sigma_x_m']:.3f} / {r['mean_sigma_y_m']:.3f}, "
            f"{r['mean_sigma_theta_deg']:.3f} | {r['nees_mean']:.2f}{verdict} |"
        )
    kept = None
    if reference:
        meeting = [r for r in rows if r is not reference and r["meets_rule"]]
        kept = min(meeting, key=lambda r: r["trans_rmse_m"])["run"] if meeting else None
        print()
        print(f"Kept: {kept} (meets the rule at the least RMSE)." if kept else
              "Kept: none (no variant meets the rule).")
    ranges = sorted({f"{r['frame_range'][0]}:{r['frame_range'][1]}" for r in rows
                     if r["frame_range"] is not None})
    frames = f"frames {', '.join(ranges)}" if ranges else "first 1000 frames"
    print()
    print(f"Generated by scripts/l3_variants_table.py from the runs in {args.runs}; "
          f"{rows[0]['radar_source']} radar, {frames}, the KF with the named model.")
    if args.json:
        doc = {"runs_dir": str(args.runs), "reference": args.reference, "nees_target": NEES_TARGET,
               "rmse_slack_fraction": RMSE_SLACK, "kept": kept, "rows": rows}
        write_text_atomically(args.json, json.dumps(doc, indent=1) + "\n")


if __name__ == "__main__":
    main()
