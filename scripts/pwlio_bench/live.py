"""Live runs as a user makes them: a roscore on its own free port, /use_sim_time, a roslaunch of
the odometry node, `rosbag play --clock` at 1x, the odometry topic recorded to TUM; the node's
processes (the launched ones, not roslaunch itself) sampled in /proc until they exit."""
import os
import shutil
import signal
import socket
import subprocess
import time

from . import odom_recorder

SAMPLE_PERIOD_S = 0.5
CLOCK_TICKS = os.sysconf("SC_CLK_TCK")
RECORDER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "odom_recorder.py")
START_TIMEOUT_S = 60.0   # the node must subscribe to both topics within this
SETTLE_S = 2.0           # after the bag ends, at least this long for the queued scans,
IDLE_WINDOW_S = 1.0      # and until no odometry arrived for this long
SETTLE_MAX_S = 120.0     # (a node that fell behind on a loaded machine catches up; a busy-
                         # polling node such as FAST-LIO's 5 kHz loop is never CPU-idle)
STOP_TIMEOUT_S = 20.0
# The ROS tools a live run starts and the Debian 12 package of each (scripts/setup installs them).
TOOL_PACKAGES = (("roscore", "python3-roslaunch"), ("roslaunch", "python3-roslaunch"),
                 ("rosparam", "python3-rosparam"), ("rosbag", "python3-rosbag"))


class LiveError(Exception):
    pass


def tool_env(ws):
    """The environment the live runs' tools see: the workspace's once it is built (ours is built
    on demand by the first run_bag), else this process's with Debian's /usr/bin first."""
    if os.path.exists(os.path.join(ws, "devel", "setup.bash")):
        return workspace_env(ws)
    return dict(os.environ, PATH="/usr/bin:/bin:" + os.environ.get("PATH", ""))


