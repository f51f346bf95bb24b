#!/usr/bin/env python3
"""The real-radar ablation table: for each arm (a `rall train` folder under ARMS with
training.json and log.jsonl), its change, its simulated validation error at the start and the
end, and its real and simulated offset errors on the RobotCar sample and the MulRan frame, read
from the `rall table real` reports given after ARMS (rows matched by the arm's folder name).

    scripts/real_radar_ablation_table.py results/real_radar/ablation REPORT.json [...] > table.md
"""
import json
import pathlib
import sys


def validation(log_path):
    entries = [json.loads(line) for line in log_path.read_text().splitlines() if line.strip()]
    vals = [e for e in entries if "val_error" in e]
    if not vals:
        sys.exit(f"{log_path}: no validation lines")
    return vals[0]["val_error"], vals[-1]["val_error"], vals[-1]["step"]


def change_of(training):
    o = training["options"]
    parts = []
    if o.get("augmentation", "none") != "none":
        parts.append(f"augment {o['augmentation']}")
    if o.get("radar_lr_scale", 1.0) != 1.0:
        parts.append(f"radar lr x{o['radar_lr_scale']}")
    return parts


def rows_by_method(reports):
    out = {}
    for path in reports:
        report = json.loads(pathlib.Path(path).read_text())
        for block in report["blocks"]:
            for place in block["places"]:
                for row in place["rows"]:
                    out[(place["name"], row["method"])] = row
    return out


def cell(row, source):
    s = row[source]
    return f"{s['mean_abs_y_m']:.2f} / {s['mean_abs_theta_deg']:.2f}"


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    arms = pathlib.Path(sys.argv[1])
    rows = rows_by_method(sys.argv[2:])
    print("| arm | change | scan filter | init | sim validation, start → end (step) | "
          "RobotCar real y / θ | RobotCar sim y / θ | MulRan real y / θ | MulRan sim y / θ |")
    print("|---|---|---|---|---|---|---|---|---|")
    for arm in sorted(p for p in arms.iterdir() if (p / "training.json").exists()):
        training = json.loads((arm / "training.json").read_text())
        config = json.loads((arm / "config.json").read_text())
        start, end, step = validation(arm / "log.jsonl")
        w = pathlib.Path(training["init_weights"])
        init = (w.parent.name if w.name in ("model.safetensors", "best.safetensors") else w.stem) \
            if training["init_weights"] else "random"
        filt = config.get("scan_filter", "none")
        cells = []
        for place in ("robotcar-sample", "mulran-sample"):
            row = rows.get((place, arm.name))
            cells += [cell(row, "real"), cell(row, "simulated")] if row else ["–", "–"]
        print(f"| {arm.name} | {', '.join(change_of(training)) or '–'} | {filt} | {init} | "
              f"{start:.3f} → {end:.3f} ({step}) | " + " | ".join(cells) + " |")
    for method in ("quick-l12", "MAD", "zero prediction"):
        cells = []
        for place in ("robotcar-sample", "mulran-sample"):
            row = rows.get((place, method))
            cells += [cell(row, "real"), cell(row, "simulated")] if row else ["–", "–"]
        print(f"| {method} (reference) | | | | | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
