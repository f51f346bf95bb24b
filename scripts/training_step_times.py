#!/usr/bin/env python3
"""results/bench/training_steps.json: the median seconds per step of `rall train` runs (their
log.jsonl's step_s), with each run's stage and threads. Runs under results/models/ are the
committed ones (trained by earlier binaries, beside other jobs); the others were run by this
build/bin/rall, whose commit the record names.

  scripts/training_step_times.py RUN_DIR... --command CMD --out OUT.json
"""
import argparse
import json
import os
import statistics
import subprocess

from atomic_file import write_text_atomically


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--command", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    version = subprocess.run(["build/bin/rall", "--version"], capture_output=True, text=True).stdout
    rows = []
    for run in args.runs:
        with open(os.path.join(run, "training.json")) as f:
            options = json.load(f)["options"]
        with open(os.path.join(run, "log.jsonl")) as f:
            steps = [json.loads(line)["step_s"] for line in f if '"step_s"' in line]
        committed = os.path.abspath(run).startswith(os.path.abspath("results/models"))
        rows.append({"run": os.path.relpath(run) if committed else os.path.basename(run.rstrip("/")),
                     "binary": "committed record, earlier binary" if committed else version.strip(),
                     "stage": options.get("stage"),
                     "threads": options.get("threads"), "steps": len(steps),
                     "median_step_s": statistics.median(steps), "first_step_s": steps[0],
                     "max_step_s": max(steps)})
    record = {"command": args.command, "runs": rows,
              "radar_source": "simulated"}
    write_text_atomically(args.out, json.dumps(record, indent=2) + "\n")


if __name__ == "__main__":
    main()
