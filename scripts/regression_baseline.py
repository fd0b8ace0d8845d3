#!/usr/bin/python3
"""Rewrites test/regression/baseline.yaml from the figures the bag regression suite measured,
and prints what changed (scripts/test --update-baseline runs it after the suite).

  regression_baseline.py --results DIR --baseline FILE --cases FILE [--dry-run]

DIR holds one <case>.yaml per case, written by test_regression_bag_suite_test. Every case of
the case list must have one, except the cases the suite may skip (a layout simulate lacks, a real
clip not found): their old entry is kept, and said so.

Margin rule (docs/REGRESSION.md). The compared figure is the mean over the seeds of a case;
runs are deterministic for a given binary, so the mean moves only when the code or the data
does. A change that is not meant to alter the accuracy still redraws the errors of each seed,
by about the seed-to-seed spread sigma, so the mean moves by about sigma / sqrt(n):
  margin = clamp(3 sigma / sqrt(n), floor x measured, cap x measured)
  ATE                    floor 10 %, cap 25 %  (a 30 % worse ATE always fails)
  end drift, rotation    floor 10 %, cap 100 % (at most 2x)
  points fused, poses    floor 2 %,  cap 10 %  (lower limits: fewer is the regression)
Counts the adapters and the data fix (scans, points accepted, refusals, saturated IMU
channel-samples) are compared exactly, per seed.
"""
import argparse
import json
import math
import os
import sys

import yaml

UPPER = {"ate_m": (0.10, 0.25), "end_drift_m": (0.10, 1.0), "rotation_deg": (0.10, 1.0)}
LOWER = {"points_fused": (0.02, 0.10), "poses": (0.02, 0.10)}
EXACT = ["scans", "scans_refused", "points", "imu_refused", "saturated_gyro", "saturated_accel"]
REAL_EXACT = ["scans", "scans_refused", "points", "imu_samples", "imu_refused"]

HEADER = """\
# Bag regression baseline: what each case of test/regression/bag_cases.yaml is held to
# (test_regression_bag_suite_test, docs/REGRESSION.md). Written by `scripts/test --update-baseline`
# (scripts/regression_baseline.py); a change of it is a reviewed commit that gives its reason.
# simulated.<case>: mean over the seeds of each figure; upper: fails above measured + margin,
# lower: fails below measured - margin; margin = clamp(3 sigma / sqrt(n), floor, cap) x measured
# with floor/cap 10/25 % (ATE), 10/100 % (end drift, rotation), 2/10 % (points fused, poses);
# exact: per seed, must be equal. real.<clip>: exact counts and the point-time decision.
"""


def mean_sigma(values):
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, 0.0
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))


def margin(values, floor, cap):
    """The margin of the mean of `values` (see the module docstring)."""
    mean, sigma = mean_sigma(values)
    spread = 3.0 * sigma / math.sqrt(len(values))
    return mean, sigma, min(max(spread, floor * abs(mean)), cap * abs(mean))


def bound_entry(values, floor, cap):
    mean, sigma, m = margin(values, floor, cap)
    return {"measured": mean, "margin": m, "sigma": sigma, "per_seed": list(values)}


def simulated_entry(result):
    seeds = result["seeds"]
    column = lambda name: [s[name] for s in seeds]  # noqa: E731
    return {
        "seeds": [s["seed"] for s in seeds],
        "upper": {k: bound_entry(column(k), *fl) for k, fl in UPPER.items()},
        "lower": {k: bound_entry(column(k), *fl) for k, fl in LOWER.items()},
        "exact": {k: [int(v) for v in column(k)] for k in EXACT},
    }


def real_entry(result):
    entry = {"exact": {k: int(result[k]) for k in REAL_EXACT}}
    entry["point_times"] = result["point_times"]
    return entry


def number(v):
    if isinstance(v, int):
        return str(v)
    return "%.6g" % v


def flow(values):
    return "[" + ", ".join(number(v) for v in values) + "]"


