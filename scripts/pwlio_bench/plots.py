"""PNG figures: trajectories (top view), CPU per scan over data time, RSS over data time."""
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _grid(count):
    cols = min(4, max(1, count))
    rows = int(math.ceil(count / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.6 * rows), squeeze=False)
    for ax in axes.flat[count:]:
        ax.axis("off")
    return fig, list(axes.flat[:count])


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def trajectories(results, path):
    """Ground truth vs SE(3)-aligned estimate, x-y, one panel per run."""
    fig, axes = _grid(len(results))
    for ax, (f, s) in zip(axes, results):
        ev = s["eval"]
        ax.set_title("{}\nATE {}".format(f["name"], "n/a" if f["ate_rmse_m"] is None else
                                         "{:.3f} m".format(f["ate_rmse_m"])), fontsize=9)
        if ev is not None:
            ax.plot(ev["gt_pos"][:, 0], ev["gt_pos"][:, 1], "k-", lw=1.5, label="ground truth")
            ax.plot(ev["est_pos"][:, 0], ev["est_pos"][:, 1], "r--", lw=1.0, label="estimate")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x (m)", fontsize=8)
        ax.set_ylabel("y (m)", fontsize=8)
        ax.tick_params(labelsize=7)
    if axes:
        axes[0].legend(fontsize=7)
    return _save(fig, path)


def cpu_per_scan(results, path):
    """Process CPU ms per scan over data time (from /proc samples) with stats.json p50/p95."""
    fig, axes = _grid(len(results))
    for ax, (f, s) in zip(axes, results):
        ax.set_title(f["name"], fontsize=9)
        series = s["cpu_per_scan"]
        if series is not None and len(series[0]):
            ax.plot(series[0], series[1], "b.-", lw=0.8, ms=2,
                    label="process CPU / scans (0.5 s samples)")
        ax.axhline(f["scan_ms_p50"], color="g", lw=1, label="pipeline p50 (stats.json)")
        ax.axhline(f["scan_ms_p95"], color="orange", lw=1, label="pipeline p95")
        ax.set_xlabel("data time (s)", fontsize=8)
        ax.set_ylabel("CPU ms per scan", fontsize=8)
        ax.set_ylim(bottom=0)
        ax.tick_params(labelsize=7)
    if axes:
        axes[0].legend(fontsize=6)
    return _save(fig, path)


def rss(results, path):
    """VmRSS of run_bag over data time, one line per run."""
    fig, ax = plt.subplots(figsize=(8, 4))
    for f, s in results:
        if s["progress"] is None:
            continue
        ax.plot(s["progress"], [x[1] for x in s["samples"]], lw=1, label=f["name"])
    ax.set_xlabel("data time (s)")
    ax.set_ylabel("VmRSS (MB)")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return _save(fig, path)


def all_plots(results, folder, prefix=""):
    """Writes the PNGs into folder; returns their paths by kind."""
    os.makedirs(folder, exist_ok=True)
    if not results:
        return {}
    name = lambda kind: os.path.join(folder, prefix + kind + ".png")  # noqa: E731
    return {"trajectories": trajectories(results, name("trajectories")),
            "cpu": cpu_per_scan(results, name("cpu_per_scan")),
            "rss": rss(results, name("rss"))}
