"""Trajectory error metrics computed the way evo computes them (evo_ape / evo_rpe).

- association: every pose of the shorter trajectory (the estimate when both are equally long)
  takes the pose of the other with the nearest timestamp if within max_time_diff (inclusive);
- alignment: Umeyama (1991) least-squares SE(3) of the estimate onto the ground truth, no scale;
- ATE: translation APE after alignment, |p_gt_i - (R p_est_i + t)|;
- RPE per delta metres of path: pose ids along the estimate's path (evo's default), the first
  pose and then each pose where the path since the last id reaches delta; consecutive id
  pairs; error = translation of
  (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) with Q ground truth and P estimate.
"""
import numpy as np

from .tum import TrajectoryError


def associate(gt, est, max_time_diff=0.01):
    """Returns index arrays (ids_gt, ids_est) of associated poses; raises if there are none."""
    if max_time_diff < 0:
        raise TrajectoryError("max time difference must be >= 0, got {}".format(max_time_diff))
    est_is_short = len(est) <= len(gt)
    short, long_ = (est, gt) if est_is_short else (gt, est)
    order = np.argsort(long_.stamps, kind="stable")
    sorted_long = long_.stamps[order]
    pos = np.searchsorted(sorted_long, short.stamps)
    lo = np.clip(pos - 1, 0, len(sorted_long) - 1)
    hi = np.clip(pos, 0, len(sorted_long) - 1)
    d_lo = np.abs(sorted_long[lo] - short.stamps)
    d_hi = np.abs(sorted_long[hi] - short.stamps)
    pick = np.where(d_hi < d_lo, hi, lo)  # a tie takes the earlier stamp, as argmin does
    diff = np.minimum(d_lo, d_hi)
    ok = diff <= max_time_diff
    ids_short = np.nonzero(ok)[0]
    ids_long = order[pick[ok]]
    if len(ids_short) == 0:
        raise TrajectoryError(
            "no matching timestamps between ground truth ({:.3f}..{:.3f} s) and estimate "
            "({:.3f}..{:.3f} s) within {} s".format(gt.stamps.min(), gt.stamps.max(),
                                                   est.stamps.min(), est.stamps.max(),
                                                   max_time_diff))
    return (ids_long, ids_short) if est_is_short else (ids_short, ids_long)


def umeyama(src, dst):
    """R, t minimising sum |dst_i - (R src_i + t)|^2 (Umeyama 1991, no scale)."""
    src = np.asarray(src, dtype=float)
    dst = np.asarray(dst, dtype=float)
    mu_src, mu_dst = src.mean(axis=0), dst.mean(axis=0)
    cov = (dst - mu_dst).T @ (src - mu_src) / len(src)
    u, _, vt = np.linalg.svd(cov)
    s = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s[2, 2] = -1.0
    r = u @ s @ vt
    return r, mu_dst - r @ mu_src


def path_length(positions):
    return float(np.sum(np.linalg.norm(np.diff(positions, axis=0), axis=1)))


def rpe_pairs_by_path(positions, delta_m):
    """Consecutive pose-id pairs ~delta_m of travelled path apart, as evo (1.38) picks them by
    default: the first pose is always an id, each next id is where the path travelled since the
    previous id reaches delta_m."""
    ids = [0]
    travelled = 0.0
    steps = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    for i, step in enumerate(steps, start=1):
        travelled += step
        if travelled >= delta_m:
            ids.append(i)
            travelled = 0.0
    return list(zip(ids, ids[1:]))


def rpe_translation(gt_pos, gt_rot, est_pos, est_rot, pairs):
    """Translation part of the relative pose error for each (i, j) pair (m)."""
    errors = []
    for i, j in pairs:
        d_gt = gt_rot[i].T @ (gt_pos[j] - gt_pos[i])
        d_est = est_rot[i].T @ (est_pos[j] - est_pos[i])
        # E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j); its translation is R_dgt^T (d_est - d_gt).
        errors.append(np.linalg.norm(d_est - d_gt))
    return np.asarray(errors)


def rotation_angles(r_a, r_b):
    """Angle (rad) of r_a^T r_b for stacks of rotations."""
    rel = np.einsum("nji,njk->nik", r_a, r_b)
    cos = (np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0
    return np.arccos(np.clip(cos, -1.0, 1.0))


def evaluate(gt, est, align="se3", max_time_diff=0.01, rpe_delta_m=10.0):
    """All figures as a dict (units m, s, deg) plus per-pose arrays under '_series'."""
    if align not in ("se3", "none"):
        raise TrajectoryError("unknown alignment '{}': use se3 or none".format(align))
    ids_gt, ids_est = associate(gt, est, max_time_diff)
    g, e = gt.subset(ids_gt), est.subset(ids_est)
    r_align, t_align = np.eye(3), np.zeros(3)
    if align == "se3":
        r_align, t_align = umeyama(e.positions, g.positions)
    est_pos = e.positions @ r_align.T + t_align
    est_rot = np.einsum("ij,njk->nik", r_align, e.rotations())
    gt_rot = g.rotations()
    ate = np.linalg.norm(g.positions - est_pos, axis=1)
    rot_err = np.degrees(rotation_angles(gt_rot, est_rot))
    # evo measures the path along the estimate (its default pairs_from_reference=False).
    pairs = rpe_pairs_by_path(est_pos, rpe_delta_m)
    rpe = rpe_translation(g.positions, gt_rot, est_pos, est_rot, pairs)
    length = path_length(g.positions)
    drift = float(ate[-1])
    return {
        "ate_rmse_m": float(np.sqrt(np.mean(ate ** 2))),
        "ate_mean_m": float(np.mean(ate)),
        "ate_median_m": float(np.median(ate)),
        "ate_max_m": float(np.max(ate)),
        "ate_rot_rmse_deg": float(np.sqrt(np.mean(rot_err ** 2))),
        "rpe_10m_rmse_m": float(np.sqrt(np.mean(rpe ** 2))) if len(rpe) else None,
        "rpe_pairs": int(len(rpe)),
        "rpe_delta_m": float(rpe_delta_m),
        "final_drift_m": drift,
        "final_drift_percent": 100.0 * drift / length if length > 0 else None,
        "path_length_m": length,
        "matched_poses": int(len(g)),
        "gt_poses": int(len(gt)),
        "estimate_poses": int(len(est)),
        "duration_s": float(g.stamps.max() - g.stamps.min()),
        "align": align,
        "max_time_diff_s": float(max_time_diff),
        "_series": {"stamps": g.stamps, "gt_pos": g.positions, "est_pos": est_pos, "ate": ate},
    }
