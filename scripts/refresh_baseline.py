"""Refreshes a CI baseline from a new report after a stated change: every value the baseline
holds is replaced by the report's value at the same key, and the baseline keeps exactly its own
keys (a baseline is a chosen subset of a report). A key the report lacks is an error.
  python3 scripts/refresh_baseline.py BASELINE.json REPORT.json"""
import json
import sys

from atomic_file import write_text_atomically


def refreshed(baseline, report, where):
    if isinstance(baseline, dict):
        if not isinstance(report, dict):
            sys.exit(f"refresh_baseline: {where} is an object in the baseline, not in the report")
        out = {}
        for key, value in baseline.items():
            if key not in report:
                sys.exit(f"refresh_baseline: the report has no key {where}.{key}")
            out[key] = refreshed(value, report[key], f"{where}.{key}")
        return out
    if isinstance(baseline, list):
        if not isinstance(report, list) or len(report) != len(baseline):
            sys.exit(f"refresh_baseline: {where} is a list of another length in the report")
        return [refreshed(b, r, f"{where}[{i}]") for i, (b, r) in enumerate(zip(baseline, report))]
    return report


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    baseline_path, report_path = sys.argv[1:]
    with open(baseline_path) as f:
        baseline = json.load(f)
    with open(report_path) as f:
        report = json.load(f)
    write_text_atomically(baseline_path, json.dumps(refreshed(baseline, report, ""), indent=2) + "\n")
    print(f"refreshed {baseline_path} from {report_path}")


if __name__ == "__main__":
    main()
