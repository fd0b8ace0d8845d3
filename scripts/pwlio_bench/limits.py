"""Generated text for 'what limits the speed now' and for the long run."""

# (group, substrings of a symbol), first match wins; order matters.
GROUPS = [
    ("map k-NN search / insert (ikd_tree)", ("IkdTree", "ikd", "Ikd", "knn", "Knn", "nearest",
                                             "Nearest", "KdTree", "kdtree")),
    ("plane fit and point update", ("plane", "Plane", "selfadjoint", "SelfAdjoint", "update",
                                    "Update", "residual")),
    ("propagation / IMU update", ("propagat", "Propagat", "ransition", "imu", "Imu",
                                  "predict")),
    ("SO(3) operations", ("so3::",)),
    ("downsampling / voxel grid", ("voxel", "Voxel", "downsampl", "Downsampl", "preprocess")),
    ("message conversion / bag reading", ("Cloud", "cloud", "convert", "Livox", "PointCloud2",
                                          "rosbag", "deserial", "serializ", "Bag", "bz2",
                                          "lz4", "read", "_copy_to_iter", "copy_user")),
    ("memory allocation / copies", ("malloc", "free", "memcpy", "memmove", "operator new",
                                    "operator delete", "_int_")),
    ("math library", ("sqrt", "sin", "cos", "atan", "exp", "Eigen")),
]


def group_of(symbol):
    for name, keys in GROUPS:
        if any(k in symbol for k in keys):
            return name
    return "other"


def limits_text(results, profile):
    """Where the time goes: the pipeline's share of the process CPU and the profile groups."""
    lines = []
    for f, _ in results:
        pipeline_s = f["scan_ms_p50"] * f["scans"] / 1000.0  # median-based estimate
        if f["cpu_s"] > 0:
            lines.append("- `{}`: the pipeline takes ~{:.0f} % of the process CPU (estimate: "
                         "scan p50 x scans = {:.1f} s of {:.1f} s); the rest is bag reading, "
                         "message conversion and output.".format(
                             f["name"], 100.0 * pipeline_s / f["cpu_s"], pipeline_s, f["cpu_s"]))
    if profile and profile[0]:
        totals = {}
        for pct, sym in profile[0]:
            totals[group_of(sym)] = totals.get(group_of(sym), 0.0) + pct
        ranked = sorted(totals.items(), key=lambda kv: -kv[1])
        lines.append("")
        lines.append("Profile of the `{}` run grouped by kind (self time summed over the "
                     "functions listed below, each >= 0.5 % of all samples): {}.".format(
                         profile[2], "; ".join("{} {:.0f} %".format(g, p) for g, p in ranked)))
        top = ", ".join("`{}` ({:.0f} %)".format(s.split("(")[0].split("<")[0].strip()[-60:], p)
                        for p, s in profile[0][:3])
        lines.append("The hottest functions: {}.".format(top))
    return "\n".join(lines)


def long_text(long_results, recordings):
    """The long run's memory and map figures, or how to run it."""
    if not long_results:
        return ("Not run in this invocation: `scripts/benchmark --long [--long-duration S]` "
                "generates the long recording (cached) and reports VmRSS over the run.")
    f, series = long_results[0]
    info = dict(recordings).get(f["name"], {})
    gen = info.get("generation") or {}
    rss = f["rss"] or {}
    early = rss.get("early_mb", 0.0)
    growth_pct = 100.0 * rss.get("growth_mb", 0.0) / early if early else 0.0
    return ("`{}`: {:.0f} s of data ({}), bag {:.0f} MB, generated in {} CPU s / {} wall s{}. "
            "run_bag VmRSS {:.1f} MB at {:.0f} s of data, {:.1f} MB at the end ({:+.1f} MB, "
            "{:+.1f} %: {} the 10 % of issue 7), peak (VmHWM) {}; map {} points at the end; "
            "ATE RMSE {} m over {:.0f} m; {:.3f} CPU-s/s."
            .format(f["name"], f["data_s"], f["title"], info.get("bag_mb", 0.0),
                    _f(gen.get("cpu_s")), _f(gen.get("wall_s")), _gen_rss(gen), early,
                    rss.get("mark_s", 0.0), rss.get("end_mb", 0.0), rss.get("growth_mb", 0.0),
                    growth_pct, "within" if abs(growth_pct) <= 10.0 else "**outside**",
                    _f(f["peak_rss_mb"], "{:.1f} MB"), _f(f.get("map_points")),
                    _f(f["ate_rmse_m"], "{:.3f}"), f["path_m"] or 0.0, f["cpu_s_per_s"])
            + tum_note(f)
            + " The runner's own `peak_rss_mb` in stats.json: {:.0f} MB (run_bag now reads its "
            "VmHWM; older builds reported getrusage ru_maxrss, which Linux keeps across exec(), "
            "i.e. the RSS of the Python process the runner was forked from).".format(
                f.get("runner_peak_rss_mb") or 0.0)
            + _opening_note(series)
            + "\n\nrun_bag's memory over the run (0.5 s /proc samples):\n\n"
            + rss_over_time(series))


def rss_over_time(series, marks=(60, 300, 600, 900, 1200, 1500, 1800, 2400, 3000, 3600)):
    """Markdown table: run_bag's sampled VmRSS (and VmHWM) at data-time marks and at the end."""
    progress, samples = series.get("progress"), series.get("samples") or []
    if progress is None or not samples:
        return ""
    rows = ["| data s | VmRSS MB | VmHWM MB |", "|---|---|---|"]
    end = float(progress[-1])
    picks = [m for m in marks if m < end - 30] + [end]
    for mark in picks:
        i = min(int(sum(1 for p in progress if p < mark)), len(samples) - 1)
        hwm = samples[i][4] if len(samples[i]) > 4 else float("nan")
        rows.append("| {:.0f} | {:.1f} | {:.1f} |".format(mark, samples[i][1], hwm))
    return "\n".join(rows)


def _opening_note(series):
    """The RSS reached before the first message is replayed (rosbag's index, read at open)."""
    progress, samples = series.get("progress"), series.get("samples") or []
    if progress is None or not samples:
        return ""
    first = next((i for i, p in enumerate(progress) if p > 0), None)
    if first is None:
        return ""
    return (" VmRSS was already {:.1f} MB when the first messages were replayed: rosbag reads "
            "the index of every message in the bag when it opens it, so this part grows with "
            "the bag's length but not during the replay.".format(samples[first][1]))


def _gen_rss(gen):
    mb = gen.get("peak_rss_mb")
    return "" if mb is None else ", peak RSS {:.0f} MB".format(mb)


def tum_note(f):
    """The trajectory file: run_bag streams it to disk, so it adds nothing to the RSS."""
    tum_mb = f.get("tum_mb")
    if not tum_mb:
        return ""
    return (" trajectory.tum ({:.1f} MB) is streamed to disk as the run goes, so it does not "
            "add to the RSS.".format(tum_mb))


def _f(value, fmt="{:.0f}"):
    return "n/a" if value is None else fmt.format(value)
