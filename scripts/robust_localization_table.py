"""The robust-localization comparison (issue #25): `rall track` runs of the same sequences and
methods by two binaries (RUNS/BEFORE, RUNS/AFTER, from scripts/run_robust_localization.sh),
each run's ATE RMSE before and after with their ratio, divergence, fractions of frames within
1/2/4 m, recoveries and false trips (a recovery declared while the error was under 2 m) per 1000
frames, and the mean NEES over frames within 4 m.
  python3 scripts/robust_localization_table.py RUNS BEFORE AFTER --out PREFIX [--full-length]
writes PREFIX.json and PREFIX.md. --full-length (the issue's four failing runs): the ratio only
where both runs cover the same frames (the runs before the issue covered the first 1000 frames
of three of them), and each run against the issue's bar: RaLL on the KF no divergence, >= 99 %
of frames within 2 m, RMSE <= 0.6 m; MCL no divergence, RMSE <= 1.0 m."""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_file import write_text_atomically  # noqa: E402

METHODS = {"l12-kf": "RaLL(F_L1+L2)", "l12-l3-kf": "RaLL(F_L1+L2,L3)", "l12-mcl": "MCL(F_L1+L2)"}


def run_figures(path):
    report_path = os.path.join(path, "report.json")
    if not os.path.exists(report_path):
        return None
    with open(report_path) as f:
        r = json.load(f)
    frames = r["frame_range"][1] - r["frame_range"][0]
    recovery = r.get("recovery", {})
    events = recovery.get("events")
    # A false trip: declared lost under 2 m. Recounted, since reports before 2026-12-24 06:40
    # took the error of a recovery searching on its declared frame after the search (the
    # estimate it had replaced). Those that moved the filter are the harmful ones (a recovery
    # can decline since 2026-12-24 09:00; before, every search moved the filter).
    def tripped(e):
        return (e["error_before_m"] if e["declared_frame"] == e["frame"]
                else e["error_declared_m"]) < 2.0

    false_trips = jumps = declined = None  # a report from before the issue: no events
    if events is not None:
        false_trips = sum(tripped(e) for e in events)
        jumps = sum(tripped(e) and e.get("accepted", True) for e in events)
        declined = sum(not e.get("accepted", True) for e in events)
    nees = r.get("nees") or {}
    ate = r["ate"]
    return {"frames": frames,
            "trans_rmse_m": ate["trans_rmse_m"],
            "rot_rmse_deg": ate["rot_rmse_deg"],
            "diverged": r["diverged"],
            "fraction_within_1m": ate.get("fraction_within_1m"),
            "fraction_within_2m": ate.get("fraction_within_2m"),
            "fraction_within_4m": ate.get("fraction_within_4m"),
            "recoveries": len(recovery.get("frames", [])),
            "recoveries_declined": declined,
            "false_trips_that_moved_the_filter": jumps,
            "false_trips": false_trips,
            "false_trips_per_1000_frames":
                None if false_trips is None else 1000.0 * false_trips / frames,
            "nees_mean": nees.get("mean"),
            "nees_mean_tracked": nees.get("mean_tracked"),
            "git_commit": r["provenance"]["git_commit"]}


def meets_bar(method, f):
    if method == "l12-mcl":
        return not f["diverged"] and f["trans_rmse_m"] <= 1.0
    return (not f["diverged"] and (f["fraction_within_2m"] or 0) >= 0.99
            and f["trans_rmse_m"] <= 0.6)


