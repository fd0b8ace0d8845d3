"""scripts/benchmark: simulate (cached) -> run_bag -> evaluate for each run of the suite."""
import argparse
import json
import os
import shlex
import sys
import time

import yaml

from . import document, live, loops, plots, report, runner
from .figures import run_figures
from .peer_bench import PeerBench
from .peers import by_keys
from .limits import limits_text, long_text
from .profile import flat_profile
from .suite import SuiteError, load_suite, select_loop_runs, select_runs


def parse_args(argv, root):
    p = argparse.ArgumentParser(prog="scripts/benchmark", description=__doc__)
    p.add_argument("--suite", default=os.path.join(root, "benchmark", "suite.yaml"))
    p.add_argument("--only", metavar="NAME[,NAME]", help="run only these runs")
    p.add_argument("--quick", action="store_true", help="short durations (quick_duration)")
    p.add_argument("--seeds", metavar="S[,S]", type=lambda t: [int(x) for x in t.split(",")],
                   help="run only these of each run's `seeds:` (names stay <name>_s<seed>)")
    p.add_argument("--long", action="store_true", help="also the long recording (memory)")
    p.add_argument("--long-duration", type=float, metavar="S",
                   help="duration of the long recording (default: the suite's, 1800 s)")
    p.add_argument("--profile", metavar="RUN", help="flat-profile run_bag on this run's "
                   "recording (perf, else callgrind) for 'what limits the speed'")
    p.add_argument("--output", metavar="DIR", default=os.path.join(root, ".build", "bench_out"),
                   help="run outputs (trajectory, stats, logs)")
    p.add_argument("--cache", metavar="DIR", default=os.path.join(root, ".build", "bench_cache"),
                   help="recording cache")
    p.add_argument("--docs", metavar="DIR", default=os.path.join(root, "docs"),
                   help="where BENCHMARK.md and benchmark/*.png go")
    p.add_argument("--no-docs", action="store_true", help="print the table only")
    p.add_argument("--reuse-runs", action="store_true",
                   help="do not replay: recompute the figures from the outputs (stats.json, "
                   "trajectory.tum, proc_samples.json) of an earlier invocation")
    p.add_argument("--long-section-only", action="store_true",
                   help="run only the long recording and rewrite only its parts of "
                   "BENCHMARK.md (section, runs-list line, recordings row, long_*.png)")
    p.add_argument("--loop-section-only", action="store_true",
                   help="run only the loop-closure runs (suite 'loop_closure:', the back-end "
                   "off and on) and rewrite only the loop-closure section of BENCHMARK.md")
    p.add_argument("--peers-section-only", action="store_true",
                   help="run the main runs with the peers and rewrite only the peers section "
                   "of BENCHMARK.md (and its targets table), not the other sections")
    p.add_argument("--peers-ws", metavar="WS", default=os.environ.get("PWLIO_PEERS_WS"),
                   help="catkin workspace where the peers (Point-LIO, FAST-LIO2, DLIO) are built "
                   "(default $PWLIO_PEERS_WS); a peer not built there is reported 'not found'")
    p.add_argument("--peers", metavar="NAME[,NAME]", default="point_lio,fast_lio,dlio",
                   help="the peers to run beside ours")
    p.add_argument("--peer-rate", type=float, default=1.0, metavar="R",
                   help="rosbag play rate of the live runs (documented figures: 1)")
    p.add_argument("--peer-set", action="append", default=[], metavar="PEER:KEY=VALUE",
                   help="replace one generated peer parameter (e.g. point_lio:"
                   "point_filter_num=3; KEY a/b path in its parameters); for experiments: the "
                   "change is listed with the generated ones and the run's output folder is "
                   "the same, so do not mix such runs with --reuse-runs of plain ones")
    p.add_argument("--no-peers", action="store_true",
                   help="neither the peers nor our live run: run_bag only")
    return p.parse_args(argv)


