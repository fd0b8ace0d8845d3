"""What limits the speed: a flat profile of run_bag on one recording (perf, else callgrind)."""
import os
import shutil
import subprocess
import tempfile

TOP = 15


def _run_bag_cmd(root, ws, recording, config, output):
    binary = os.path.join(ws, "devel", "lib", "pointwise_lio", "run_bag")
    return [binary, "--bag", os.path.join(recording, "data.bag"),
            "--config", os.path.join(root, "config", config + ".yaml"),
            "--config", os.path.join(recording, "pointwise_lio.yaml"), "--output", output,
            "--quiet"]


def _env(ws):
    env = dict(os.environ)
    env["PATH"] = "/usr/bin:/bin:" + env.get("PATH", "")
    env["LD_LIBRARY_PATH"] = os.path.join(ws, "devel", "lib") + ":" + env.get(
        "LD_LIBRARY_PATH", "")
    return env


def _perf(cmd, env, tmp):
    data = os.path.join(tmp, "perf.data")
    rec = subprocess.run(["perf", "record", "-e", "cpu-clock", "-F", "999", "-o", data, "--"]
                         + cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True)
    if rec.returncode != 0 or not os.path.exists(data):
        return None, rec.stdout[-500:]
    rep = subprocess.run(["perf", "report", "-i", data, "--stdio", "--no-children",
                          "--sort", "symbol", "--percent-limit", "0.5"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    rows = []
    for line in rep.stdout.splitlines():
        text = line.strip()
        if not text or text.startswith("#") or "%" not in text.split()[0]:
            continue
        pct, rest = text.split(None, 1)
        words = rest.split("] ", 1)[-1].split()
        while words and words[-1] == "-":  # empty columns perf prints after the symbol
            words.pop()
        symbol = " ".join(words)
        rows.append((float(pct.rstrip("%")), symbol))
    return rows[:TOP], "perf record -e cpu-clock -F 999 (software clock; this VM has no "\
        "hardware counters: `perf stat -e instructions true` reports <not supported>)"


def _callgrind(cmd, env, tmp):
    out = os.path.join(tmp, "callgrind.out")
    run = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out] + cmd,
                         env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    if run.returncode != 0 or not os.path.exists(out):
        return None, "callgrind failed"
    ann = subprocess.run(["callgrind_annotate", out], stdout=subprocess.PIPE, text=True)
    rows, total = [], None
    for line in ann.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[-1] == "TOTALS" or "PROGRAM TOTALS" in line:
            total = float(parts[0].replace(",", ""))
        elif total and len(parts) >= 2 and parts[0].replace(",", "").isdigit():
            ir = float(parts[0].replace(",", ""))
            rows.append((100.0 * ir / total, line.split(None, 1)[1].split(" [")[0]))
    return rows[:TOP], "valgrind --tool=callgrind (instructions)"


def flat_profile(root, ws, recording, config):
    """[(self %, symbol)], tool description; ([], reason) when no profiler works."""
    cmd_env = _env(ws)
    with tempfile.TemporaryDirectory(prefix="pwlio_prof_") as tmp:
        cmd = _run_bag_cmd(root, ws, recording, config, os.path.join(tmp, "out"))
        if shutil.which("perf"):
            rows, tool = _perf(cmd, cmd_env, tmp)
            if rows:
                return rows, tool
        if shutil.which("valgrind"):
            rows, tool = _callgrind(cmd, cmd_env, tmp)
            if rows:
                return rows, tool
    return [], "no profiler worked (perf / valgrind)"
