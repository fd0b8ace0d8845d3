"""Loop-closure figures: the back-end off and on, on a drifting loop and on a path that never
revisits a place (suite.yaml `loop_closure:` runs, docs/BENCHMARK.md "Loop closure").

End-point drift is measured the way a user sees it: both trajectories are put in the same
frame at their FIRST pose (the estimate's first pose moved onto the ground truth's first pose,
rotation and translation), and the drift is the position error of the LAST pose. No alignment
over the whole trajectory, which would hide drift. ATE is pwlio_eval's (SE(3) aligned).
"""
import json
import os

import numpy as np

from pwlio_eval import TrajectoryError, evaluate, read_tum
from pwlio_eval.metrics import associate


def revisit_error(g_pos, e_pos, away_m=100.0, radius_m=10.0):
    """Loop-closure gap at the end: the last pose relative to the first-pass pose nearest to
    the same place (at least away_m of path earlier), estimate vs truth; None when the path
    never comes back near its end. A rigid rotation of the whole estimate does not change it."""
    steps = np.linalg.norm(np.diff(g_pos, axis=0), axis=1)
    remaining = np.concatenate([np.cumsum(steps[::-1])[::-1], [0.0]])
    first_pass = np.nonzero(remaining >= away_m)[0]
    if len(first_pass) == 0:
        return None
    d = np.linalg.norm(g_pos[first_pass] - g_pos[-1], axis=1)
    k = int(first_pass[int(np.argmin(d))])
    if d.min() > radius_m:
        return None
    return float(np.linalg.norm((e_pos[-1] - e_pos[k]) - (g_pos[-1] - g_pos[k])))


def start_anchored(gt, est, max_time_diff=0.01):
    """(end-point drift m, worst error m, revisit error m or None) after moving est's first
    pose onto gt's."""
    ids_gt, ids_est = associate(gt, est, max_time_diff)
    g, e = gt.subset(ids_gt), est.subset(ids_est)
    r_g, r_e = g.rotations()[0], e.rotations()[0]
    r = r_g @ r_e.T  # T_gt_est = T_gt0 T_est0^-1
    t = g.positions[0] - r @ e.positions[0]
    e_pos = e.positions @ r.T + t
    err = np.linalg.norm(g.positions - e_pos, axis=1)
    return float(err[-1]), float(err.max()), revisit_error(g.positions, e_pos)


def trajectory_figures(gt, path):
    """Figures of one trajectory file, or {'missing': reason}."""
    if not os.path.exists(path):
        return {"missing": "{} not written".format(os.path.basename(path))}
    try:
        est = read_tum(path)
        acc = evaluate(gt, est)
        drift, worst, revisit = start_anchored(gt, est)
    except TrajectoryError as e:
        return {"missing": "{}: {}".format(os.path.basename(path), e)}
    return {"end_drift_m": drift, "worst_m": worst, "revisit_m": revisit,
            "ate_rmse_m": acc["ate_rmse_m"],
            "path_m": acc["path_length_m"]}


def backend_stats(output):
    """stats.json's back-end section (None when the run had no back-end)."""
    try:
        with open(os.path.join(output, "stats.json"), "r", encoding="utf-8") as f:
            return json.load(f).get("backend")
    except (OSError, ValueError):
        return None


def loop_figures(run, recording, output):
    """The odometry's and (back-end runs) the corrected trajectory's figures, the loops."""
    fig = {"name": run["name"], "title": run.get("title", run["name"]),
           "backend_requested": any(s.replace(" ", "") == "backend/enable=true"
                                    for s in run.get("set", [])),
           "expect_loops": run.get("expect_loops")}
    try:
        gt = read_tum(os.path.join(recording, "ground_truth.tum"))
    except TrajectoryError as e:
        fig["error"] = str(e)
        return fig
    fig["odometry"] = trajectory_figures(gt, os.path.join(output, "trajectory.tum"))
    fig["backend"] = backend_stats(output)
    if fig["backend_requested"]:
        fig["corrected"] = trajectory_figures(gt, os.path.join(output,
                                                               "trajectory_corrected.tum"))
    return fig


def _n(value, fmt="{:.3f}"):
    return "-" if value is None else fmt.format(value)


def _row(f):
    odom, corr, b = f.get("odometry", {}), f.get("corrected"), f.get("backend")
    if corr is None:
        corrected = ["off", "-", "-", "-"]
    elif "missing" in corr:
        corrected = ["on", "({})".format(corr["missing"]), "-", "-"]
    else:
        corrected = ["on", _n(corr["end_drift_m"]), _n(corr.get("revisit_m")),
                     _n(corr["ate_rmse_m"])]
    if b is None:
        loops = "-" if corr is None else "(no back-end stats)"
    else:
        loops = str(b.get("loops", "-"))
        if f.get("expect_loops") is not None:
            ok = b.get("loops") == f["expect_loops"]
            loops += " (expected {}: {})".format(f["expect_loops"], "yes" if ok else "NO")
    gps = "-" if b is None else "{}/{}".format(b.get("gps_used", 0), b.get("gps_messages", 0))
    return ["`{}`".format(f["name"]), _n(odom.get("path_m"), "{:.0f}"),
            _n(odom.get("end_drift_m")), _n(odom.get("revisit_m")), _n(odom.get("ate_rmse_m")),
            *corrected, loops, "-" if b is None else str(b.get("keyframes", "-")), gps]


def section(figs, runs):
    """The markdown of the loop-closure section."""
    if not figs:
        return "No loop-closure run in this invocation (`scripts/benchmark --loop-section-only`)."
    head = ["run", "path m", "odometry end drift m", "odometry revisit m", "odometry ATE m",
            "back-end", "corrected end drift m", "corrected revisit m", "corrected ATE m",
            "loops accepted", "keyframes",
            "GPS used/received"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(_row(f)) + " |" for f in figs]
    lines += ["", "**end drift**: position error of the last pose after moving the trajectory's "
              "first pose onto the ground truth's (no alignment over the trajectory). "
              "**revisit**: the loop-closure gap at the end, the last pose relative to the "
              "first-pass pose nearest to the same place (>= 100 m of path earlier), estimate "
              "against truth; a rigid rotation of the whole estimate (a tilted or turned odom "
              "frame, which no loop closure can remove) does not change it. "
              "**ATE**: SE(3)-aligned RMSE as in the table above. **corrected**: the back-end's "
              "`trajectory_corrected.tum` (every odometry pose with the correction of its "
              "keyframe). **loops accepted**: `backend.loops` of stats.json.", "",
              "On the park loop what is left of the end drift is mostly a tilt of the whole "
              "odom frame about the start (the horizontal accel bias at the static start, which "
              "cannot be told from a tilt at rest; docs/SIMULATOR.md): a rigid motion that loop "
              "closure cannot observe, so the back-end's figure is the revisit error; GPS (its "
              "altitude) removes part of the tilt.", ""]
    by_name = {r["name"]: r for r in runs}
    for f in figs:
        r = by_name.get(f["name"], {})
        sim = " ".join("--{} {}".format(k.replace("_", "-"), v) if v is not True else
                       "--" + k.replace("_", "-") for k, v in sorted(r.get("simulate", {}).items()))
        lines.append("- `{}`: {}; config `{}`{}; `scripts/simulate {}`".format(
            f["name"], f["title"], r.get("config", "?"),
            "".join(" `--set {}`".format(x) for x in r.get("set", [])), sim))
    return "\n".join(lines)
