#!/usr/bin/env python3
"""Commit a finished `rall train` run as a default model (issue #26): copies RUN's records and
weights into DEST and makes every path in them relative to the repository root.

    scripts/promote_model.py RUN DEST [--best] [--init-now PATH]

- config.json, training.json, log.jsonl, train_report.json and loss_curve.png are copied;
  model.safetensors is the run's last weights, or with --best its best-validation ones
  (best.safetensors, train_report.json's best_step), recorded as "weights" in train_report.json.
- training.json's init_weights, when it names a run folder that was promoted too, becomes that
  folder's committed path (--init-now PATH, checked to hold the same bytes).
- train_report.json's model becomes DEST/model.safetensors; its provenance command keeps its
  arguments (relative already) and names the binary `rall` instead of the copy's absolute path;
  "promoted_from" keeps where the run was.
Exit 2 with a message naming the file when something is missing or inconsistent.
"""
import argparse
import hashlib
import json
import pathlib
import shutil
import sys

from atomic_file import write_text_atomically

RECORDS = ["config.json", "training.json", "log.jsonl", "train_report.json", "loss_curve.png"]


def fail(message):
    print(f"promote_model: {message}", file=sys.stderr)
    sys.exit(2)


def sha256(path):
    return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=pathlib.Path)
    ap.add_argument("dest", type=pathlib.Path)
    ap.add_argument("--best", action="store_true", help="commit best.safetensors as the model")
    ap.add_argument("--init-now", type=pathlib.Path,
                    help="the committed copy of training.json's init_weights")
    args = ap.parse_args()
    for name in RECORDS:
        if not (args.run / name).is_file():
            fail(f"{args.run / name}: missing (is the run finished?)")
    weights = args.run / ("best.safetensors" if args.best else "model.safetensors")
    if not weights.is_file():
        fail(f"{weights}: missing")
    if args.dest.resolve().is_relative_to(pathlib.Path.cwd()) is False:
        fail(f"{args.dest}: not inside the repository (run from its root)")
    args.dest.mkdir(parents=True, exist_ok=True)
    for name in RECORDS:
        shutil.copyfile(args.run / name, args.dest / name)
    shutil.copyfile(weights, args.dest / "model.safetensors")

    training = json.loads((args.dest / "training.json").read_text())
    init = training.get("init_weights", "")
    if init:
        if not args.init_now:
            fail(f"{args.run / 'training.json'}: init_weights {init}; pass --init-now with its "
                 "committed copy")
        if not pathlib.Path(init).is_file() or sha256(init) != sha256(args.init_now):
            fail(f"{args.init_now}: not the same bytes as {init}")
        training["init_weights"] = str(args.init_now)
        training["init_weights_trained_as"] = init
        write_text_atomically(args.dest / "training.json", json.dumps(training, indent=2) + "\n")

    report = json.loads((args.dest / "train_report.json").read_text())
    report["model"] = str(args.dest / "model.safetensors")
    report["weights"] = (f"best validation (step {report.get('best_step')})" if args.best
                         else f"last step ({report.get('steps_done')})")
    report["promoted_from"] = str(args.run)
    command = report.get("provenance", {}).get("command", "")
    if command.startswith("/"):
        report["provenance"]["command"] = "rall " + command.split(" ", 1)[1]
    write_text_atomically(args.dest / "train_report.json", json.dumps(report, indent=2) + "\n")
    print(f"promote_model: {args.run} -> {args.dest} ({report['weights']})")


if __name__ == "__main__":
    main()
