"""Unit tests of the "kept track" rule, the frame conversion (tracking.py) and the ratio table
(compare.py) on synthetic figures and trajectories; no peer needs to be installed.

  /usr/bin/python3 -m unittest discover -s scripts/pwlio_bench -p 'test_*.py'
"""
import os
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from pwlio_bench import compare, suite, tracking  # noqa: E402
from pwlio_eval import Trajectory, rot_to_quat  # noqa: E402

TARGETS = {"error_ratio": 0.7, "error_ratio_per_seed": 1.0, "cpu_ratio": 0.5}


def col(ate, cpu, kept=True, rss=100.0, status="ok"):
    return {"status": status, "ate_rmse_m": ate, "cpu_s_per_s": cpu, "peak_rss_mb": rss,
            "kept": kept}


def yaw_rot(yaw):
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def write_tum(path, t, p, rots):
    q = rot_to_quat(np.array(rots))
    with open(path, "w", encoding="utf-8") as f:
        for ti, pi, qi in zip(t, p, q):
            f.write("{:.6f} {:.6f} {:.6f} {:.6f} {:.9f} {:.9f} {:.9f} {:.9f}\n".format(
                ti, *pi, *qi))


class KeptTrackTest(unittest.TestCase):
    def fig(self, **kw):
        f = {"coverage": 0.95, "finite": True, "ate_rmse_m": 0.05, "ate_max_m": 0.2}
        f.update(kw)
        return f

    def test_rules(self):
        self.assertEqual(tracking.kept_track(self.fig()), (True, []))
        for bad, word in ((dict(coverage=0.89), "coverage"), (dict(finite=False), "finite"),
                          (dict(ate_rmse_m=1.01), "ATE"), (dict(ate_max_m=3.5), "max error"),
                          (dict(ate_rmse_m=None), "no ATE")):
            kept, lost = tracking.kept_track(self.fig(**bad))
            self.assertFalse(kept, bad)
            self.assertIn(word, " ".join(lost))

    def test_coverage_counts_gaps_up_to_the_limit(self):
        t = np.concatenate([np.arange(0.0, 10.0, 0.1), np.arange(15.0, 20.0, 0.1)])
        self.assertAlmostEqual(tracking.coverage(t, 20.0), (9.9 + 4.9) / 20.0, places=6)
        self.assertEqual(tracking.coverage([1.0], 20.0), 0.0)
        self.assertEqual(tracking.coverage(np.arange(0, 30, 0.1), 20.0), 1.0)

    def test_odometry_figures_of_a_perfect_and_a_lost_run(self):
        t = np.arange(0.0, 20.0, 0.1)
        p = np.stack([t, np.sin(t), 0.1 * t], axis=1)
        rots = [yaw_rot(0.1 * x) for x in t]
        with tempfile.TemporaryDirectory() as d:
            gt, est = os.path.join(d, "gt.tum"), os.path.join(d, "est.tum")
            write_tum(gt, t, p, rots)
            write_tum(est, t, p + [5.0, -2.0, 1.0], rots)  # another origin: alignment removes it
            fig = tracking.odometry_figures(gt, est, 20.0)
            self.assertLess(fig["ate_rmse_m"], 1e-6)
            self.assertAlmostEqual(fig["odom_hz"], 200 / 19.9, places=3)
            self.assertTrue(tracking.kept_track(fig)[0])
            with open(est, "a") as f:
                f.write("20.1 nan 0 0 0 0 0 1\n")
            exploded = p.copy()
            exploded[100:] += np.linspace(0, 50, 100)[:, None] * [1.0, 0.0, 0.0]
            write_tum(os.path.join(d, "x.tum"), t, exploded, rots)
            self.assertFalse(tracking.odometry_figures(gt, est, 20.0)["finite"])
            lost = tracking.odometry_figures(gt, os.path.join(d, "x.tum"), 20.0)
            self.assertFalse(tracking.kept_track(lost)[0])
            self.assertEqual(tracking.odometry_figures(gt, os.path.join(d, "none.tum"),
                                                       20.0)["eval_error"][:2], "no")
            write_tum(est, np.concatenate([[0.0, 0.0], t + 100.0]),
                      np.concatenate([[[0, 0, 0], [0, 0, 0]], p]), [np.eye(3)] * 2 + rots)
            write_tum(gt, t + 100.0, p, rots)
            placeholder = tracking.odometry_figures(gt, est, 20.0, time_range=(100.0, 120.0))
            self.assertEqual(placeholder["outside"], 1)     # two stamp-0 poses, one kept
            self.assertEqual(placeholder["repeated"], 1)
            self.assertAlmostEqual(placeholder["odom_hz"], 200 / 19.9, places=3)


