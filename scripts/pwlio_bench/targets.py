"""Our own targets per run (the peers' ratios are in compare.py, measured in the same run)."""


def _fmt_m(value):
    return "n/a" if value is None else "{:.3f} m".format(value)


def verdicts(fig, run, targets):
    """List of (what, our figure, target, met: True/False/None) for one run."""
    own = run.get("target") or {}
    out = []
    ate = fig.get("ate_rmse_m")
    if own.get("tracked_ate_m"):
        limit = own["tracked_ate_m"]
        out.append(("tracked through saturation", _fmt_m(ate), "ATE <= {:.2f} m".format(limit),
                    ate is not None and ate <= limit and fig["saturated_gyro"] > 0))
    if not run.get("comparison_only"):
        rtf = targets["min_real_time_factor"]
        out.append(("replay speed (CPU)", "{:.1f}x".format(fig["rtf_cpu"]),
                    ">= {:g}x".format(rtf), fig["rtf_cpu"] >= rtf))
    return out


def summary(verdict_list):
    """'met', 'NOT met (what)', or '' without targets."""
    if not verdict_list:
        return ""
    missed = [v[0] for v in verdict_list if v[3] is False]
    return "met" if not missed else "NOT met: " + ", ".join(missed)
