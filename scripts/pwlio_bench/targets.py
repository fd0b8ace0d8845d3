"""The peers' figures quoted from issue 4 and whether our run meets the targets against them."""


def _fmt_m(value):
    return "n/a" if value is None else "{:.3f} m".format(value)


def verdicts(fig, run, targets):
    """List of (what, our figure, target, met: True/False/None) for one run."""
    peers = run.get("peers") or {}
    own = run.get("target") or {}
    out = []
    ate = fig.get("ate_rmse_m")
    if peers.get("best_ate_m"):
        limit = targets["error_ratio"] * peers["best_ate_m"]
        out.append(("ATE RMSE", _fmt_m(ate),
                    "<= {:.3f} m ({:g} x {:.3f} m)".format(limit, targets["error_ratio"],
                                                          peers["best_ate_m"]),
                    ate is not None and ate <= limit))
    if own.get("tracked_ate_m"):
        limit = own["tracked_ate_m"]
        out.append(("tracked through saturation", _fmt_m(ate), "ATE <= {:.2f} m".format(limit),
                    ate is not None and ate <= limit and fig["saturated_gyro"] > 0))
    if peers.get("cheapest_cpu_s_per_s"):
        limit = targets["cpu_ratio"] * peers["cheapest_cpu_s_per_s"]
        out.append(("CPU-s per data-s", "{:.3f}".format(fig["cpu_s_per_s"]),
                    "<= {:.3f} ({:g} x {:.2f})".format(limit, targets["cpu_ratio"],
                                                       peers["cheapest_cpu_s_per_s"]),
                    fig["cpu_s_per_s"] <= limit))
    if not run.get("comparison_only"):
        rtf = targets["min_real_time_factor"]
        out.append(("replay speed (CPU)", "{:.1f}x".format(fig["rtf_cpu"]),
                    ">= {:g}x".format(rtf), fig["rtf_cpu"] >= rtf))
    return out


def peer_text(run):
    """One line with the peers' quoted figures, or '' when the issue gives none."""
    p = run.get("peers") or {}
    parts = []
    if p.get("best_ate_m"):
        parts.append("best ATE {:.3f} m{}".format(
            p["best_ate_m"], " ({})".format(p["best_ate_by"]) if p.get("best_ate_by") else ""))
    if p.get("cheapest_cpu_s_per_s"):
        parts.append("cheapest {:.2f} CPU-s/s".format(p["cheapest_cpu_s_per_s"]))
    if p.get("cheapest_scan_ms"):
        parts.append("~{:g} ms/scan".format(p["cheapest_scan_ms"]))
    if p.get("rss_mb"):
        parts.append("{} MB RSS".format(p["rss_mb"]))
    if p.get("lost_track"):
        parts.append("every peer loses track (ATE {} m)".format(p.get("ate_range_m", "?")))
    return ", ".join(parts)


def summary(verdict_list):
    """'met', 'NOT met (what)', or '' without targets."""
    if not verdict_list:
        return ""
    missed = [v[0] for v in verdict_list if v[3] is False]
    return "met" if not missed else "NOT met: " + ", ".join(missed)