class FrameTest(unittest.TestCase):
    def test_body_poses_become_imu_poses(self):
        # The body frame sits at t_ib, rotated R_ib, in the IMU frame: T_imu_body.
        r_ib, t_ib = yaw_rot(0.5), np.array([0.2, -0.1, 0.3])
        r_wi = [yaw_rot(a) for a in (0.0, 1.0, 2.0)]
        p_wi = np.array([[0.0, 0, 0], [1.0, 2.0, 3.0], [-1.0, 0.5, 0.0]])
        r_wb = [r @ r_ib for r in r_wi]
        p_wb = np.array([p + r @ t_ib for p, r in zip(p_wi, r_wi)])
        body = Trajectory([0.0, 1.0, 2.0], p_wb, rot_to_quat(np.array(r_wb)))
        imu = tracking.to_imu_frame(body, (r_ib, t_ib))
        np.testing.assert_allclose(imu.positions, p_wi, atol=1e-12)
        np.testing.assert_allclose(imu.rotations(), np.array(r_wi), atol=1e-12)
        self.assertIs(tracking.to_imu_frame(body, None), body)


class RatioTest(unittest.TestCase):
    PEERS = ["point_lio", "fast_lio", "dlio"]

    def test_best_and_cheapest_among_the_peers_that_kept_track(self):
        cols = {"ours_bag": col(0.02, 0.08), "ours_live": col(0.021, 0.10),
                "point_lio": col(0.01, 0.5, kept=False),   # lost track: not the best
                "fast_lio": col(0.04, 0.30), "dlio": col(0.03, 0.40)}
        row = compare.seed_row(cols, self.PEERS, TARGETS)
        self.assertEqual((row["best_peer"], row["cheapest_peer"]), ("dlio", "fast_lio"))
        self.assertAlmostEqual(row["ate_ratio"], 0.02 / 0.03)
        self.assertAlmostEqual(row["cpu_ratio"], 0.10 / 0.30)
        self.assertEqual(row["met"], "met")

    def test_not_met_and_no_peer(self):
        cols = {"ours_bag": col(0.05, 0.08), "ours_live": col(0.05, 0.2),
                "fast_lio": col(0.04, 0.30)}
        row = compare.seed_row(cols, self.PEERS, TARGETS)
        self.assertIn("ATE ratio > 1", row["met"])
        self.assertIn("CPU ratio > 0.5", row["met"])
        none = {"ours_bag": col(0.05, 0.08), "ours_live": col(0.05, 0.05),
                "fast_lio": col(9.0, 0.3, kept=False),
                "dlio": {"status": "unsupported: CustomMsg"}}
        row = compare.seed_row(none, self.PEERS, TARGETS)
        self.assertIsNone(row["ate_ratio"])
        self.assertEqual(row["met"], "no peer kept track; ours kept track")
        nobody = {"ours_bag": col(0.05, 0.08), "dlio": {"status": "unsupported: CustomMsg"}}
        self.assertEqual(compare.seed_row(nobody, self.PEERS, TARGETS)["met"],
                         "no peer ran; ours kept track")

    def test_mean_row_uses_the_peer_with_the_lowest_mean(self):
        seeds = [{"ours_bag": col(0.010, 0.1), "ours_live": col(0.01, 0.1),
                  "fast_lio": col(0.020, 0.3), "dlio": col(0.015, 0.4)},
                 {"ours_bag": col(0.012, 0.1), "ours_live": col(0.01, 0.1),
                  "fast_lio": col(0.020, 0.3), "dlio": col(0.035, 0.4)}]
        means, row = compare.mean_row(seeds, self.PEERS, TARGETS)
        self.assertAlmostEqual(means["dlio"]["ate_rmse_m"], 0.025)
        self.assertEqual(row["best_peer"], "fast_lio")   # 0.020 < 0.025 on the mean
        self.assertAlmostEqual(row["ate_ratio"], 0.011 / 0.020)
        self.assertEqual(row["met"], "met")             # 0.55 <= 0.7
        self.assertEqual(means["point_lio"]["status"], "missing")

    def test_table_has_a_mean_row_only_with_several_seeds(self):
        peers = [("point_lio", "Point-LIO"), ("fast_lio", "FAST-LIO2"), ("dlio", "DLIO")]
        one = {"ours_bag": col(0.01, 0.1), "ours_live": col(0.01, 0.1),
               "point_lio": {"status": "not found: no package"}, "fast_lio": col(0.02, 0.3),
               "dlio": col(0.03, 0.4)}
        text = compare.table([("a", [(1, one)]), ("b", [(1, one), (2, one)])], peers, TARGETS)
        lines = text.split("\n")
        self.assertEqual(len(lines), 2 + 1 + 3)
        self.assertIn("| mean |", lines[-1])
        self.assertIn("not found", lines[2])
        self.assertIn("0.50 (FAST-LIO2)", lines[2])
        self.assertEqual(compare.statuses([("a", [(1, one)])], peers),
                         ["- `a` seed 1: Point-LIO: not found: no package"])
        lost = dict(one, dlio=dict(col(9.0, 0.4, kept=False), lost=["ATE 9.00 m > 1 m"]))
        self.assertEqual(compare.lost_lines([("a", [(1, lost)])], peers),
                         ["- `a` seed 1: DLIO: ATE 9.00 m > 1 m"])