def format_baseline(baseline):
    """The baseline as YAML text, one line per figure (stable order, readable diffs)."""
    lines = [HEADER.rstrip("\n"), "simulated:"]
    for name in sorted(baseline["simulated"]):
        case = baseline["simulated"][name]
        lines += ["  %s:" % name, "    seeds: %s" % flow(case["seeds"])]
        for section in ("upper", "lower"):
            lines.append("    %s:" % section)
            for fig, e in case[section].items():
                lines.append("      %s: {measured: %s, margin: %s, sigma: %s, per_seed: %s}" % (
                    fig, number(e["measured"]), number(e["margin"]), number(e["sigma"]),
                    flow(e["per_seed"])))
        lines.append("    exact:")
        for fig, values in case["exact"].items():
            lines.append("      %s: %s" % (fig, flow(values)))
    lines.append("real:")
    for name in sorted(baseline["real"]):
        case = baseline["real"][name]
        lines.append("  %s:" % name)
        lines.append("    exact: {%s}" % ", ".join(
            "%s: %s" % (k, number(v)) for k, v in case["exact"].items()))
        # A JSON string is a YAML double-quoted scalar.
        lines.append("    point_times: %s" % json.dumps(case["point_times"]))
    return "\n".join(lines) + "\n"


def describe_changes(old, new):
    """Lines saying what changed between two baselines (figure: old -> new)."""
    out = []
    for kind in ("simulated", "real"):
        before, after = old.get(kind) or {}, new.get(kind) or {}
        for name in sorted(set(before) | set(after)):
            if name not in after:
                out.append("%s: removed" % name)
                continue
            if name not in before:
                out.append("%s: new case" % name)
                continue
            out += ["%s %s" % (name, line) for line in case_changes(before[name], after[name])]
    return out


def case_changes(a, b):
    out = []
    for section in ("upper", "lower"):
        for fig, e in (b.get(section) or {}).items():
            old = (a.get(section) or {}).get(fig)
            if old is None:
                out.append("%s: new figure, %s" % (fig, number(e["measured"])))
            elif number(old["measured"]) != number(e["measured"]) or \
                    number(old["margin"]) != number(e["margin"]):
                change = 100.0 * (e["measured"] - old["measured"]) / old["measured"] \
                    if old["measured"] else float("inf")
                out.append("%s: %s -> %s (%+.1f %%), margin %s -> %s" % (
                    fig, number(old["measured"]), number(e["measured"]), change,
                    number(old["margin"]), number(e["margin"])))
    for fig, values in (b.get("exact") or {}).items():
        old = (a.get("exact") or {}).get(fig)
        if old != values:
            out.append("%s: %s -> %s" % (fig, old, values))
    if a.get("point_times") != b.get("point_times"):
        out.append("point_times: %r -> %r" % (a.get("point_times"), b.get("point_times")))
    if a.get("seeds") != b.get("seeds"):
        out.append("seeds: %s -> %s" % (a.get("seeds"), b.get("seeds")))
    return out


def load_yaml(path):
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return yaml.safe_load(f) or {}


def rebuild(cases, results_dir, old):
    """The new baseline from the results; returns (baseline, missing, kept)."""
    new = {"simulated": {}, "real": {}}
    missing, kept = [], []
    for kind, entry in (("simulated", simulated_entry), ("real", real_entry)):
        for case in cases.get(kind) or []:
            name = case["name"]
            path = os.path.join(results_dir, name + ".yaml")
            result = load_yaml(path) if os.path.exists(path) else None
            if result and result.get("experiment"):
                raise SystemExit("regression_baseline: %s was run with the experiment overrides "
                                 "%s (PWLIO_BAG_SET): not a baseline" % (path, result["experiment"]))
            if result:
                new[kind][name] = entry(result)
            elif (case.get("requires_option") or kind == "real") and \
                    name in (old.get(kind) or {}):
                new[kind][name] = old[kind][name]
                kept.append(name)
            elif not case.get("requires_option"):
                missing.append(name)
    return new, missing, kept


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--results", required=True, help="folder of <case>.yaml results")
    p.add_argument("--baseline", required=True, help="baseline.yaml to rewrite")
    p.add_argument("--cases", required=True, help="bag_cases.yaml")
    p.add_argument("--dry-run", action="store_true", help="print the changes, write nothing")
    args = p.parse_args(argv)
    old = load_yaml(args.baseline)
    new, missing, kept = rebuild(load_yaml(args.cases), args.results, old)
    for name in missing:
        print("regression_baseline: no results for case %s (did it fail to run?)" % name)
    for name in kept:
        print("regression_baseline: %s was skipped; its old entry is kept" % name)
    changes = describe_changes(old, new)
    print("regression_baseline: %d change(s) in %s" % (len(changes), args.baseline))
    for line in changes:
        print("  " + line)
    if missing:
        print("regression_baseline: not rewritten (cases without results)")
        return 1
    if not args.dry_run:
        with open(args.baseline, "w") as f:
            f.write(format_baseline(new))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