def fmt(v, digits=3):
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        return f"{v:.{digits}f}" if math.isfinite(v) else str(v)
    return str(v)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    p.add_argument("runs")
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--out", required=True)
    p.add_argument("--full-length", action="store_true")
    a = p.parse_args()
    rows = []
    names = sorted(d for d in os.listdir(os.path.join(a.runs, a.after))
                   if os.path.isdir(os.path.join(a.runs, a.after, d)))
    for name in names:
        method = next((m for m in METHODS if name.endswith("-" + m)), None)
        if method is None:
            continue
        sequence = name[: -len(method) - 1]
        after = run_figures(os.path.join(a.runs, a.after, name))
        before = run_figures(os.path.join(a.runs, a.before, name))
        if after is None:
            continue
        ratio = None
        same_frames = before is not None and before["frames"] == after["frames"]
        if before is not None and before["trans_rmse_m"] > 0 and (same_frames or not a.full_length):
            ratio = after["trans_rmse_m"] / before["trans_rmse_m"]
        row = {"sequence": sequence, "method": METHODS[method], "before": before,
               "after": after, "rmse_ratio": ratio,
               "within_plus_5_percent": ratio is not None and ratio <= 1.05}
        if a.full_length:
            row["meets_bar"] = meets_bar(method, after)
        rows.append(row)
    frames_after = sum(r["after"]["frames"] for r in rows)
    trips_after = sum(r["after"]["false_trips"] or 0 for r in rows)
    summary = {"runs": len(rows),
               "runs_compared": sum(r["rmse_ratio"] is not None for r in rows),
               "runs_within_plus_5_percent": sum(r["within_plus_5_percent"] for r in rows),
               "diverged_after": sum(r["after"]["diverged"] for r in rows),
               "false_trips_after": trips_after,
               "false_trips_that_moved_the_filter_after":
                   sum(r["after"]["false_trips_that_moved_the_filter"] or 0 for r in rows),
               "false_trips_per_1000_frames_after":
                   1000.0 * trips_after / frames_after if frames_after else None,
               "max_false_trips_per_1000_frames_of_a_run_after":
                   max((r["after"]["false_trips_per_1000_frames"] or 0 for r in rows), default=None)}
    if a.full_length:
        summary["runs_meeting_bar"] = sum(r["meets_bar"] for r in rows)
    out = {"runs_dir": a.runs, "before": a.before, "after": a.after, "summary": summary,
           "rows": rows, "radar_source": "simulated"}
    write_text_atomically(a.out + ".json", json.dumps(out, indent=2) + "\n")
    def commits(side):
        counts = {}
        for r in rows:
            if r[side]:
                c = r[side]["git_commit"][:7]
                counts[c] = counts.get(c, 0) + 1
        return ", ".join(f"{c} ({n} runs)" for c, n in sorted(counts.items())) or "–"

    md = ["# Robust localization: the tracker before and after (simulated radar)", "",
          f"Generated by scripts/robust_localization_table.py from {a.runs}: `{a.before}` "
          f"(rall at {commits('before')}) against `{a.after}` (rall at {commits('after')}). "
          "Simulated radar, not the datasets'. A false trip is a recovery declared while the "
          "error was under 2 m (declined: its search did not move the filter); NEES over frames "
          "within 4 m of GT.", "",
          "| sequence | method | " + ("frames before / after | " if a.full_length else "") +
          "RMSE before [m] | RMSE after [m] | ratio | diverged before / after "
          "| within 2 m after | recoveries after (declined) | false trips / 1000 frames (moved the filter) | NEES tracked |" +
          (" meets the bar |" if a.full_length else ""),
          "|---|---|" + ("---|" if a.full_length else "") + "---|---|---|---|---|---|---|---|" +
          ("---|" if a.full_length else "")]
    for r in rows:
        b, f = r["before"], r["after"]
        frames = f"{fmt(b and b['frames'])} / {f['frames']} | " if a.full_length else ""
        bar = f" {fmt(r['meets_bar'])} |" if a.full_length else ""
        md.append(f"| {r['sequence']} | {r['method']} | {frames}{fmt(b and b['trans_rmse_m'])} | "
                  f"{fmt(f['trans_rmse_m'])} | {fmt(r['rmse_ratio'])} | "
                  f"{fmt(b and b['diverged'])} / {fmt(f['diverged'])} | "
                  f"{fmt(f['fraction_within_2m'])} | {f['recoveries']} ({fmt(f['recoveries_declined'])}) | "
                  f"{fmt(f['false_trips_per_1000_frames'], 2)} "
                  f"({fmt(f['false_trips_that_moved_the_filter'])}) | {fmt(f['nees_mean_tracked'], 2)} |"
                  + bar)
    md += ["", "Summary: " + ", ".join(f"{k} {fmt(v, 2)}" for k, v in summary.items()), ""]
    write_text_atomically(a.out + ".md", "\n".join(md))
    print(f"{a.out}.md: " + md[-2])


if __name__ == "__main__":
    main()
