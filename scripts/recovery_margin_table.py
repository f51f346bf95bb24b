"""Chooses the recovery margin (rall track --recovery-min-gain, issue #25) from the probes of
scripts/run_recovery_margin.sh: `rall search` reports on oxford-sim-01, each sample with the
search's best embedding distance and that of the sub-volume centred on the prior.

A recovery with gain g moves the filter when best <= (1 - g) * prior's. Per sample:
  relocalisation  a far prior (truth outside the prior's sub-volume) and the search found the
                  truth (within 2 m): moving is right, declining leaves the filter lost;
  false jump      a near prior (within 1 m, 2 deg: a recovery declared on track) and the search
                  found a pose 2 m or more from the truth: moving loses the track;
  neutral         the rest (the prior's own sub-volume won, or a far prior the search missed:
                  the filter stays wrong either way).
Over both models' samples: where every relocalisation's ratio is below every false jump's, the
gain puts the threshold in the middle of that gap (1 - the mean of the largest relocalisation
ratio and the smallest false-jump ratio, rounded to 0.005); otherwise the gain of the grid with
the fewest wrong decisions (relocalisations declined plus false jumps taken).

The confirming search's tolerance (pose_tracker.hpp, confirm_radius_m / confirm_deg): two searches
that both found the truth differ by at most the sum of their errors, so twice the 95th
percentile of one search's error over the far probes that found the right place (within 5 m:
inside the true sub-volume), rounded up to 0.5 m / 0.5 deg.
  python3 scripts/recovery_margin_table.py PROBES --out PREFIX   (PREFIX.json, PREFIX.md)"""
import argparse
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from atomic_file import write_text_atomically  # noqa: E402

GAINS = [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.08, 0.1, 0.15, 0.2, 0.25, 0.3]
FOUND_BOUND_M = 2.0


def classify(report):
    """Yields (kind, ratio, found error m) per sample of one `rall search` report."""
    half_span_m = report["config"]["offset_steps"] * (
        2 * report["config"]["offset_range_m"] / (report["config"]["offset_steps"] - 1)) / 2
    half_span_deg = report["config"]["offset_steps"] * (
        2 * report["config"]["offset_range_deg"] / (report["config"]["offset_steps"] - 1)) / 2
    for s in report["samples"]:
        t, f = s["truth_offset"], s["found_offset"]
        error_m = math.hypot(f[0] - t[0], f[1] - t[1])
        ratio = s["embedding_distance"] / s["prior_embedding_distance"]
        outside = (abs(t[0]) > half_span_m or abs(t[1]) > half_span_m
                   or abs(t[2]) > half_span_deg)
        if outside and error_m < FOUND_BOUND_M:
            kind = "relocalisation"
        elif not outside and report["offset_range_m"] <= 1.0 and error_m >= FOUND_BOUND_M:
            kind = "false_jump"
        else:
            kind = "neutral"
        yield kind, ratio, error_m


def sweep(samples):
    rows = []
    for g in GAINS:
        moved = lambda r: r <= (1.0 - g)  # noqa: E731
        reloc = [r for k, r, _ in samples if k == "relocalisation"]
        jumps = [r for k, r, _ in samples if k == "false_jump"]
        rows.append({"gain": g,
                     "relocalisations_kept": sum(moved(r) for r in reloc),
                     "relocalisations": len(reloc),
                     "false_jumps_taken": sum(moved(r) for r in jumps),
                     "false_jumps": len(jumps)})
    return rows


def choose(samples, rows):
    reloc = [r for k, r, _ in samples if k == "relocalisation"]
    jumps = [r for k, r, _ in samples if k == "false_jump"]
    if reloc and jumps and max(reloc) < min(jumps):
        return round(round((1.0 - 0.5 * (max(reloc) + min(jumps))) / 0.005) * 0.005, 3)
    return min(rows, key=lambda row: (row["relocalisations"] - row["relocalisations_kept"]
                                      + row["false_jumps_taken"]))["gain"]


def search_errors(reports):
    """Translation [m] and heading [deg] errors of the far probes' searches that found the right
    place (within 5 m of the truth)."""
    out = []
    for report in reports:
        if report["offset_range_m"] <= 1.0:
            continue
        for s in report["samples"]:
            t, f = s["truth_offset"], s["found_offset"]
            error_m = math.hypot(f[0] - t[0], f[1] - t[1])
            if error_m < 5.0:
                out.append((error_m, abs((f[2] - t[2] + 180.0) % 360.0 - 180.0)))
    return out


