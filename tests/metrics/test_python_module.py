"""The rall_metrics Python module against `rall evaluate` on the CFEAR fixtures: every number of
the report must agree (the module returns the same dictionaries).
Usage: python3 test_python_module.py BUILD_DIR RALL DATA WORK"""
import json
import os
import subprocess
import sys

import numpy as np

build, rall, data, work = sys.argv[1:5]
sys.path.insert(0, os.path.join(build, "python"))
import rall_metrics  # noqa: E402

os.makedirs(work, exist_ok=True)
failures = []


def leaves(value, prefix=""):
    if isinstance(value, dict):
        for k, v in value.items():
            yield from leaves(v, f"{prefix}.{k}" if prefix else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from leaves(v, f"{prefix}[{i}]")
    else:
        yield prefix, value


def compare(name, ours, reference):
    ref = dict(leaves(reference))
    got = dict(leaves(ours))
    for key, want in ref.items():
        if key not in got:
            failures.append(f"{name}: {key} missing from the module's result")
        elif isinstance(want, float) and not np.isclose(got[key], want, rtol=1e-12, atol=1e-12):
            failures.append(f"{name}: {key} = {got[key]}, rall evaluate gives {want}")
        elif not isinstance(want, float) and got[key] != want:
            failures.append(f"{name}: {key} = {got[key]!r}, rall evaluate gives {want!r}")


for job in ("oxford-job2", "mulran-job1"):
    folder = os.path.join(data, "cfear-eval-sample", job)
    gt_path, est_path = os.path.join(folder, "gt.txt"), os.path.join(folder, "est.txt")
    out = os.path.join(work, job + ".json")
    subprocess.run([rall, "evaluate", "--gt", gt_path, "--est", est_path, "--format", "kitti",
                    "--align", "se3", "--rpe-delta", "5", "--out", out],
                   check=True, stdout=subprocess.DEVNULL)
    with open(out) as f:
        report = json.load(f)
    gt, gt_stamps = rall_metrics.read_trajectory(gt_path, "kitti")
    est, _ = rall_metrics.read_trajectory(est_path, "kitti")
    assert gt.shape[1:] == (4, 4) and gt_stamps is None
    result = rall_metrics.evaluate(gt, est, align="se3", rpe_delta=5)
    for block in ("ate", "kitti", "rpg", "rpe"):
        compare(f"{job} {block}", result[block], report[block])
    compare(f"{job} ate()", rall_metrics.ate(gt, est, align="se3"), report["ate"])
    compare(f"{job} rpe()", rall_metrics.rpe(gt, est, delta=5), report["rpe"])
    compare(f"{job} kitti_drift()", rall_metrics.kitti_drift(gt, est), report["kitti"])
    compare(f"{job} rpg()", rall_metrics.rpg(gt, est), report["rpg"])

# (N, 3) input, NEES and timestamp association.
xy = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.1], [2.0, 0.5, 0.2]])
cov = np.tile(np.eye(3) * 0.25, (3, 1, 1))
nees = rall_metrics.nees(xy, xy + [0.5, 0.0, 0.0], cov)
if not np.isclose(nees["mean"], 1.0):
    failures.append(f"NEES of a 0.5 m offset at sigma 0.5 m is {nees['mean']}, expected 1")
pairs = rall_metrics.associate([0.0, 0.25, 0.5], [0.02, 0.52], max_diff=0.05)
if pairs["gt_index"] != [0, 2] or pairs["est_index"] != [0, 1]:
    failures.append(f"associate: {pairs}")
try:
    rall_metrics.ate(np.zeros((3, 2)), xy)
    failures.append("an (N, 2) array was accepted")
except ValueError:
    pass

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("rall_metrics: the module agrees with rall evaluate on 2 fixtures")