def parse_overrides(items):
    """{peer key: {'a/b': value}} from --peer-set PEER:KEY=VALUE items (VALUE read as YAML)."""
    out = {}
    for item in items:
        peer, sep, rest = item.partition(":")
        key, eq, value = rest.partition("=")
        if not sep or not eq or not key.strip():
            raise ValueError("--peer-set '{}': expected PEER:KEY=VALUE".format(item))
        by_keys([peer])  # names the known peers when it is not one
        out.setdefault(peer, {})[key.strip()] = yaml.safe_load(value)
    return out


def log(text):
    print(text, flush=True)


def run_one(root, args, run, recordings, bench=None):
    folder, meta, generation = runner.ensure_recording(root, args.cache, run["simulate"], log)
    info = {"folder": folder, "generation": generation or runner.generation_cost(folder),
            "bag_mb": os.path.getsize(os.path.join(folder, "data.bag")) / 1e6}
    recordings.append((run["name"], info))
    output = os.path.join(args.output, run["name"])
    saved = os.path.join(output, "proc_samples.json")
    if args.reuse_runs and os.path.exists(saved):
        with open(saved, "r", encoding="utf-8") as f:
            samples = [tuple(x) for x in json.load(f)["samples"]]
        log("  reusing the outputs in " + output)
    else:
        samples = runner.run_bag(root, folder, run["config"], run.get("set", []), output, log)
    fig, series = run_figures(run, folder, meta, output, samples)
    with open(os.path.join(output, "figures.json"), "w", encoding="utf-8") as f:
        json.dump(fig, f, indent=2, default=str)
    with open(os.path.join(output, "proc_samples.json"), "w", encoding="utf-8") as f:
        json.dump({"columns": ["wall_s", "vmrss_mb", "cpu_s", "bag_offset", "vmhwm_mb"],
                   "samples": samples}, f)
    if bench is not None:
        bench.run(run, folder, fig, output, os.path.join(output, "live"))
    return fig, series


