"""Per-run figures from stats.json, trajectory.tum, the ground truth and the /proc samples."""
import json
import os

import numpy as np

from pwlio_eval import TrajectoryError, evaluate, read_tum

RSS_EARLY_MARK_S = 60.0  # "first minute" of data for the RSS growth figure


def load_stats(output):
    with open(os.path.join(output, "stats.json"), "r", encoding="utf-8") as f:
        return json.load(f)


def accuracy(recording, output):
    """scripts/evaluate's figures (pwlio_eval.evaluate, SE(3)-aligned) plus its series."""
    try:
        gt = read_tum(os.path.join(recording, "ground_truth.tum"))
        est = read_tum(os.path.join(output, "trajectory.tum"))
        return evaluate(gt, est), est
    except TrajectoryError as e:
        return {"error": str(e)}, None


def odometry_rate(est):
    """Poses per data second in trajectory.tum."""
    if est is None or len(est.stamps) < 2:
        return None
    span = float(est.stamps.max() - est.stamps.min())
    return len(est.stamps) / span if span > 0 else None


def data_progress(samples, bag_bytes, duration_s):
    """Data time (s) reached at each sample, from the bag offset the runner reads at.

    The bag holds its messages in time order at a near-constant byte rate, so the offset as a
    fraction of the bag size is the fraction of the data replayed. rosbag reads the index at the
    end of the file when it opens the bag: samples before the first offset in the first half of
    the file count as 0. On a large bag the opening is slow enough to be sampled: rosbag visits
    every chunk's index records, so the offset sweeps forward through the whole file and then
    jumps back to the first messages; the samples before that jump (more than 10 % of the bag
    backwards) also count as 0. After that the running maximum keeps the progress monotonic
    through short backward seeks (a single early offset must not hold back the samples before
    it). Returns None without samples.
    """
    if not samples or not bag_bytes:
        return None
    offset = np.array([s[3] for s in samples], dtype=float)
    jumps = np.nonzero(np.diff(offset) < -0.1 * bag_bytes)[0]
    low = np.nonzero(offset < 0.5 * bag_bytes)[0]
    start = int(jumps[0]) + 1 if len(jumps) else (int(low[0]) if len(low) else len(offset))
    offset[:start] = 0.0
    offset = np.maximum.accumulate(offset)
    return np.clip(offset / bag_bytes, 0.0, 1.0) * duration_s


def cpu_per_scan_series(samples, progress, scan_period_s):
    """(data time, process CPU ms per scan) between consecutive samples, from /proc CPU time."""
    if progress is None or len(samples) < 3:
        return None
    cpu = np.array([s[2] for s in samples])
    t = np.asarray(progress)
    d_data, d_cpu = np.diff(t), np.diff(cpu)
    ok = d_data > 0.05 * scan_period_s
    mid = 0.5 * (t[1:] + t[:-1])
    return mid[ok], 1000.0 * d_cpu[ok] / d_data[ok] * scan_period_s


def rss_growth(samples, progress, duration_s):
    """RSS at the early mark (the first data minute, or half the run when shorter) vs the end."""
    if progress is None or len(samples) < 2:
        return None
    rss = np.array([s[1] for s in samples])
    mark = min(RSS_EARLY_MARK_S, 0.5 * duration_s)
    early_idx = int(np.searchsorted(progress, mark))
    early_idx = min(max(early_idx, 0), len(rss) - 1)
    return {"mark_s": mark, "early_mb": float(rss[early_idx]), "end_mb": float(rss[-1]),
            "growth_mb": float(rss[-1] - rss[early_idx]), "sampled_peak_mb": float(rss.max())}


def sampled_peak_mb(samples):
    """run_bag's own peak RSS: VmHWM at the last sample (monotonic; misses at most the last
    0.5 s, i.e. writing map.pcd and stats.json). Older samples without VmHWM: the VmRSS max."""
    if not samples:
        return None
    if len(samples[-1]) > 4:
        return float(max(s[4] for s in samples))
    return float(max(s[1] for s in samples))


