"""Ours beside the peers, measured in the same invocation: the side-by-side table and the ratios
the targets use.

Per case and seed, a "column" is a dict with status ('ok', 'not found: ...', 'unsupported: ...',
'failed: ...'), ate_rmse_m, cpu_s_per_s, peak_rss_mb, kept (kept track, tracking.kept_track).
Ours has two: 'ours_bag' (scripts/run_bag: the deterministic ATE) and 'ours_live' (the node
through roslaunch + rosbag play at 1x: the CPU compared like for like with the peers' nodes).

Ratios: ATE = ours_bag ATE / the best peer's ATE (lowest among the peers that kept track);
CPU = ours_live CPU-s/s / the cheapest peer's that kept track. On the mean row the best (the
cheapest) peer is the one with the lowest mean over the seeds among those that kept track on
every seed.
"""
import math


def _ok(col):
    return bool(col) and col.get("status") == "ok"


def _kept(col):
    return _ok(col) and bool(col.get("kept"))


def mean(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return sum(values) / len(values) if values else None


def best_peer(peer_cols, figure):
    """(peer key, value) of the lowest `figure` among the peers that kept track, or (None, None)."""
    cands = [(col[figure], key) for key, col in peer_cols.items()
             if _kept(col) and col.get(figure) is not None]
    if not cands:
        return None, None
    value, key = min(cands)
    return key, value


def ratio(ours, peer):
    if ours is None or peer is None or peer <= 0:
        return None
    return ours / peer


def seed_row(cols, peer_keys, targets):
    """Ratios and verdict for one seed. cols: {'ours_bag':..., 'ours_live':..., peer: ...}."""
    peers = {k: cols.get(k) for k in peer_keys}
    best_key, best_ate = best_peer(peers, "ate_rmse_m")
    cheap_key, cheap_cpu = best_peer(peers, "cpu_s_per_s")
    ours_bag, ours_live = cols.get("ours_bag") or {}, cols.get("ours_live") or {}
    row = {"peers_ran": sum(1 for c in peers.values() if _ok(c)),
           "best_peer": best_key, "best_ate_m": best_ate,
           "cheapest_peer": cheap_key, "cheapest_cpu": cheap_cpu,
           "ate_ratio": ratio(ours_bag.get("ate_rmse_m"), best_ate),
           "cpu_ratio": ratio(ours_live.get("cpu_s_per_s"), cheap_cpu)}
    row["met"] = verdict(row, bool(ours_bag.get("kept")), targets["error_ratio_per_seed"],
                         targets["cpu_ratio"])
    return row


def mean_row(seed_cols, peer_keys, targets):
    """seed_cols: list of per-seed cols dicts. Means of every column and the mean-row ratios."""
    def mean_col(key):
        cols = [c.get(key) for c in seed_cols]
        if not cols or not all(_ok(c) for c in cols):
            bad = next((c for c in cols if not _ok(c)), None)
            return {"status": (bad or {}).get("status", "missing"), "kept": False}
        return {"status": "ok", "kept": all(c.get("kept") for c in cols),
                "ate_rmse_m": mean([c.get("ate_rmse_m") for c in cols]),
                "cpu_s_per_s": mean([c.get("cpu_s_per_s") for c in cols]),
                "peak_rss_mb": mean([c.get("peak_rss_mb") for c in cols])}
    means = {k: mean_col(k) for k in ["ours_bag", "ours_live"] + list(peer_keys)}
    row = seed_row(means, peer_keys, dict(targets, error_ratio_per_seed=targets["error_ratio"]))
    return means, row


def verdict(row, ours_kept, max_ate_ratio, max_cpu_ratio):
    """'met', 'NOT met: ...' or 'no peer kept track' (then only ours keeping track counts)."""
    missed = []
    if not ours_kept:
        missed.append("ours lost track")
    if not row.get("peers_ran", 1):
        return "no peer ran; " + ("ours kept track" if ours_kept else "ours lost track")
    if row["best_ate_m"] is None and row["cheapest_cpu"] is None:
        return "no peer kept track; " + ("ours kept track" if ours_kept else "ours lost track")
    if row["ate_ratio"] is None or row["ate_ratio"] > max_ate_ratio:
        missed.append("ATE ratio > {:g}".format(max_ate_ratio))
    if row["cpu_ratio"] is None or row["cpu_ratio"] > max_cpu_ratio:
        missed.append("CPU ratio > {:g}".format(max_cpu_ratio))
    return "met" if not missed else "NOT met: " + ", ".join(missed)


def _cell(col):
    if not col:
        return "-"
    if not _ok(col):
        return col.get("status", "-").split(":")[0]
    ate = col.get("ate_rmse_m")
    return "{} / {} / {} / {}".format(
        "n/a" if ate is None else "{:.4f}".format(ate),
        "n/a" if col.get("cpu_s_per_s") is None else "{:.3f}".format(col["cpu_s_per_s"]),
        "n/a" if col.get("peak_rss_mb") is None else "{:.0f}".format(col["peak_rss_mb"]),
        "yes" if col.get("kept") else "**no**")


def _r(value):
    return "n/a" if value is None else "{:.2f}".format(value)


def table(cases, peers, targets):
    """Markdown table. cases: list of (case name, [(seed, cols), ...]); peers: [(key, label)]."""
    keys = [k for k, _ in peers]
    head = (["case", "seed", "ours run_bag", "ours live"] + [label for _, label in peers] +
            ["ATE ratio (best peer)", "CPU ratio (cheapest peer)", "met"])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, seeds in cases:
        rows = [(str(seed), cols, seed_row(cols, keys, targets)) for seed, cols in seeds]
        if len(seeds) > 1:
            means, mrow = mean_row([c for _, c in seeds], keys, targets)
            rows.append(("mean", means, mrow))
        for i, (label, cols, row) in enumerate(rows):
            label_of = dict(peers)
            lines.append("| " + " | ".join(
                [name if i == 0 else "", label, _cell(cols.get("ours_bag")),
                 _cell(cols.get("ours_live"))] + [_cell(cols.get(k)) for k in keys] +
                ["{} ({})".format(_r(row["ate_ratio"]), label_of.get(row["best_peer"], "-")),
                 "{} ({})".format(_r(row["cpu_ratio"]), label_of.get(row["cheapest_peer"], "-")),
                 row["met"]]) + " |")
    return "\n".join(lines)


def statuses(cases, peers):
    """Lines naming every peer column that did not run ('not found', 'unsupported', 'failed')."""
    out = []
    for name, seeds in cases:
        for seed, cols in seeds:
            for key, label in peers:
                col = cols.get(key) or {}
                if col and not _ok(col):
                    out.append("- `{}` seed {}: {}: {}".format(name, seed, label, col["status"]))
    return out


def lost_lines(cases, columns):
    """Lines naming every column that ran but did not keep track, with the rules it failed."""
    out = []
    for name, seeds in cases:
        for seed, cols in seeds:
            for key, label in columns:
                col = cols.get(key) or {}
                if _ok(col) and not col.get("kept"):
                    out.append("- `{}` seed {}: {}: {}".format(
                        name, seed, label, "; ".join(col.get("lost", [])) or "lost track"))
    return out
