#!/usr/bin/python3
"""scripts/evaluate and its pwlio_eval module: known perturbations give known errors."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

sys.dont_write_bytecode = True
SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import pwlio_eval as ev  # noqa: E402

EVALUATE = os.path.join(SCRIPTS, "evaluate")
KEYS = ["ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m", "rpe_10m_rmse_m",
        "final_drift_m", "path_length_m", "matched_poses", "duration_s"]


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rot_axis(axis, angle):
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def figure_eight(rate_hz=50.0, duration_s=60.0):
    """A 3D figure eight (about 190 m of path) with yaw along the heading and some roll."""
    t = np.arange(0.0, duration_s, 1.0 / rate_hz) + 1000.0
    w = 2 * np.pi / 30.0
    tau = t - t[0]
    p = np.c_[20 * np.sin(w * tau), 10 * np.sin(2 * w * tau), 1.5 + 0.5 * np.sin(3 * w * tau)]
    v = np.gradient(p, axis=0)
    rots = [rot_z(np.arctan2(vy, vx)) @ rot_axis([1, 0, 0], 0.1 * np.sin(w * ti))
            for (vx, vy, _), ti in zip(v, tau)]
    return ev.Trajectory(t, p, ev.rot_to_quat(np.array(rots)))


def transformed(traj, r, t):
    rots = np.einsum("ij,njk->nik", r, traj.rotations())
    return ev.Trajectory(traj.stamps, traj.positions @ r.T + t, ev.rot_to_quat(rots))


class QuaternionTest(unittest.TestCase):
    def test_round_trip(self):
        rng = np.random.default_rng(1)
        for _ in range(200):
            r = rot_axis(rng.normal(size=3), rng.uniform(-np.pi, np.pi))
            back = ev.quat_to_rot(ev.rot_to_quat(r[None]))[0]
            np.testing.assert_allclose(back, r, atol=1e-12)


class AteTest(unittest.TestCase):
    def setUp(self):
        self.gt = figure_eight()

    def test_identical_is_zero(self):
        r = ev.evaluate(self.gt, self.gt)
        self.assertLess(r["ate_rmse_m"], 1e-9)
        self.assertEqual(r["matched_poses"], len(self.gt))
        self.assertAlmostEqual(r["duration_s"], self.gt.stamps[-1] - self.gt.stamps[0])

    def test_constant_offset_aligns_to_zero(self):
        est = transformed(self.gt, np.eye(3), np.array([3.0, -2.0, 0.5]))
        r = ev.evaluate(self.gt, est, align="se3")
        self.assertLess(r["ate_rmse_m"], 1e-9)
        self.assertLess(r["final_drift_m"], 1e-9)

    def test_rigid_transform_aligns_to_zero(self):
        est = transformed(self.gt, rot_axis([0.3, -1.0, 2.0], 2.1), np.array([50.0, 7.0, -3.0]))
        r = ev.evaluate(self.gt, est, align="se3")
        self.assertLess(r["ate_rmse_m"], 1e-8)
        self.assertLess(r["ate_rot_rmse_deg"], 1e-6)
        self.assertLess(r["rpe_10m_rmse_m"], 1e-8)

    def test_unaligned_offset_gives_the_offset(self):
        offset = np.array([0.3, 0.4, 1.2])  # norm 1.3
        est = transformed(self.gt, np.eye(3), offset)
        r = ev.evaluate(self.gt, est, align="none")
        for key in ("ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m", "final_drift_m"):
            self.assertAlmostEqual(r[key], 1.3, places=9, msg=key)
        self.assertLess(r["rpe_10m_rmse_m"], 1e-9, "a constant offset has no relative error")

    def test_sinusoidal_error_gives_its_analytic_rmse(self):
        amplitude = 0.2
        tau = self.gt.stamps - self.gt.stamps[0]
        err = np.c_[np.zeros_like(tau), np.zeros_like(tau), amplitude * np.sin(2 * np.pi * tau)]
        est = ev.Trajectory(self.gt.stamps, self.gt.positions + err, self.gt.quats)
        analytic = amplitude / np.sqrt(2.0)  # whole periods: RMS of a sine
        r = ev.evaluate(self.gt, est, align="none")
        self.assertAlmostEqual(r["ate_rmse_m"], analytic, delta=1e-3 * analytic)
        self.assertAlmostEqual(r["ate_mean_m"], amplitude * 2 / np.pi, delta=2e-3 * amplitude)
        self.assertAlmostEqual(r["ate_max_m"], amplitude, delta=3e-3 * amplitude)  # 50 Hz samples
        # Alignment can only reduce it, and this error is nearly uncorrelated with the path.
        aligned = ev.evaluate(self.gt, est, align="se3")["ate_rmse_m"]
        self.assertLessEqual(aligned, r["ate_rmse_m"] + 1e-12)
        self.assertGreater(aligned, 0.97 * analytic)

    def test_unknown_alignment_is_rejected(self):
        with self.assertRaises(ev.TrajectoryError):
            ev.evaluate(self.gt, self.gt, align="sim3")


class RpeTest(unittest.TestCase):
    def straight_line(self, step=0.05, n=4001):
        t = np.arange(n) * 0.01
        p = np.c_[np.arange(n) * step, np.zeros(n), np.zeros(n)]
        return ev.Trajectory(t, p, np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)))

    def test_pairs_follow_the_path(self):
        gt = self.straight_line()  # 200 m
        pairs = ev.rpe_pairs_by_path(gt.positions, 10.0)
        # evo's default: the first pose is an id, then one every ~10 m of path.
        self.assertEqual(pairs[0][0], 0)
        self.assertIn(len(pairs), (19, 20))
        for i, j in pairs:
            self.assertAlmostEqual(gt.positions[j, 0] - gt.positions[i, 0], 10.0, delta=0.06)

    def test_scale_error_gives_one_percent_per_10m(self):
        gt = self.straight_line()
        est = ev.Trajectory(gt.stamps, gt.positions * 1.01, gt.quats)
        r = ev.evaluate(gt, est, align="none")
        self.assertAlmostEqual(r["rpe_10m_rmse_m"], 0.10, delta=0.002)
        self.assertAlmostEqual(r["path_length_m"], 200.0, delta=1e-6)
        self.assertAlmostEqual(r["final_drift_m"], 2.0, delta=1e-6)

    def test_rotated_frame_does_not_change_rpe(self):
        gt = figure_eight()
        rng = np.random.default_rng(4)
        noisy = ev.Trajectory(gt.stamps, gt.positions + rng.normal(0, 0.05, gt.positions.shape),
                              gt.quats)
        base = ev.evaluate(gt, noisy, align="none")["rpe_10m_rmse_m"]
        moved = transformed(noisy, rot_axis([1.0, 2.0, 3.0], 0.7), np.array([5.0, 1.0, 2.0]))
        self.assertAlmostEqual(ev.evaluate(gt, moved, align="none")["rpe_10m_rmse_m"], base,
                               places=9)
        self.assertGreater(base, 0.03)

    def test_short_path_has_no_rpe(self):
        gt = self.straight_line(n=150)  # 7.5 m: only the first id, no pair
        self.assertIsNone(ev.evaluate(gt, gt)["rpe_10m_rmse_m"])


class AssociationTest(unittest.TestCase):
    def test_jittered_stamps_find_their_pose(self):
        gt = figure_eight(rate_hz=100.0)
        rng = np.random.default_rng(2)
        ids = np.arange(0, len(gt), 10)
        stamps = gt.stamps[ids] + rng.uniform(-0.004, 0.004, len(ids))
        est = ev.Trajectory(stamps, gt.positions[ids], gt.quats[ids])
        ids_gt, ids_est = ev.associate(gt, est, 0.01)
        np.testing.assert_array_equal(ids_gt, ids)
        np.testing.assert_array_equal(ids_est, np.arange(len(ids)))
        self.assertLess(ev.evaluate(gt, est)["ate_rmse_m"], 1e-9)

    def test_stamps_beyond_max_diff_are_dropped(self):
        gt = ev.Trajectory(np.arange(10) * 1.0, np.zeros((10, 3)), np.tile([0, 0, 0, 1.0], (10, 1)))
        est = ev.Trajectory([0.005, 1.02, 2.0, 7.011], np.zeros((4, 3)),
                            np.tile([0, 0, 0, 1.0], (4, 1)))
        ids_gt, ids_est = ev.associate(gt, est, 0.01)
        np.testing.assert_array_equal(ids_gt, [0, 2])
        np.testing.assert_array_equal(ids_est, [0, 2])

    def test_longer_estimate_is_associated_from_the_ground_truth(self):
        gt = ev.Trajectory([0.0, 1.0], np.zeros((2, 3)), np.tile([0, 0, 0, 1.0], (2, 1)))
        est = figure_eight(rate_hz=100.0, duration_s=3.0)
        est = ev.Trajectory(est.stamps - 1000.0, est.positions, est.quats)
        ids_gt, ids_est = ev.associate(gt, est, 0.01)
        np.testing.assert_array_equal(ids_gt, [0, 1])
        np.testing.assert_array_equal(ids_est, [0, 100])

    def test_unsorted_estimate_is_associated_by_time(self):
        gt = figure_eight(rate_hz=50.0, duration_s=10.0)
        order = np.random.default_rng(5).permutation(len(gt))
        est = gt.subset(order)
        ids_gt, ids_est = ev.associate(gt, est, 0.001)
        np.testing.assert_array_equal(ids_gt[np.argsort(ids_gt)], np.arange(len(gt)))
        np.testing.assert_array_equal(order[ids_est], ids_gt)

    def test_no_match_raises_a_clear_error(self):
        gt = figure_eight(duration_s=5.0)
        est = ev.Trajectory(gt.stamps + 100.0, gt.positions, gt.quats)
        with self.assertRaisesRegex(ev.TrajectoryError, "no matching timestamps"):
            ev.evaluate(gt, est)


class FileAndCliTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.gt_path = os.path.join(self.dir.name, "gt.tum")
        self.gt = figure_eight(rate_hz=20.0)
        ev.write_tum(self.gt_path, self.gt)

    def tearDown(self):
        self.dir.cleanup()

    def run_cli(self, *args):
        return subprocess.run([sys.executable, EVALUATE, *args], capture_output=True, text=True,
                              env=dict(os.environ, PYTHONDONTWRITEBYTECODE="1"))

    def test_reads_comments_blank_lines_and_mixed_whitespace(self):
        path = os.path.join(self.dir.name, "odd.tum")
        with open(path, "w") as f:
            f.write("# header\n\n1.0 1 2 3 0 0 0 1\n  2.0\t4  5 6   0 0 1 0  \n# end\n")
        traj = ev.read_tum(path)
        np.testing.assert_allclose(traj.stamps, [1.0, 2.0])
        np.testing.assert_allclose(traj.positions[1], [4, 5, 6])
        np.testing.assert_allclose(traj.rotations()[1], rot_z(np.pi), atol=1e-12)

    def test_bad_files_name_file_and_line(self):
        path = os.path.join(self.dir.name, "bad.tum")
        with open(path, "w") as f:
            f.write("1.0 1 2 3 0 0 0 1\n2.0 1 2 3 0 0 1\n")
        with self.assertRaisesRegex(ev.TrajectoryError, "bad.tum:2: expected 8 values"):
            ev.read_tum(path)
        with self.assertRaisesRegex(ev.TrajectoryError, "cannot read"):
            ev.read_tum(os.path.join(self.dir.name, "missing.tum"))
        empty = os.path.join(self.dir.name, "empty.tum")
        open(empty, "w").close()
        with self.assertRaisesRegex(ev.TrajectoryError, "no poses"):
            ev.read_tum(empty)

    def test_cli_writes_json_and_plot(self):
        est_path = os.path.join(self.dir.name, "est.tum")
        ev.write_tum(est_path, transformed(self.gt, np.eye(3), np.array([0.0, 0.0, 0.5])))
        out_json = os.path.join(self.dir.name, "out.json")
        out_png = os.path.join(self.dir.name, "out.png")
        res = self.run_cli("--ground-truth", self.gt_path, "--estimate", est_path, "--align",
                           "none", "--json", out_json, "--plot", out_png)
        self.assertEqual(res.returncode, 0, res.stderr)
        self.assertIn("ATE rmse", res.stdout)
        with open(out_json) as f:
            figures = json.load(f)
        for key in KEYS:
            self.assertIn(key, figures)
        self.assertAlmostEqual(figures["ate_rmse_m"], 0.5, places=6)
        self.assertEqual(figures["matched_poses"], len(self.gt))
        with open(out_png, "rb") as f:
            self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_cli_rpe_delta_and_null_rpe(self):
        out_json = os.path.join(self.dir.name, "short.json")
        short = os.path.join(self.dir.name, "short.tum")
        subset = self.gt.subset(np.arange(20))  # 1 s of path, shorter than 10 m
        self.assertLess(ev.path_length(subset.positions), 10.0)
        ev.write_tum(short, subset)
        res = self.run_cli("--ground-truth", short, "--estimate", short, "--json", out_json)
        self.assertEqual(res.returncode, 0, res.stderr)
        with open(out_json) as f:
            self.assertIsNone(json.load(f)["rpe_10m_rmse_m"])
        res = self.run_cli("--ground-truth", short, "--estimate", short, "--json", out_json,
                           "--rpe-delta", "1")
        with open(out_json) as f:
            figures = json.load(f)
        # one pair per metre of path (the remainder after the last id makes no pair)
        self.assertGreaterEqual(figures["rpe_pairs"], int(ev.path_length(subset.positions)) - 1)
        self.assertGreaterEqual(figures["rpe_pairs"], 3)
        self.assertLess(figures["rpe_10m_rmse_m"], 1e-9)

    def test_cli_fails_clearly(self):
        res = self.run_cli("--ground-truth", self.gt_path, "--estimate", "/nonexistent.tum")
        self.assertEqual(res.returncode, 1)
        self.assertIn("cannot read trajectory file '/nonexistent.tum'", res.stderr)
        far = os.path.join(self.dir.name, "far.tum")
        ev.write_tum(far, ev.Trajectory(self.gt.stamps + 100.0, self.gt.positions, self.gt.quats))
        res = self.run_cli("--ground-truth", self.gt_path, "--estimate", far)
        self.assertEqual(res.returncode, 1)
        self.assertIn("no matching timestamps", res.stderr)


try:
    from evo.core import metrics as evo_metrics, sync as evo_sync  # noqa: F401
    from evo.tools import file_interface as evo_files
    HAVE_EVO = True
except ImportError:
    HAVE_EVO = False


@unittest.skipUnless(HAVE_EVO, "evo is not importable; cross-check skipped")
class EvoCrossCheckTest(unittest.TestCase):
    def test_same_figures_as_evo(self):
        with tempfile.TemporaryDirectory() as d:
            gt_path, est_path = os.path.join(d, "gt.tum"), os.path.join(d, "est.tum")
            gt = figure_eight()
            rng = np.random.default_rng(3)
            est = transformed(gt, rot_axis([0, 0, 1], 0.4), np.array([1.0, 2.0, 0.0]))
            est = ev.Trajectory(est.stamps + rng.uniform(-0.004, 0.004, len(est)),
                                est.positions + rng.normal(0, 0.05, est.positions.shape),
                                est.quats)
            ev.write_tum(gt_path, gt)
            ev.write_tum(est_path, est)
            ours = ev.evaluate(ev.read_tum(gt_path), ev.read_tum(est_path))
            ref, e = evo_sync.associate_trajectories(evo_files.read_tum_trajectory_file(gt_path),
                                                     evo_files.read_tum_trajectory_file(est_path))
            e.align(ref, correct_scale=False)
            ape = evo_metrics.APE(evo_metrics.PoseRelation.translation_part)
            ape.process_data((ref, e))
            self.assertAlmostEqual(ours["ate_rmse_m"], ape.get_statistic(
                evo_metrics.StatisticsType.rmse), places=6)
            rpe = evo_metrics.RPE(evo_metrics.PoseRelation.translation_part, 10.0,
                                  evo_metrics.Unit.meters, all_pairs=False)
            rpe.process_data((ref, e))
            self.assertAlmostEqual(ours["rpe_10m_rmse_m"], rpe.get_statistic(
                evo_metrics.StatisticsType.rmse), places=6)


if __name__ == "__main__":
    unittest.main()


class EvoReferenceTest(unittest.TestCase):
    """Figures evo 1.38.1 printed for the same files (run once by hand, with evo installed outside
    the project: `evo_ape tum gt.tum est.tum -a` and `evo_rpe tum gt.tum est.tum -a --delta 10
    --delta_unit m`), so that a change in our association, alignment or pair selection shows."""

    def test_same_figures_as_evo_printed(self):
        gt = figure_eight(rate_hz=50.0)
        rng = np.random.default_rng(7)
        n = len(gt.stamps)
        drift = np.c_[np.linspace(0, 0.3, n), np.zeros(n), np.zeros(n)]
        est = ev.Trajectory(gt.stamps + 0.002,
                            gt.positions + rng.normal(0, 0.02, gt.positions.shape) + drift,
                            gt.quats)
        est = transformed(est, rot_axis([0.0, 0.0, 1.0], 0.4), np.array([3.0, -2.0, 0.5]))
        with tempfile.TemporaryDirectory() as folder:
            ev.write_tum(os.path.join(folder, "gt.tum"), gt)
            ev.write_tum(os.path.join(folder, "est.tum"), est)
            r = ev.evaluate(ev.read_tum(os.path.join(folder, "gt.tum")),
                            ev.read_tum(os.path.join(folder, "est.tum")))
        self.assertAlmostEqual(r["ate_rmse_m"], 0.092933, places=6)
        self.assertAlmostEqual(r["ate_max_m"], 0.193246, places=6)
        self.assertAlmostEqual(r["rpe_10m_rmse_m"], 0.047275, places=6)
