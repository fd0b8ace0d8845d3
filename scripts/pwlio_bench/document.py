"""docs/BENCHMARK.md: machine, command, tables, definitions, profile, long run, plots."""
import datetime
import os
import platform

from . import report
from .suite import simulate_args

DEFINITIONS = """\
- **ATE RMSE / max**: translation error of the IMU-frame trajectory (`trajectory.tum`, every
  pose the runner writes) against the simulator's exact ground truth after SE(3) Umeyama
  alignment, poses associated within 10 ms; `scripts/evaluate`'s code (`pwlio_eval.evaluate`).
  **drift**: the aligned error of the last pose.
- **scan ms p50/p95/max**: the pipeline's own per-scan CPU time (`scan_cpu_ms_*` in
  `stats.json`: thread CPU time of downsampling, propagation, IMU and point updates and map
  insertion of that scan), not wall time, since the machine is shared.
- **CPU-s/s**: process CPU time of the whole `run_bag` (`cpu_seconds` in `stats.json`: bag
  reading, message conversion and the pipeline) per second of data. The peers' figures are
  CPU-s/s of their nodes at 1x playback.
- **RT x (CPU/wall)**: data seconds per process CPU second (the figure the 10x target is
  checked on: it does not depend on what else the machine runs) / per wall second
  (`real_time_factor` in `stats.json`, which does).
- **fused pts/s**: points that went into a point-to-plane update per data second
  (`points_fused` / `duration_s`).
- **peak RSS**: `run_bag`'s own peak, VmHWM from `/proc/<pid>/status` at the last 0.5 s
  sample (it misses only writing map.pcd at the end). `peak_rss_mb` of `stats.json` is the
  runner's VmHWM at its end; builds before 2026-12-13 reported getrusage ru_maxrss there, which
  Linux carries over exec(), so a runner forked from this Python script reported the script's
  ~70-95 MB. **RSS growth**: VmRSS of the `run_bag` process sampled from `/proc/<pid>/status` every 0.5 s by this script,
  at the end of the run minus at the first data minute (half the run when it is shorter than
  two minutes). The data time of a sample is estimated from the offset of the runner's read
  position in the bag (`pos` in `/proc/<pid>/fdinfo/<fd>`) as a fraction of the bag size
  (samples taken while rosbag opens the bag, when the offset sweeps the file for the index,
  count as data time 0),
  since the bag is written in time order at a near-constant byte rate (the bytes read,
  `rchar`, are no proxy: rosbag reads ~1.45x the bag, at a rate that changes along the run).
- **odom Hz**: poses in `trajectory.tum` per data second (first to last pose).
- **latency** (derived, not timed): from a point's timestamp to the odometry output that
  includes it, in the offline runner. A point at time t of a sweep [t0, t0+T] arrives in the
  message of the sweep end, so it waits t0+T-t; the pipeline fuses a point only once IMU data
  covers its time (up to one IMU period more for the last points); the poses of a scan are
  collected after the scan's processing. Median point: T/2 + half an IMU period + scan CPU
  p50; worst point: T + one IMU period + scan CPU max. A live node adds the driver's and the
  transport's delay; it does not contain the replay's own queueing.
- **CPU ms per scan over time** (plot): the process CPU time (`/proc/<pid>/stat` utime+stime)
  between two 0.5 s samples divided by the scans of data replayed in between. It includes bag
  reading and conversion; `stats.json` has only the per-scan p50/p95/max, not the series.
"""


LOOP_HEADER = "## Loop closure: the back-end off and on"
PEERS_HEADER = "## Ours beside the peers (same recordings, same invocation)"
NO_PEERS = ("The peers were not run in this invocation (`--no-peers`): no ratio to them is "
            "claimed. `scripts/benchmark --peers-ws WS` runs them beside ours.")


def machine():
    model = "unknown"
    try:
        with open("/proc/cpuinfo", "r", encoding="utf-8") as f:
            model = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    try:
        load = "{:.1f} {:.1f} {:.1f}".format(*os.getloadavg())
    except OSError:
        load = "n/a"
    return {"nproc": os.cpu_count(), "cpu": model, "kernel": platform.release(), "load": load}


def runs_list(runs):
    lines = ["Runs (`benchmark/suite.yaml`; config = `config/<name>.yaml` then the recording's "
             "`pointwise_lio.yaml`):", ""]
    for r in runs:
        lines.append("- `{}`: {}; config `{}`{}; `scripts/simulate {}`".format(
            r["name"], r.get("title", ""), r["config"],
            "".join(" `--set {}`".format(x) for x in r.get("set", [])),
            " ".join(simulate_args(r["simulate"]))))
    return "\n".join(lines)


def profile_section(profile):
    if profile is None:
        return "Not profiled in this invocation (`--profile RUN`)."
    rows, tool, run_name = profile
    if not rows:
        return "Profiling failed: " + tool
    lines = ["Flat profile of `run_bag` on the `{}` recording, {}; self time per "
             "function:".format(run_name, tool), "", "| self % | function |", "|---|---|"]
    lines += ["| {:.1f} | `{}` |".format(p, s.replace("|", "\\|")[:110]) for p, s in rows]
    return "\n".join(lines)