def latency(stats, meta, scan_period_s, imu_rate_hz):
    """Point-timestamp -> odometry latency in the offline runner, derived, not timed.

    A point at time t of a sweep [t0, t0 + T] is in the bag message stamped at the sweep end, so
    it waits (t0 + T - t) for its message, then up to one IMU period until an IMU sample covers
    the sweep's last point (the pipeline fuses a point only when IMU data covers its time), then
    the processing of its scan (the runner collects the poses after the whole scan). Median
    point: T/2 + half an IMU period + median scan CPU; worst point: T + an IMU period + the
    largest scan CPU. A live node adds the driver's and the transport's delay to this.
    """
    imu_period = 1.0 / imu_rate_hz if imu_rate_hz else 0.0
    p50 = 0.5 * scan_period_s + 0.5 * imu_period + stats["scan_cpu_ms_p50"] / 1000.0
    worst = scan_period_s + imu_period + stats["scan_cpu_ms_max"] / 1000.0
    return {"p50_ms": 1000.0 * p50, "max_ms": 1000.0 * worst}


def run_figures(run, recording, meta, output, samples):
    """All figures of one run as a flat dict (units in the key names)."""
    stats = load_stats(output)
    acc, est = accuracy(recording, output)
    duration = float(stats["duration_s"]) or 1e-9
    scan_period = float(meta_get(meta, "cloud", "scan_period", 0.1))
    imu_rate = float(meta_get(meta, "imu", "rate", 200.0))
    bag_bytes = os.path.getsize(os.path.join(recording, "data.bag"))
    progress = data_progress(samples, bag_bytes, duration)
    fig = {
        "name": run["name"], "title": run.get("title", run["name"]),
        "data_s": duration, "scans": stats["scans"], "points": stats["points"],
        "points_fused": stats["points_fused"],
        "ate_rmse_m": acc.get("ate_rmse_m"), "ate_max_m": acc.get("ate_max_m"),
        "final_drift_m": acc.get("final_drift_m"), "path_m": acc.get("path_length_m"),
        "rot_rmse_deg": acc.get("ate_rot_rmse_deg"), "eval_error": acc.get("error"),
        "scan_ms_p50": stats["scan_cpu_ms_p50"], "scan_ms_p95": stats["scan_cpu_ms_p95"],
        "scan_ms_max": stats["scan_cpu_ms_max"],
        "cpu_s": stats["cpu_seconds"], "cpu_s_per_s": stats["cpu_seconds"] / duration,
        "fused_per_data_s": stats["points_fused"] / duration,
        "fused_per_cpu_s": stats["points_fused"] / max(stats["cpu_seconds"], 1e-9),
        "rtf_cpu": duration / max(stats["cpu_seconds"], 1e-9),
        "rtf_wall": stats["real_time_factor"],
        "peak_rss_mb": sampled_peak_mb(samples), "runner_peak_rss_mb": stats["peak_rss_mb"],
        "rss": rss_growth(samples, progress, duration),
        "map_points": stats.get("map_points"), "odom_hz": odometry_rate(est), "latency": latency(stats, meta, scan_period, imu_rate),
        "saturated_gyro": stats["saturated_gyro_channels"],
        "saturated_accel": stats["saturated_accel_channels"],
        "init": stats.get("init_status", ""), "warnings": stats.get("warnings", []),
        "scan_period_s": scan_period, "imu_rate_hz": imu_rate,
        "tum_mb": os.path.getsize(os.path.join(output, "trajectory.tum")) / 1e6,
    }
    series = {"eval": acc.get("_series"), "samples": samples, "progress": progress,
              "cpu_per_scan": cpu_per_scan_series(samples, progress, scan_period)}
    return fig, series


def meta_get(meta, section, key, default):
    """meta.yaml's section/key (scripts/simulate's recording description), or the default."""
    value = (meta or {}).get(section, {})
    return value.get(key, default) if isinstance(value, dict) else default
