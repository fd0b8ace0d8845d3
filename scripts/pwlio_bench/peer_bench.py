"""The peers beside ours in one scripts/benchmark invocation: for each run (and seed) every peer
found in the peers' workspace and our node live, on the run's recording; the docs section.

A recording shared by two runs (e.g. a comparison_only run with other settings of ours) is run
by the peers once. Comparison-only runs get no peer columns.
"""
import json
import os
import shutil

from . import compare, peer_notes, peer_runs, tracking
from .peers import PEERS, Installed


class PeerBench:
    def __init__(self, root, ours_ws, peers_ws, peers, rate, live, reuse, log, overrides=None):
        self.root, self.ours_ws, self.peers_ws = root, ours_ws, peers_ws
        self.peers, self.rate, self.live, self.reuse, self.log = peers, rate, live, reuse, log
        self.overrides = overrides or {}  # peer key -> {'a/b': value} (--peer-set)
        self.by_recording = {}   # recording folder -> {peer key: column}
        self.cases = []          # [(case, [(seed, cols)])] in suite order
        self.configs = {}        # case -> {peer key: (params path, changes, shipped, commit)}

    def _column(self, output, run, recording=None, key=None):
        saved = os.path.join(output, "figures.json")
        if self.reuse and os.path.exists(saved):
            with open(saved, "r", encoding="utf-8") as f:
                col = json.load(f)
            return peer_runs.reevaluate(col, recording, output, key) if recording else col
        try:
            col = run()
        except Exception as e:  # noqa: BLE001 - a peer's failure is a figure, not a crash
            col = {"status": "failed: {}: {}".format(type(e).__name__, e)}
        os.makedirs(output, exist_ok=True)
        with open(saved, "w", encoding="utf-8") as f:
            json.dump(col, f, indent=2, default=str)
        return col

    def run(self, run, folder, fig, bag_output, output):
        """Columns of one run (ours_bag from its run_bag figures, ours_live, the peers)."""
        if run.get("comparison_only") or run.get("long"):
            return None
        cols = {"ours_bag": peer_runs.ours_bag_column(fig, folder, bag_output)}
        if self.live:
            cols["ours_live"] = self._column(
                os.path.join(output, "ours_live"),
                lambda: peer_runs.run_ours_live(self.root, self.ours_ws, folder, run["config"],
                                                os.path.join(output, "ours_live"), self.rate,
                                                self.log, run.get("set", [])),
                folder, "ours_live")
            self._log_col("ours live", cols["ours_live"])
        if folder not in self.by_recording:
            done = {}
            for peer in self.peers:
                out = os.path.join(output, peer.key)
                if self.peers_ws is None:
                    done[peer.key] = {"status": "not found: no peers workspace given "
                                                "(--peers-ws or PWLIO_PEERS_WS)"}
                else:
                    done[peer.key] = self._column(out, lambda p=peer, o=out: peer_runs.run_peer(
                        p, self.peers_ws, folder, o, self.rate, self.log,
                        self.overrides.get(p.key)), folder, peer.key)
                self._log_col(peer.name, done[peer.key])
            self.by_recording[folder] = done
        cols.update(self.by_recording[folder])
        case = run.get("case", run["name"])
        for key, col in self.by_recording[folder].items():
            if col.get("config") and case not in self.configs.get(key, {}):
                self.configs.setdefault(key, {})[case] = col
        entry = next((c for c in self.cases if c[0] == case), None)
        if entry is None:
            entry = (case, [])
            self.cases.append(entry)
        entry[1].append((run.get("seed"), cols))
        return cols

    def _log_col(self, label, col):
        if col.get("status") != "ok":
            self.log("  {}: {}".format(label, col.get("status")))
            return
        self.log("  {}: ATE {} m, {:.3f} CPU-s/s, peak RSS {:.0f} MB, {:.0f} Hz, kept track: "
                 "{}".format(label, "n/a" if col.get("ate_rmse_m") is None else
                             "{:.4f}".format(col["ate_rmse_m"]), col.get("cpu_s_per_s") or 0.0,
                             col.get("peak_rss_mb") or 0.0, col.get("odom_hz") or 0.0,
                             "yes" if col.get("kept") else "no ({})".format(
                                 "; ".join(col.get("lost", [])))))

    def labels(self):
        return [(p.key, p.name) for p in self.peers]

    def text_table(self, targets):
        return compare.table(self.cases, self.labels(), targets)

    def write_configs(self, docs_dir):
        """docs/benchmark/peers/<case>/<peer>.yaml: the generated parameters, as run."""
        out = []
        base = os.path.join(docs_dir, "benchmark", "peers")
        if os.path.isdir(base):
            shutil.rmtree(base)
        for key, cases in self.configs.items():
            for case, col in cases.items():
                dst = os.path.join(base, case, key + ".yaml")
                os.makedirs(os.path.dirname(dst), exist_ok=True)
                with open(col["config"], "r", encoding="utf-8") as f:
                    body = [l for l in f.read().split("\n") if not l.startswith("#")]
                with open(dst, "w", encoding="utf-8") as f:
                    f.write("# {} parameters for the `{}` recording, generated by "
                            "scripts/benchmark (peer commit {}): its shipped {} with the "
                            "changes listed in "
                            "docs/BENCHMARK.md.\n".format(col.get("peer"), case,
                                                         (col.get("commit") or "?")[:12],
                                                         " + ".join(col.get("shipped", [])))
                            + "\n".join(body))
                out.append((case, key, dst, col))
        return out

    def section(self, targets, docs_dir):
        """Markdown of the peers section (the files under docs/benchmark/peers/ written)."""
        labels = dict(self.labels())
        lines = [
            "Each peer is built from upstream outside this repository (commit below) and run "
            "exactly as a user runs it: a roscore on its own port, `use_sim_time`, the peer's "
            "node (no rviz) through a launch file equivalent to its shipped one, `rosbag play "
            "--clock` at {:g}x, its odometry topic recorded to TUM and evaluated as ours "
            "(`pwlio_eval`, ATE RMSE after SE(3) alignment against the IMU-frame truth). "
            "Ours runs twice: `scripts/run_bag` (the deterministic ATE; the runner of the "
            "Results table) and live, `roslaunch pointwise_lio <setup>.launch` + `rosbag "
            "play` like the peers (the CPU compared). A peer that is not built in the "
            "workspace given, or that cannot read the recording's messages, is named so, never "
            "faked.".format(self.rate),
            "",
            "Cells: ATE RMSE m / CPU-s per data-s / peak RSS MB / kept track. Ratios: ATE = "
            "ours (run_bag) / the best peer that kept track; CPU = ours (live) / the cheapest "
            "peer that kept track; targets: ATE ratio <= {er:g} on the mean over the seeds and "
            "<= {es:g} per seed, CPU ratio <= {cr:g}.".format(
                er=targets["error_ratio"], es=targets["error_ratio_per_seed"],
                cr=targets["cpu_ratio"]),
            "", self.text_table(targets), ""]
        status = compare.statuses(self.cases, self.labels())
        if status:
            lines += ["Peers that did not run:", ""] + sorted(set(status)) + [""]
        lost = compare.lost_lines(self.cases, [("ours_bag", "ours (run_bag)"),
                                               ("ours_live", "ours (live)")] + self.labels())
        if lost:
            lines += ["Runs that did not keep track (the rules they failed):", ""] + lost + [""]
        lines += ["- " + tracking.RULE_TEXT,
                  "- **CPU-s/s**: utime + stime (`/proc/<pid>/stat`) of the launched node "
                  "processes (not roslaunch, the roscore or the recorder), sampled every 0.5 s "
                  "until they exit, over the recording's duration; the run is at 1x, so idle "
                  "waits are not CPU. **peak RSS**: VmHWM of the node process(es).",
                  "- **Load**: the machine's 2 cores are shared with other jobs (load average in "
                  "the stamp above). A node that needs more CPU than it gets at 1x falls behind "
                  "the data (its odometry rate drops, see odometry_raw.tum in its output folder) "
                  "and may lose track; the CPU-s/s figures do not depend on the load as much.",
                  "- **Frames**: Point-LIO and FAST-LIO2 publish the IMU's pose (their `body` "
                  "is the IMU); DLIO is given base_link = the IMU (baselink2imu identity, "
                  "baselink2lidar = T_imu_lidar), so its odometry is the IMU's pose too. No "
                  "conversion is applied (`tracking.to_imu_frame` would). DLIO runs its odometry "
                  "node only (its map node only accumulates keyframes for display).", ""]
        lines += peer_notes.notes()
        built = {}
        for key, cases in self.configs.items():
            for col in cases.values():
                built[key] = col.get("commit")
        if self.peers_ws:
            for p in self.peers:
                if p.key not in built:
                    inst = Installed(p, self.peers_ws)
                    built[p.key] = inst.commit if inst.found else None
        lines += ["Peers (upstream commits as built):", ""]
        lines += ["- {}: {}".format(labels[k], "`{}`".format(c) if c else "not found")
                  for k, c in built.items()]
        lines += ["", "Generated parameters (the peer's shipped config and launch <param>s with "
                  "only what a user knows replaced; the full files under "
                  "`docs/benchmark/peers/<case>/<peer>.yaml`):", ""]
        for case, key, dst, col in sorted(self.write_configs(docs_dir)):
            changed = ", ".join("`{}: {}`".format(k, json.dumps(v))
                                for k, v in col.get("changed", {}).items())
            lines.append("- `{}` {}: from {}; changed: {}".format(
                case, labels[key], ", ".join("`{}`".format(s) for s in col.get("shipped", [])),
                changed or "nothing"))
        return "\n".join(lines)


def all_peers():
    return list(PEERS)