def write(path, ctx):
    """ctx: command, results, runs, targets, recordings, profile, long_results, plots, note."""
    m = machine()
    head, rows = report.table_rows(ctx["results"])
    rel = lambda p: os.path.relpath(p, os.path.dirname(path))  # noqa: E731
    parts = [
        "# Benchmark",
        "",
        "Generated by `{}` on {} UTC. Machine: `nproc` = {}, {}, Linux {}; load average at the "
        "end {} (the machine is shared with other jobs, so CPU time, not wall time, is the "
        "figure to read). All recordings are simulated (`scripts/simulate`, exact ground truth); "
        "every figure below is measured by this command, the peers' too (they run beside ours "
        "on the same recordings in the same invocation).".format(
            ctx["command"], datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"), m["nproc"],
            m["cpu"], m["kernel"], m["load"]),
        "", "## Results", "", report.md_table(head, rows), "", runs_list(ctx["runs"]), "",
        PEERS_HEADER, "", ctx.get("peers_text") or NO_PEERS, "",
        "Our own targets: replay >= {min_real_time_factor:g}x real time (CPU), tracked on the "
        "saturating run.".format(**ctx["targets"]), "",
        report.verdict_section(ctx["results"], ctx["runs"], ctx["targets"]), "",
        "## Saturated IMU: the check on and off (same recording)", "",
        report.saturation_section(ctx["results"]), "",
        "## What limits the speed now", "", ctx.get("limits_text", ""), "",
        profile_section(ctx.get("profile")), "",
        LOOP_HEADER, "", ctx.get("loop_text", ""), "",
        "## Long run: does memory stay flat?", "", ctx.get("long_text", ""), "",
        "## Plots", "",
    ]
    for kind, title in (("trajectories", "Trajectories, top view (aligned)"),
                        ("cpu", "CPU per scan over data time"), ("rss", "VmRSS over data time")):
        for prefix, plots in ctx["plots"]:
            if kind in plots:
                parts += ["{}{}:".format(title, prefix), "",
                          "![{}]({})".format(kind, rel(plots[kind])), ""]
    parts += ["## Definitions", "", DEFINITIONS, "## Recordings", "",
              report.recordings_section(ctx["recordings"]), "",
              "## Notes from the runs", "", report.notes_section(ctx["all_results"]), ""]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts))


def _replace_between(text, start, end, new):
    i = text.index(start) + len(start)
    j = text.index(end, i)
    return text[:i] + new + text[j:]


def _replace_line(text, prefix, new):
    lines = text.split("\n")
    hits = [k for k, l in enumerate(lines) if l.startswith(prefix)]
    if hits:
        lines[hits[0]] = new
    return "\n".join(lines)


def update_long(path, ctx):
    """Rewrites only the long run's parts of an existing BENCHMARK.md (its section, its line in
    the runs list and in the recordings table), leaving the other runs' figures as they were."""
    with open(path, "r", encoding="utf-8") as f:
        text = f.read()
    long_run = next(r for r in ctx["runs"] if r.get("long"))
    stamp = "Updated by `{}` on {} UTC (load average {}).\n\n".format(
        ctx["command"], datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"), machine()["load"])
    text = _replace_between(text, "## Long run: does memory stay flat?\n\n", "\n## Plots",
                            stamp + ctx["long_text"] + "\n")
    bullet = runs_list([long_run]).split("\n")[-1]
    text = _replace_line(text, "- `{}`:".format(long_run["name"]), bullet)
    rows = report.recordings_section(ctx["recordings"]).split("\n")
    row = next((r for r in rows if r.startswith("| {} |".format(long_run["name"]))), None)
    if row:
        text = _replace_line(text, "| {} |".format(long_run["name"]), row)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


QUOTED_SENTENCE = ("every figure below is measured by this command except the peers' figures, "
                   "which are quoted from issue 4 and were not measured here.")
OLD_PEERS_HEADER = "## Against the peers and the targets"


def update_peers(path, ctx):
    """Rewrites only the peers section of an existing BENCHMARK.md (and our own targets table
    after it), leaving every other figure as it was; the section replaces the quoted peers."""
    with open(path, "r", encoding="utf-8") as f:
        text = f.read()
    stamp = "Updated by `{}` on {} UTC (load average {}).\n\n".format(
        ctx["command"], datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"), machine()["load"])
    body = "\n".join([
        PEERS_HEADER, "", stamp + (ctx.get("peers_text") or NO_PEERS), "",
        "Our own targets: replay >= {min_real_time_factor:g}x real time (CPU), tracked on the "
        "saturating run.".format(**ctx["targets"]), "",
        report.verdict_section(ctx["results"], ctx["runs"], ctx["targets"]), "", ""])
    header = next((h for h in (PEERS_HEADER, OLD_PEERS_HEADER) if h in text), None)
    if header:
        i = text.index(header)
        j = text.index("\n## ", i + len(header)) + 1
        text = text[:i] + body + text[j:]
    else:
        i = text.index("## Saturated IMU")
        text = text[:i] + body + text[i:]
    text = text.replace(QUOTED_SENTENCE, "every figure below is measured by the command named "
                        "at its section, the peers' too (they run beside ours on the same "
                        "recordings).")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def update_loop(path, command, loop_text):
    """Rewrites only the loop-closure section of an existing BENCHMARK.md (added before the
    long-run section when missing), leaving every other figure as it was."""
    with open(path, "r", encoding="utf-8") as f:
        text = f.read()
    stamp = "Updated by `{}` on {} UTC (load average {}).\n\n".format(
        command, datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"), machine()["load"])
    body = LOOP_HEADER + "\n\n" + stamp + loop_text + "\n\n"
    if LOOP_HEADER in text:
        i = text.index(LOOP_HEADER)
        j = text.index("\n## ", i + len(LOOP_HEADER)) + 1
        text = text[:i] + body + text[j:]
    else:
        i = text.index("## Long run")
        text = text[:i] + body + text[i:]
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
