"""Kidnapping runs (`rall track --kidnap-frame F --kidnap DX DY DTHETA`, issue #25): per run the
jump, when the track was back within 1 m to stay for 30 frames (or the run's end), the
recoveries (accepted or declined, with the confirming search's offset) and the ATE. The jump is
read from the report's provenance command.
  python3 scripts/kidnap_table.py RUN... --out PREFIX   (PREFIX.json, PREFIX.md)"""
import argparse
import csv
import json
import os
import shlex
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_file import write_text_atomically  # noqa: E402

BACK_M = 1.0
STAY_FRAMES = 30


def kidnap_of(command):
    words = shlex.split(command)
    frame = int(words[words.index("--kidnap-frame") + 1])
    jump = [float(v) for v in words[words.index("--kidnap") + 1:][:3]] \
        if "--kidnap" in words else [15.0, 0.0, 10.0]
    return frame, jump


def figures(run):
    with open(os.path.join(run, "report.json")) as f:
        r = json.load(f)
    frame, jump = kidnap_of(r["provenance"]["command"])
    with open(os.path.join(run, "errors.csv")) as f:
        err = {int(x["frame"]): float(x["trans_error_m"]) for x in csv.DictReader(f)}
    last = max(err)
    back = next((f for f in range(frame, last + 1)
                 if all(err[g] < BACK_M for g in range(f, min(f + STAY_FRAMES, last + 1)))), None)
    events = [e for e in r["recovery"]["events"] if e["frame"] >= frame]
    return {"run": os.path.basename(os.path.normpath(run)), "method": r["method"]["label"],
            "kidnap_frame": frame, "kidnap_m_m_deg": jump,
            "frames_to_back_within_1m": None if back is None else back - frame,
            "recoveries": [{"frame": e["frame"], "accepted": e["accepted"],
                            "searches": e.get("searches", 1),
                            "confirm_offset_m": e.get("confirm_offset_m"),
                            "confirm_offset_deg": e.get("confirm_offset_deg")} for e in events],
            "trans_rmse_m": r["ate"]["trans_rmse_m"], "diverged": r["diverged"],
            "git_commit": r["provenance"]["git_commit"][:7], "radar_source": r["radar_source"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    rows = [figures(run) for run in args.runs]
    write_text_atomically(args.out + ".json", json.dumps({"rows": rows}, indent=2) + "\n")
    md = ["| run | method | kidnap (m, m, °) at frame | back within 1 m after [frames] | "
          "recoveries after it: frame, accepted, confirm offset (m / °) | ATE RMSE [m] | diverged | rall |",
          "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        rec = "; ".join(f"{e['frame']} {'yes' if e['accepted'] else 'no'}"
                        + (f" {e['confirm_offset_m']:.1f} / {e['confirm_offset_deg']:.1f}"
                           if e["searches"] == 2 else " (1 search)") for e in r["recoveries"])
        back = r["frames_to_back_within_1m"]
        md.append(f"| {r['run']} | {r['method']} | {', '.join(f'{v:g}' for v in r['kidnap_m_m_deg'])}"
                  f" at {r['kidnap_frame']} | {'never' if back is None else back} | {rec} | "
                  f"{r['trans_rmse_m']:.3f} | {'yes' if r['diverged'] else 'no'} | {r['git_commit']} |")
    md.append("")
    write_text_atomically(args.out + ".md", "\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    main()
