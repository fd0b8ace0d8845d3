"""Figures of one live run's odometry against the ground truth, and the "kept track" rule.

KEPT TRACK: the odometry covers >= MIN_COVERAGE of the data time (the sum of the gaps between
consecutive poses no longer than MAX_GAP_S, over the recording's duration), every pose is
finite, and after SE(3) alignment the ATE RMSE is <= MAX_ATE_RMSE_M and no pose is further
than MAX_ATE_M from the truth (no explosion). Each rule that fails is named in `lost`.
"""
import math

import numpy as np

from pwlio_eval import Trajectory, TrajectoryError, evaluate, read_tum
from pwlio_eval.tum import rot_to_quat

MIN_COVERAGE = 0.9
MAX_GAP_S = 1.0
MAX_ATE_RMSE_M = 1.0
MAX_ATE_M = 3.0

RULE_TEXT = (
    "**kept track**: the odometry covers >= {:.0f} % of the data time (sum of the intervals "
    "between consecutive poses that are <= {:g} s apart, over the recording's duration), every "
    "pose is finite, the ATE RMSE after SE(3) alignment is <= {:g} m and no aligned pose is "
    "more than {:g} m from the truth (no explosion).").format(
        100 * MIN_COVERAGE, MAX_GAP_S, MAX_ATE_RMSE_M, MAX_ATE_M)


def coverage(stamps, duration_s, max_gap_s=MAX_GAP_S):
    """Fraction of the data time covered by poses (gaps above max_gap_s are not covered)."""
    if duration_s <= 0 or len(stamps) < 2:
        return 0.0
    dt = np.diff(np.sort(np.asarray(stamps, dtype=float)))
    return float(min(1.0, dt[dt <= max_gap_s].sum() / duration_s))


def to_imu_frame(traj, T_imu_body=None):
    """Poses of the IMU frame from poses of a body frame: T_world_imu = T_world_body T_body_imu,
    T_imu_body = (R, t) of the body frame in the IMU frame; None = the body is the IMU."""
    if T_imu_body is None:
        return traj
    r_ib, t_ib = np.asarray(T_imu_body[0], float), np.asarray(T_imu_body[1], float)
    r_bi = r_ib.T
    t_bi = -r_bi @ t_ib
    r_wb = traj.rotations()
    pos = traj.positions + np.einsum("nij,j->ni", r_wb, t_bi)
    quats = np.array([rot_to_quat(r @ r_bi) for r in r_wb])
    return Trajectory(traj.stamps, pos, quats)


def kept_track(fig):
    """(True/False, list of the rules that failed) for a figures dict of run_figures()."""
    lost = []
    if fig.get("coverage", 0.0) < MIN_COVERAGE:
        lost.append("coverage {:.0f} % < {:.0f} %".format(100 * fig.get("coverage", 0.0),
                                                          100 * MIN_COVERAGE))
    if not fig.get("finite", False):
        lost.append("non-finite poses")
    ate, ate_max = fig.get("ate_rmse_m"), fig.get("ate_max_m")
    if ate is None or not math.isfinite(ate):
        lost.append("no ATE")
    else:
        if ate > MAX_ATE_RMSE_M:
            lost.append("ATE {:.2f} m > {:g} m".format(ate, MAX_ATE_RMSE_M))
        if ate_max is not None and ate_max > MAX_ATE_M:
            lost.append("max error {:.1f} m > {:g} m".format(ate_max, MAX_ATE_M))
    return not lost, lost


def _finite_rows(path):
    """Reads a TUM file; returns (Trajectory of the finite poses or None, all finite?)."""
    rows = []
    with open(path, "r", encoding="utf-8") as f:
        for line in f:
            parts = line.split()
            if len(parts) == 8 and not line.startswith("#"):
                rows.append([float(x) for x in parts])
    if not rows:
        return None, True
    a = np.array(rows)
    ok = np.all(np.isfinite(a), axis=1) & (np.linalg.norm(a[:, 4:8], axis=1) > 1e-9)
    if not ok.any():
        return None, False
    a = a[ok]
    return Trajectory(a[:, 0], a[:, 1:4], a[:, 4:8]), bool(ok.all())


def odometry_figures(gt_path, est_path, duration_s, T_imu_body=None, time_range=None):
    """ATE (SE(3)-aligned, pwlio_eval.evaluate), coverage, finiteness, odometry rate.
    time_range: (first, last) data time; poses stamped outside it (+-1 s) are left out (a node
    may publish placeholder poses stamped 0 before its first scan) and counted in 'outside';
    poses repeating an earlier stamp are left out too ('repeated')."""
    fig = {"ate_rmse_m": None, "ate_max_m": None, "coverage": 0.0, "finite": True,
           "odom_hz": None, "poses": 0, "eval_error": None}
    try:
        est, finite = _finite_rows(est_path)
    except OSError as e:
        fig["eval_error"] = "no odometry file: {}".format(e)
        return fig
    fig["finite"] = finite
    if est is None or len(est) < 3:
        fig["eval_error"] = "fewer than 3 finite poses"
        return fig
    # A pose republished with the stamp of an earlier one is no new estimate (DLIO repeats its
    # last pose thousands of times at the data's end stamp): the first one of a stamp is kept.
    _, first = np.unique(est.stamps, return_index=True)
    fig["repeated"] = int(len(est) - len(first))
    est = est.subset(np.sort(first))
    if time_range is not None:
        inside = (est.stamps >= time_range[0] - 1.0) & (est.stamps <= time_range[1] + 1.0)
        fig["outside"] = int(len(est) - inside.sum())
        if inside.sum() < 3:
            fig["eval_error"] = "fewer than 3 poses inside the data time"
            return fig
        est = est.subset(np.nonzero(inside)[0])
    est = to_imu_frame(est, T_imu_body)
    fig["poses"] = len(est)
    span = float(est.stamps.max() - est.stamps.min())
    fig["odom_hz"] = len(est) / span if span > 0 else None
    fig["coverage"] = coverage(est.stamps, duration_s)
    try:
        res = evaluate(read_tum(gt_path), est)
        fig["ate_rmse_m"], fig["ate_max_m"] = res["ate_rmse_m"], res["ate_max_m"]
    except (TrajectoryError, ValueError, np.linalg.LinAlgError) as e:
        fig["eval_error"] = str(e)
    return fig