class SeedsTest(unittest.TestCase):
    SUITE = {"runs": [{"name": "a", "config": "c", "simulate": {"lidar": "x", "seed": 1}},
                      {"name": "b", "config": "c", "seeds": [1, 2, 3], "quick_duration": 5,
                       "simulate": {"lidar": "x", "duration": 60, "seed": 9}}]}

    def test_one_run_per_seed_and_the_seed_in_the_cache_key(self):
        runs = suite.select_runs(self.SUITE, quick=True)
        self.assertEqual([(r["name"], r["case"], r["seed"]) for r in runs],
                         [("a", "a", 1), ("b_s1", "b", 1), ("b_s2", "b", 2), ("b_s3", "b", 3)])
        self.assertEqual(runs[2]["simulate"], {"lidar": "x", "duration": 5, "seed": 2})
        keys = {suite.recording_key(r["simulate"]) for r in runs[1:]}
        self.assertEqual(len(keys), 3)
        self.assertEqual([r["name"] for r in suite.select_runs(self.SUITE, only="b")],
                         ["b_s1", "b_s2", "b_s3"])

    def test_only_some_seeds_keep_their_names(self):
        runs = suite.select_runs(self.SUITE, only_seeds=[1, 3])
        self.assertEqual([r["name"] for r in runs], ["a", "b_s1", "b_s3"])
        self.assertEqual(runs[2]["simulate"]["seed"], 3)

    def test_bad_seeds(self):
        bad = {"runs": [{"name": "b", "config": "c", "seeds": [], "simulate": {}}]}
        with self.assertRaisesRegex(suite.SuiteError, "run 'b': seeds"):
            suite.select_runs(bad)


if __name__ == "__main__":
    unittest.main()
