"""Unit tests of the loop-closure figures (scripts/pwlio_bench/loops.py) on synthetic files.

  /usr/bin/python3 -m unittest discover -s scripts/pwlio_bench -p 'test_*.py'
"""
import json
import os
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from pwlio_bench import document, loops  # noqa: E402


def write_tum(path, t, p, yaw):
    with open(path, "w", encoding="utf-8") as f:
        for ti, pi, yi in zip(t, p, yaw):
            f.write("{:.6f} {:.6f} {:.6f} {:.6f} 0 0 {:.9f} {:.9f}\n".format(
                ti, pi[0], pi[1], pi[2], np.sin(yi / 2), np.cos(yi / 2)))


def circle(n=400, radius=50.0):
    a = np.linspace(0.0, 2.0 * np.pi, n)
    p = np.stack([radius * np.cos(a), radius * np.sin(a), np.zeros(n)], axis=1)
    return np.linspace(0.0, 100.0, n), p, a + np.pi / 2


class LoopFiguresTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.rec = os.path.join(self.dir, "rec")
        self.out = os.path.join(self.dir, "out")
        os.makedirs(self.rec)
        os.makedirs(self.out)
        t, p, yaw = circle()
        write_tum(os.path.join(self.rec, "ground_truth.tum"), t, p, yaw)
        # Odometry: in its own frame (rotated by 0.5 rad, shifted), drifting linearly to 2 m.
        r = np.array([[np.cos(0.5), -np.sin(0.5), 0], [np.sin(0.5), np.cos(0.5), 0], [0, 0, 1]])
        drift = np.outer(np.linspace(0.0, 1.0, len(t)), [2.0, 0.0, 0.0])
        self.odom = (p - p[0]) @ r.T + drift @ r.T + [5.0, -3.0, 0.0]
        write_tum(os.path.join(self.out, "trajectory.tum"), t, self.odom, yaw + 0.5)
        self.t, self.p, self.yaw = t, p, yaw

    def test_end_drift_is_anchored_at_the_first_pose(self):
        run = {"name": "x", "set": []}
        fig = loops.loop_figures(run, self.rec, self.out)
        self.assertAlmostEqual(fig["odometry"]["end_drift_m"], 2.0, places=3)
        self.assertIsNone(fig.get("corrected"))
        self.assertLess(fig["odometry"]["ate_rmse_m"], 1.0)  # aligned: drift spread out
        # The circle ends where it started: the revisit gap is the drift between the visits.
        self.assertAlmostEqual(fig["odometry"]["revisit_m"], 2.0, places=2)

    def test_revisit_ignores_a_rigid_rotation(self):
        t, p, yaw = self.t, self.p, self.yaw
        r = np.array([[1, 0, 0], [0, np.cos(0.02), -np.sin(0.02)], [0, np.sin(0.02),
                                                                     np.cos(0.02)]])
        self.assertLess(loops.revisit_error(p, (p - p[0]) @ r.T + p[0]), 1e-6)
        self.assertIsNone(loops.revisit_error(p[:200], p[:200]))  # half a circle: no revisit

    def test_missing_corrected_trajectory_is_reported(self):
        run = {"name": "x", "set": ["backend/enable=true"], "expect_loops": 0}
        fig = loops.loop_figures(run, self.rec, self.out)
        self.assertIn("missing", fig["corrected"])
        text = loops.section([fig], [run])
        self.assertIn("trajectory_corrected.tum not written", text)
        self.assertIn("(no back-end stats)", text)

    def test_corrected_and_loops_from_the_runner_outputs(self):
        write_tum(os.path.join(self.out, "trajectory_corrected.tum"), self.t,
                  self.p - self.p[0] + [0.0, 0.1, 0.0], self.yaw)
        with open(os.path.join(self.out, "stats.json"), "w", encoding="utf-8") as f:
            json.dump({"backend": {"loops": 3, "keyframes": 40, "gps_used": 0}}, f)
        run = {"name": "x", "set": ["backend/enable=true"], "expect_loops": 3}
        fig = loops.loop_figures(run, self.rec, self.out)
        self.assertLess(fig["corrected"]["end_drift_m"], 1e-3)
        text = loops.section([fig], [run])
        self.assertIn("| 3 (expected 3: yes) |", text)

    def test_update_loop_replaces_only_its_section(self):
        path = os.path.join(self.dir, "BENCHMARK.md")
        with open(path, "w", encoding="utf-8") as f:
            f.write("# B\n\n## Results\n\nkeep\n\n## Long run: x\n\nlong\n")
        document.update_loop(path, "cmd", "first")
        document.update_loop(path, "cmd", "second")
        text = open(path, encoding="utf-8").read()
        self.assertEqual(text.count(document.LOOP_HEADER), 1)
        self.assertIn("second", text)
        self.assertNotIn("first", text)
        self.assertIn("keep", text)
        self.assertLess(text.index(document.LOOP_HEADER), text.index("## Long run"))


if __name__ == "__main__":
    unittest.main()
