"""Running the tools: scripts/simulate (cached), scripts/run_bag under a /proc sampler."""
import os
import resource
import subprocess
import time

import yaml

from .suite import recording_key, simulate_args

SAMPLE_PERIOD_S = 0.5
TIME = "/usr/bin/time"  # GNU time, for the simulator's peak RSS
CLOCK_TICKS = os.sysconf("SC_CLK_TCK")


class RunError(Exception):
    pass


def _children_cpu_s():
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def ensure_recording(root, cache_dir, options, log):
    """Generates the recording once; returns (folder, meta dict, generation CPU s or None)."""
    folder = os.path.join(cache_dir, recording_key(options))
    done = os.path.join(folder, ".complete")
    if os.path.exists(done):
        return folder, _read_yaml(os.path.join(folder, "meta.yaml")), None
    os.makedirs(folder, exist_ok=True)
    cmd = [os.path.join(root, "scripts", "simulate")] + simulate_args(options) + [
        "--output", folder]
    log("  simulate: " + " ".join(cmd[1:]))
    cpu_before, wall_before = _children_cpu_s(), time.monotonic()
    rss_file = os.path.join(folder, ".simulate_maxrss_kb")
    timed = [TIME, "-f", "%M", "-o", rss_file] + cmd if os.path.exists(TIME) else cmd
    result = subprocess.run(timed, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        raise RunError("scripts/simulate failed ({}):\n{}".format(result.returncode,
                                                                  result.stdout[-2000:]))
    generation = {"cpu_s": _children_cpu_s() - cpu_before,
                  "wall_s": time.monotonic() - wall_before}
    if os.path.exists(rss_file):  # GNU time: a small parent, so its child's maxrss is its own
        with open(rss_file, "r", encoding="utf-8") as f:
            generation["peak_rss_mb"] = int(f.read().split()[-1]) / 1024.0
    with open(done, "w", encoding="utf-8") as f:
        yaml.safe_dump(generation, f)
    return folder, _read_yaml(os.path.join(folder, "meta.yaml")), generation


def generation_cost(folder):
    """The generation CPU/wall seconds recorded when the cached recording was made."""
    return _read_yaml(os.path.join(folder, ".complete")) or {}


def _read_yaml(path):
    with open(path, "r", encoding="utf-8") as f:
        return yaml.safe_load(f)


def _bag_position(pid, bag_path):
    """Offset of the run's read position in the bag (/proc/<pid>/fdinfo), or None.

    rosbag reads the messages in file order (after the index at the end, read at open), so the
    offset tracks the replayed data time. The bytes read (rchar) do not: rosbag reads up to 1.5x
    the bag, at a rate that changes along the run.
    """
    fd_dir = "/proc/{}/fd".format(pid)
    try:
        for fd in os.listdir(fd_dir):
            if os.path.realpath(os.path.join(fd_dir, fd)) == bag_path:
                with open("/proc/{}/fdinfo/{}".format(pid, fd), "r") as f:
                    return next(int(l.split()[1]) for l in f if l.startswith("pos:"))
    except (OSError, StopIteration, ValueError):
        pass
    return None


def _proc_sample(pid, bag_path):
    """(VmRSS MB, process CPU s, bag read offset, VmHWM MB) of a live process, or None.

    VmHWM is the peak RSS of the process's own memory since its last exec(). getrusage's
    ru_maxrss (run_bag's peak_rss_mb) is not: Linux keeps it across exec(), and a child forked
    from this Python process starts with this process's RSS, so it reports the benchmark's own
    memory (70-95 MB with numpy and matplotlib loaded) instead of run_bag's.
    """
    try:
        with open("/proc/{}/status".format(pid), "r") as f:
            status = {l.split(":")[0]: l.split()[1] for l in f if l.startswith(("VmRSS:",
                                                                                 "VmHWM:"))}
        rss_kb, hwm_kb = int(status["VmRSS"]), int(status["VmHWM"])
        with open("/proc/{}/stat".format(pid), "r") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        cpu_s = (int(fields[11]) + int(fields[12])) / CLOCK_TICKS  # utime + stime
    except (OSError, KeyError, IndexError, ValueError):
        return None
    return rss_kb / 1024.0, cpu_s, _bag_position(pid, bag_path), hwm_kb / 1024.0


def run_bag(root, recording, config, overrides, output, log):
    """Runs scripts/run_bag, sampling its RSS, CPU and read bytes every SAMPLE_PERIOD_S.

    Returns the samples as a list of (wall s, RSS MB, CPU s, bag offset, VmHWM MB).
    The bag offset of a sample before the bag is open (or after it is closed) is the last
    known one (0 before). scripts/run_bag
    exec()s the runner, so the sampled pid is run_bag itself after the environment set-up.
    """
    bag = os.path.realpath(os.path.join(recording, "data.bag"))
    cmd = [os.path.join(root, "scripts", "run_bag"), "--bag", bag,
           "--config", os.path.join(root, "config", config + ".yaml"),
           "--config", os.path.join(recording, "pointwise_lio.yaml"), "--output", output,
           "--quiet"]
    for item in overrides:
        cmd += ["--set", item]
    log("  run_bag: " + " ".join(os.path.relpath(c, root) if c.startswith(root) else c
                                 for c in cmd[1:]))
    os.makedirs(output, exist_ok=True)
    with open(os.path.join(output, "run_bag.log"), "w", encoding="utf-8") as out:
        proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT)
        start, samples, offset = time.monotonic(), [], 0
        while proc.poll() is None:
            sample = _proc_sample(proc.pid, bag)
            if sample:
                offset = sample[2] if sample[2] is not None else offset
                samples.append((time.monotonic() - start, sample[0], sample[1], offset,
                                sample[3]))
            time.sleep(SAMPLE_PERIOD_S)
    if proc.returncode != 0:
        with open(os.path.join(output, "run_bag.log"), "r", encoding="utf-8") as f:
            raise RunError("run_bag failed ({}):\n{}".format(proc.returncode, f.read()[-2000:]))
    return samples
