"""Loading benchmark/suite.yaml: runs, their simulate options and the recording cache key."""
import hashlib
import json

import yaml


class SuiteError(Exception):
    pass


def load_suite(path):
    """Returns the parsed suite dict; raises SuiteError naming the file and the problem."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            suite = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise SuiteError("cannot read suite '{}': {}".format(path, e)) from e
    if not isinstance(suite, dict) or not isinstance(suite.get("runs"), list):
        raise SuiteError("suite '{}' needs a 'runs:' list".format(path))
    for run in (suite["runs"] + ([suite["long"]] if suite.get("long") else []) +
                suite.get("loop_closure", [])):
        for key in ("name", "simulate", "config"):
            if key not in run:
                raise SuiteError("suite '{}': a run lacks '{}': {}".format(path, key, run))
    return suite


def expand_seeds(runs, only_seeds=None):
    """One run per seed of a run's `seeds: [1, 2, 3]` (the simulate seed; the recording cache key
    includes it). A run of several seeds is named <name>_s<seed>; `case` is the suite name and
    `seed` the seed of every run (the simulate options' seed without a `seeds:` list).
    `only_seeds` (--seeds): keep only these of each list's seeds (names unchanged)."""
    out = []
    for r in runs:
        seeds = r.get("seeds")
        if seeds is None:
            out.append(dict(r, case=r["name"], seed=r["simulate"].get("seed")))
            continue
        if not isinstance(seeds, list) or not seeds or not all(isinstance(s, int) for s in seeds):
            raise SuiteError("run '{}': seeds must be a non-empty list of integers, got {!r}"
                             .format(r["name"], seeds))
        for s in seeds:
            if only_seeds and s not in only_seeds:
                continue
            name = r["name"] if len(seeds) == 1 else "{}_s{}".format(r["name"], s)
            out.append(dict(r, name=name, case=r["name"], seed=s,
                            simulate=dict(r["simulate"], seed=s)))
    return out


def select_runs(suite, only=None, quick=False, long_run=False, long_duration=None,
                extra_names=(), only_seeds=None):
    """The runs to execute (one per seed), with --quick durations applied and the long run
    appended. `extra_names`: names --only may also give that other selections take."""
    runs = [dict(r) for r in suite["runs"]]
    if only:
        names = set(only.split(","))
        unknown = (names - {r["name"] for r in runs} - {suite.get("long", {}).get("name")} -
                   set(extra_names))
        if unknown:
            raise SuiteError("unknown run(s) {}; the suite has: {}".format(
                ", ".join(sorted(unknown)), ", ".join(r["name"] for r in runs)))
        runs = [r for r in runs if r["name"] in names]
        if suite.get("long") and suite["long"]["name"] in names:
            long_run = True
    if quick:
        for r in runs:
            r["simulate"] = dict(r["simulate"], duration=r.get("quick_duration", 10))
    runs = expand_seeds(runs, only_seeds)
    if long_run and suite.get("long"):
        r = dict(suite["long"], long=True, case=suite["long"]["name"])
        if long_duration:  # 600.0 and 600 name the same recording
            duration = int(long_duration) if float(long_duration).is_integer() else long_duration
            r["simulate"] = dict(r["simulate"], duration=duration)
        runs.append(r)
    return runs


def select_loop_runs(suite, only=None, quick=False):
    """The loop-closure runs (suite 'loop_closure:'): all of them, or those --only names."""
    runs = [dict(r) for r in suite.get("loop_closure", [])]
    if only:
        names = set(only.split(","))
        runs = [r for r in runs if r["name"] in names]
    if quick:
        for r in runs:
            r["simulate"] = dict(r["simulate"], duration=r.get("quick_duration", 60))
    return runs


def simulate_args(options):
    """scripts/simulate arguments for a `simulate:` dict (true flags become bare switches)."""
    args = []
    for key in sorted(options):
        value = options[key]
        flag = "--" + key.replace("_", "-")
        if value is True:
            args.append(flag)
        elif value is not False and value is not None:
            args += [flag, str(value)]
    return args


def recording_key(options):
    """Cache folder name: <scene>_<trajectory>_<lidar>_<duration>s-<hash of all options>."""
    digest = hashlib.sha1(json.dumps(options, sort_keys=True).encode()).hexdigest()[:10]
    return "{}_{}_{}_{:g}s-{}".format(options.get("scene", "campus"),
                                      options.get("trajectory", "handheld"),
                                      options.get("lidar", "ouster_os1_64"),
                                      float(options.get("duration", 20)), digest)