def tolerance(values):
    values = sorted(values)
    p95 = values[min(len(values) - 1, int(0.95 * len(values)))]
    return p95, math.ceil(2.0 * p95 / 0.5) * 0.5


def fmt(ratio):
    return "none" if ratio is None else f"{ratio:.3f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("probes")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    per_model, provenance, reports = {}, {}, []
    for path in sorted(glob.glob(os.path.join(args.probes, "*.json"))):
        name = os.path.basename(path)[:-5]
        with open(path) as f:
            report = json.load(f)
        if "samples" not in report:
            continue
        model = name.split("-val-")[0].split("-poor-")[0]
        per_model.setdefault(model, []).extend(
            (k, r, e, name) for k, r, e in classify(report))
        provenance[name] = report["provenance"]
        reports.append(report)
    if not per_model:
        sys.exit(f"{args.probes}: no rall search reports")
    result = {"rule": __doc__.split("\n\n")[1].strip(), "models": {}, "probes": provenance}
    md = ["# Recovery margin: the search's gain over the prediction's sub-volume",
          "", "Simulated radar, oxford-sim-01 (training drive and its validation frames). "
          "Generated by `scripts/recovery_margin_table.py` from `scripts/run_recovery_margin.sh`.",
          ""]
    all_samples = []
    for model, samples in sorted(per_model.items()):
        plain = [(k, r, e) for k, r, e, _ in samples]
        all_samples += plain
        rows = sweep(plain)
        ratios = {k: sorted(r for kk, r, _ in plain if kk == k)
                  for k in ("relocalisation", "false_jump", "neutral")}
        result["models"][model] = {"sweep": rows, "ratios": ratios}
        md += [f"## quick-{model}", "",
               "| samples | count | ratio min | ratio median | ratio max |", "|---|---:|---:|---:|---:|"]
        for k, rs in ratios.items():
            if rs:
                md.append(f"| {k} | {len(rs)} | {rs[0]:.3f} | {rs[len(rs) // 2]:.3f} | {rs[-1]:.3f} |")
            else:
                md.append(f"| {k} | 0 | | | |")
        md += ["", "| gain | relocalisations kept | false jumps taken |", "|---:|---:|---:|"]
        md += [f"| {r['gain']:.2f} | {r['relocalisations_kept']}/{r['relocalisations']} | "
               f"{r['false_jumps_taken']}/{r['false_jumps']} |" for r in rows]
        md.append("")
    rows = sweep(all_samples)
    result["sweep_all_models"] = rows
    result["chosen_gain"] = choose(all_samples, rows)
    reloc = [r for k, r, _ in all_samples if k == "relocalisation"]
    jumps = [r for k, r, _ in all_samples if k == "false_jump"]
    result["relocalisation_ratio_max"] = max(reloc, default=None)
    result["false_jump_ratio_min"] = min(jumps, default=None)
    md += [f"**Chosen gain (both models): {result['chosen_gain']:.3f}.** Largest relocalisation "
           f"ratio {fmt(result['relocalisation_ratio_max'])}, smallest false-jump ratio "
           f"{fmt(result['false_jump_ratio_min'])}; the rule: the middle of the gap between them, "
           "or the grid's fewest wrong decisions where they overlap.", ""]
    errors = search_errors(reports)
    p95_m, radius_m = tolerance([e for e, _ in errors])
    p95_deg, radius_deg = tolerance([h for _, h in errors])
    result["confirmation"] = {"searches": len(errors), "error_p95_m": p95_m,
                              "error_p95_deg": p95_deg, "confirm_radius_m": radius_m,
                              "confirm_deg": radius_deg}
    md += [f"**Confirmation tolerance: {radius_m:.1f} m, {radius_deg:.1f}°** — twice the 95th "
           f"percentile error of the {len(errors)} far-probe searches that found the right place "
           f"({p95_m:.2f} m, {p95_deg:.2f}°).", ""]
    write_text_atomically(args.out + ".json", json.dumps(result, indent=2) + "\n")
    write_text_atomically(args.out + ".md", "\n".join(md))
    print(f"chosen gain {result['chosen_gain']} -> {args.out}.json, {args.out}.md")


if __name__ == "__main__":
    main()
