"""The terminal table and docs/BENCHMARK.md."""
import os

from . import targets as tg


def _n(value, fmt="{:.3f}"):
    return "n/a" if value is None else fmt.format(value)


def _rss_growth(f):
    r = f["rss"]
    return "n/a" if r is None else "{:+.0f}".format(r["growth_mb"])


def _odom(f):
    return _n(f["odom_hz"], "{:.0f}")


def table_rows(results):
    head = ["run", "data s", "ATE rmse m", "ATE max m", "drift m", "scan ms p50/p95/max",
            "CPU-s/s", "RT x (CPU/wall)", "fused pts/s", "peak RSS MB", "RSS growth MB",
            "odom Hz", "latency ms p50/max"]
    rows = []
    for f, _ in results:
        rows.append([f["name"], "{:.0f}".format(f["data_s"]), _n(f["ate_rmse_m"], "{:.4f}"),
                     _n(f["ate_max_m"]), _n(f["final_drift_m"]),
                     "{:.1f}/{:.1f}/{:.1f}".format(f["scan_ms_p50"], f["scan_ms_p95"],
                                                   f["scan_ms_max"]),
                     "{:.3f}".format(f["cpu_s_per_s"]),
                     "{:.1f}/{:.1f}".format(f["rtf_cpu"], f["rtf_wall"]),
                     "{:.0f}k".format(f["fused_per_data_s"] / 1000.0),
                     _n(f["peak_rss_mb"], "{:.0f}"), _rss_growth(f), _odom(f),
                     "{:.0f}/{:.0f}".format(f["latency"]["p50_ms"], f["latency"]["max_ms"])])
    return head, rows


def text_table(results):
    head, rows = table_rows(results)
    widths = [max(len(str(r[i])) for r in [head] + rows) for i in range(len(head))]
    line = lambda r: "  ".join(str(c).ljust(w) for c, w in zip(r, widths))  # noqa: E731
    return "\n".join([line(head), line(["-" * w for w in widths])] + [line(r) for r in rows])


def md_table(head, rows):
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def verdict_section(results, runs, targets):
    """Our own targets per run (replay speed; tracked through saturation where the suite
    asks); the ratios to the peers are in the peers table."""
    lines = ["| run | figure | ours | target | met |", "|---|---|---|---|---|"]
    by_name = {r["name"]: r for r in runs}
    for f, _ in results:
        run = by_name[f["name"]]
        checks = tg.verdicts(f, run, targets)
        if not checks:
            lines.append("| {} | - | - | comparison only | - |".format(f["name"]))
        for i, (what, ours, target, met) in enumerate(checks):
            lines.append("| {} | {} | {} | {} | {} |".format(
                f["name"] if i == 0 else "", what, ours, target, "yes" if met else "**no**"))
    return "\n".join(lines)


def saturation_section(results):
    by = {f["name"]: f for f, _ in results}
    on, off = by.get("avia_aggressive"), by.get("avia_aggressive_nocheck")
    if not on or not off:
        return "Not run in this invocation (needs avia_aggressive and avia_aggressive_nocheck)."
    return ("| imu/saturation_check | ATE RMSE m | ATE max m | final drift m | saturated gyro / "
            "accel channel-samples left out |\n|---|---|---|---|---|\n"
            "| true | {} | {} | {} | {} / {} |\n| false | {} | {} | {} | {} / {} |").format(
                _n(on["ate_rmse_m"]), _n(on["ate_max_m"]), _n(on["final_drift_m"]),
                on["saturated_gyro"], on["saturated_accel"], _n(off["ate_rmse_m"]),
                _n(off["ate_max_m"]), _n(off["final_drift_m"]), off["saturated_gyro"],
                off["saturated_accel"])


def recordings_section(recordings):
    lines = ["| run | recording (cache folder) | bag MB | generation CPU s / wall s |",
             "|---|---|---|---|"]
    for name, info in recordings:
        cost = info["generation"]
        lines.append("| {} | `{}` | {:.0f} | {} |".format(
            name, os.path.basename(info["folder"]), info["bag_mb"],
            "{:.1f} / {:.1f}".format(cost["cpu_s"], cost["wall_s"]) if cost else "n/a"))
    return "\n".join(lines)


def notes_section(results):
    lines = []
    for f, _ in results:
        extra = []
        if f["eval_error"]:
            extra.append("evaluation failed: " + f["eval_error"])
        if f["warnings"]:
            extra.append("runner warnings: " + "; ".join(f["warnings"][:3]))
        if f["init"]:
            extra.append("init: " + f["init"])
        if extra:
            lines.append("- **{}** ({}): {}".format(f["name"], f["title"], " | ".join(extra)))
    return "\n".join(lines) if lines else "None."