def main(argv, root):
    args = parse_args(argv, root)
    os.environ.setdefault("PWLIO_WS", os.path.join(root, ".build", "ws"))
    try:
        suite = load_suite(args.suite)
        suite.setdefault("targets", {}).setdefault("error_ratio_per_seed", 1.0)
        if args.long_section_only:
            args.only, args.long = suite["long"]["name"], True
        loop_runs = [] if args.peers_section_only else select_loop_runs(
            suite, args.only, args.quick)
        runs = [] if args.loop_section_only else select_runs(
            suite, args.only, args.quick, args.long, args.long_duration,
            extra_names={r["name"] for r in suite.get("loop_closure", [])},
            only_seeds=args.seeds)
        if args.loop_section_only and not loop_runs:
            raise SuiteError("no loop_closure runs selected")
    except SuiteError as e:
        print("error: {}".format(e), file=sys.stderr)
        return 2
    command = "scripts/benchmark " + " ".join(shlex.quote(a) for a in argv)
    bench = None
    if not args.no_peers and not args.long_section_only and not args.loop_section_only:
        try:
            bench = PeerBench(root, os.environ["PWLIO_WS"], args.peers_ws,
                              by_keys(args.peers.split(",")), args.peer_rate, True,
                              args.reuse_runs, log, parse_overrides(args.peer_set))
        except ValueError as e:
            print("error: --peers / --peer-set: {}".format(e), file=sys.stderr)
            return 2
        try:
            live.preflight(live.tool_env(os.environ["PWLIO_WS"]))
        except live.LiveError as e:
            print("error: {} (or pass --no-peers to skip the live runs)".format(e),
                  file=sys.stderr)
            return 2
    results, recordings, start = [], [], time.monotonic()
    for run in runs:
        log("[{}] {}".format(run["name"], run.get("title", "")))
        try:
            results.append(run_one(root, args, run, recordings, bench))
        except (runner.RunError, OSError, KeyError) as e:
            print("error: run {} failed: {}".format(run["name"], e), file=sys.stderr)
            return 1
        f = results[-1][0]
        log("  ATE {} m, {:.3f} CPU-s/s, {:.1f}x real time (CPU)".format(
            report._n(f["ate_rmse_m"], "{:.4f}"), f["cpu_s_per_s"], f["rtf_cpu"]))
    loop_figs = []
    for run in loop_runs:
        log("[{}] {}".format(run["name"], run.get("title", "")))
        try:
            run_one(root, args, run, recordings)
        except (runner.RunError, OSError, KeyError) as e:
            print("error: run {} failed: {}".format(run["name"], e), file=sys.stderr)
            return 1
        folder = dict(recordings)[run["name"]]["folder"]
        loop_figs.append(loops.loop_figures(run, folder, os.path.join(args.output, run["name"])))
        log("  " + json.dumps({k: loop_figs[-1].get(k) for k in ("odometry", "corrected")}))
    loop_text = loops.section(loop_figs, loop_runs)
    main_results = [r for r in results if not r[0]["name"].startswith("long")]
    long_results = [r for r in results if r[0]["name"].startswith("long")]
    if results:
        print("\n" + report.text_table(results))
    if bench is not None and bench.cases:
        print("\nOurs beside the peers (ATE m / CPU-s/s / peak RSS MB / kept track):\n" +
              bench.text_table(suite["targets"]))
    if loop_figs:
        print("\n" + loop_text)
    profile = None
    if args.profile:
        run = next((r for r in runs if r["name"] == args.profile), None)
        if run is None:
            print("error: --profile {}: not among the runs".format(args.profile), file=sys.stderr)
            return 2
        folder = dict(recordings)[run["name"]]["folder"]
        log("[profile] run_bag on {}".format(os.path.basename(folder)))
        rows, tool = flat_profile(root, os.environ["PWLIO_WS"], folder, run["config"])
        profile = (rows, tool, run["name"])
        for pct, sym in rows:
            log("  {:5.1f} %  {}".format(pct, sym[:100]))
    if args.no_docs:
        return 0
    png_dir = os.path.join(args.docs, "benchmark")
    if args.peers_section_only:
        document.update_peers(os.path.join(args.docs, "BENCHMARK.md"), {
            "command": command, "results": main_results, "runs": runs,
            "targets": suite["targets"],
            "peers_text": bench.section(suite["targets"], args.docs) if bench and bench.cases
            else None})
        log("\nupdated the peers section in {} ({:.0f} s)".format(
            args.docs, time.monotonic() - start))
        return 0
    if args.loop_section_only:
        document.update_loop(os.path.join(args.docs, "BENCHMARK.md"), command, loop_text)
        log("\nupdated the loop-closure section in {} ({:.0f} s)".format(
            args.docs, time.monotonic() - start))
        return 0
    if args.long_section_only:
        plots.all_plots(long_results, png_dir, "long_")
        document.update_long(os.path.join(args.docs, "BENCHMARK.md"), {
            "command": command, "runs": runs, "recordings": recordings,
            "long_text": long_text(long_results, recordings)})
        log("\nupdated the long run in {} ({:.0f} s)".format(args.docs, time.monotonic() - start))
        return 0
    plot_sets = [("", plots.all_plots(main_results, png_dir))]
    if long_results:
        plot_sets.append((" (long run)", plots.all_plots(long_results, png_dir, "long_")))
    ctx = {"command": command, "results": main_results, "all_results": results,
           "runs": runs, "targets": suite["targets"], "recordings": recordings,
           "profile": profile, "plots": plot_sets,
           "peers_text": bench.section(suite["targets"], args.docs) if bench and bench.cases
           else None,
           "limits_text": limits_text(main_results, profile), "loop_text": loop_text,
           "long_text": long_text(long_results, recordings)}
    path = os.path.join(args.docs, "BENCHMARK.md")
    document.write(path, ctx)
    log("\nwrote {} and {} ({:.0f} s)".format(path, png_dir, time.monotonic() - start))
    return 0