def preflight(env):
    """Raises LiveError naming every missing tool or Python module (and its Debian package)
    a live run needs: the ROS tools it starts and the imports of the odometry recorder."""
    problems = ["'{}' not found in PATH: install the Debian package {}".format(tool, pkg)
                for tool, pkg in TOOL_PACKAGES if shutil.which(tool, path=env.get("PATH"))
                is None]
    r = subprocess.run(["/usr/bin/python3", RECORDER, "--check"], env=env, text=True,
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if r.returncode != 0:
        problems.append(r.stderr.strip().replace("odom_recorder: ", "odometry recorder: ") or
                        "the odometry recorder's import check failed ({})".format(r.returncode))
    if problems:
        raise LiveError("a live run cannot start: " + "; ".join(problems) +
                        " (scripts/setup installs them all)")


def _recorder_died(rec, log_path):
    """LiveError text for an odometry recorder that exited, with the last line of its log."""
    try:
        with open(log_path, "r", encoding="utf-8") as f:
            lines = [line.strip() for line in f if line.strip()]
    except OSError:
        lines = []
    hint = lines[-1] if lines else "no output"
    if rec.returncode == odom_recorder.MISSING_EXIT:
        return "a live run cannot start: " + hint.replace("odom_recorder: ", "")
    return "the odometry recorder exited ({}): {} (see {})".format(rec.returncode, hint,
                                                                  log_path)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def workspace_env(ws, base=None):
    """The environment after `source <ws>/devel/setup.bash` (ROS_PACKAGE_PATH, libraries)."""
    setup = os.path.join(ws, "devel", "setup.bash")
    if not os.path.exists(setup):
        raise LiveError("{} missing: build the workspace first".format(setup))
    out = subprocess.run(["bash", "-c", "source '{}' >/dev/null 2>&1 && env -0".format(setup)],
                         stdout=subprocess.PIPE, env=base or os.environ, check=True).stdout
    env = dict(kv.split("=", 1) for kv in out.decode().split("\0") if "=" in kv)
    env["PATH"] = "/usr/bin:/bin:" + env.get("PATH", "")
    return env


def _children_map():
    kids = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/{}/stat".format(d), "r") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        kids.setdefault(ppid, []).append(int(d))
    return kids


def descendants(pid):
    kids, out, todo = _children_map(), [], [pid]
    while todo:
        for c in kids.get(todo.pop(), []):
            out.append(c)
            todo.append(c)
    return out


def proc_usage(pid):
    """(CPU s = utime+stime, VmHWM MB, VmRSS MB, command name) of a live process, or None."""
    try:
        with open("/proc/{}/stat".format(pid), "r") as f:
            text = f.read()
        comm = text[text.index("(") + 1:text.rindex(")")]
        fields = text.rsplit(")", 1)[1].split()
        cpu = (int(fields[11]) + int(fields[12])) / CLOCK_TICKS
        status = {}
        with open("/proc/{}/status".format(pid), "r") as f:
            for line in f:
                if line.startswith(("VmHWM:", "VmRSS:")):
                    status[line.split(":")[0]] = int(line.split()[1]) / 1024.0
    except (OSError, ValueError, IndexError):
        return None
    return cpu, status.get("VmHWM", 0.0), status.get("VmRSS", 0.0), comm


class ProcessSampler:
    """Per-pid last CPU s and peak VmHWM of the descendants of a launcher (roslaunch), excluding
    the launcher and any process whose command name is in `exclude` (Python tooling)."""

    def __init__(self, launcher_pid,
                 exclude=("roslaunch", "python3", "rosmaster", "rosout", "rosversion")):
        self.launcher, self.exclude = launcher_pid, exclude
        self.cpu, self.hwm, self.names = {}, {}, {}

    def sample(self):
        for pid in descendants(self.launcher):
            u = proc_usage(pid)
            if u is None or u[3] in self.exclude:
                continue
            self.cpu[pid] = max(self.cpu.get(pid, 0.0), u[0])
            self.hwm[pid] = max(self.hwm.get(pid, 0.0), u[1])
            self.names[pid] = u[3]

    def totals(self):
        return {"cpu_s": sum(self.cpu.values()), "peak_rss_mb": sum(self.hwm.values()),
                "processes": sorted(set(self.names.values()))}


def _start(cmd, env, log_path, **kw):
    log = open(log_path, "w", encoding="utf-8")
    return subprocess.Popen(cmd, env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True, **kw), log


def _stop(proc, timeout=STOP_TIMEOUT_S):
    """SIGINT to the process group we started, then SIGTERM, then SIGKILL."""
    if proc.poll() is not None:
        return
    for sig, wait in ((signal.SIGINT, timeout), (signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(wait)
            return
        except subprocess.TimeoutExpired:
            continue


def _subscribed(env, topics):
    """True when every topic has a subscriber other than the recorder (rostopic info)."""
    import xmlrpc.client
    try:
        master = xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"])
        _, _, state = master.getSystemState("/pwlio_bench")
    except (OSError, xmlrpc.client.Error):
        return False
    subs = {t: [n for n in nodes if "odom_recorder" not in n] for t, nodes in state[1]}
    return all(subs.get(t) for t in topics)


def _wait_master(env, proc, timeout=30.0):
    import xmlrpc.client
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if proc.poll() is not None:
            raise LiveError("roscore exited ({})".format(proc.returncode))
        try:
            xmlrpc.client.ServerProxy(env["ROS_MASTER_URI"]).getPid("/pwlio_bench")
            return
        except OSError:
            time.sleep(0.3)
    raise LiveError("roscore did not answer within {:.0f} s".format(timeout))


def _settle(sampler, node, odom_path):
    """Waits after the replay until the node has published its last odometry (it may still be
    working off its queue): no new odometry for IDLE_WINDOW_S, at least SETTLE_S."""
    start = last_change = time.monotonic()
    size = -1
    while node.poll() is None and time.monotonic() - start < SETTLE_MAX_S:
        sampler.sample()
        now = time.monotonic()
        new = os.path.getsize(odom_path) if os.path.exists(odom_path) else 0
        if new != size:
            size, last_change = new, now
        if now - start >= SETTLE_S and now - last_change >= IDLE_WINDOW_S:
            return
        time.sleep(SAMPLE_PERIOD_S / 2)


def run_live(launch_args, env, bag, topics, odom_topic, output, rate=1.0, log=print,
             data_end=None):
    """One live run. launch_args: roslaunch arguments (a launch file path, or package + file and
    args). Records odom_topic to <output>/odometry_raw.tum. Returns a dict of figures of the
    run: cpu_s, peak_rss_mb, processes, wall_s, bag_wall_s, error (None when it ran).
    data_end: the bag's last data time; after the replay /clock goes on from it (see
    odom_recorder.py) while the node works off its queue."""
    os.makedirs(output, exist_ok=True)
    port = free_port()
    env = dict(env, ROS_MASTER_URI="http://localhost:{}".format(port), ROS_HOSTNAME="localhost")
    env.pop("ROS_IP", None)
    started, result = [], {"error": None}
    try:
        core, _ = _start(["roscore", "-p", str(port)], env, os.path.join(output, "roscore.log"))
        started.append(core)
        _wait_master(env, core)
        subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=env, check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        rec_log = os.path.join(output, "recorder.log")
        rec, _ = _start(["/usr/bin/python3", RECORDER, "--topic", odom_topic, "--output",
                         os.path.join(output, "odometry_raw.tum")], env, rec_log)
        started.append(rec)
        node, _ = _start(["roslaunch", "--wait"] + list(launch_args), env,
                         os.path.join(output, "node.log"))
        started.append(node)
        sampler = ProcessSampler(node.pid)
        end = time.monotonic() + START_TIMEOUT_S
        while not _subscribed(env, topics):
            if rec.poll() is not None:
                raise LiveError(_recorder_died(rec, rec_log))
            if node.poll() is not None or time.monotonic() > end:
                raise LiveError("the node did not subscribe to {} within {:.0f} s (see {})"
                                .format(", ".join(topics), START_TIMEOUT_S,
                                        os.path.join(output, "node.log")))
            sampler.sample()
            time.sleep(0.2)
        time.sleep(1.0)  # let the subscriber connections settle before the first message
        t0 = time.monotonic()
        play, _ = _start(["rosbag", "play", "--clock", "-q", "-r", "{:g}".format(rate), bag],
                         env, os.path.join(output, "rosbag_play.log"))
        started.append(play)
        while play.poll() is None:
            sampler.sample()
            if node.poll() is not None:
                result["error"] = "the node exited ({}) during the replay".format(
                    node.returncode)
                break
            time.sleep(SAMPLE_PERIOD_S)
        result["bag_wall_s"] = time.monotonic() - t0
        if rec.poll() is not None:
            raise LiveError(_recorder_died(rec, rec_log))
        if data_end is not None:
            # a little after the last message, so the clock never goes back
            clock, _ = _start(["/usr/bin/python3", RECORDER, "--clock-from",
                               "{:.6f}".format(data_end + 0.1)], env,
                              os.path.join(output, "clock.log"))
            started.append(clock)
        _settle(sampler, node, os.path.join(output, "odometry_raw.tum"))
        _stop(node)
        result.update(sampler.totals())
        result["wall_s"] = time.monotonic() - t0
    except (LiveError, OSError, subprocess.CalledProcessError) as e:
        result["error"] = str(e)
    finally:
        for p in reversed(started):
            _stop(p)
    return result
