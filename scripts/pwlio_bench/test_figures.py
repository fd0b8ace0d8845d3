"""Unit tests of the benchmark's derived figures on synthetic inputs (numpy only, no ROS).

  /usr/bin/python3 -m unittest discover -s scripts/pwlio_bench -p 'test_*.py'
"""
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import tempfile  # noqa: E402

from pwlio_bench import document, figures, limits, suite, targets  # noqa: E402

TARGETS = {"error_ratio": 0.7, "cpu_ratio": 0.5, "min_real_time_factor": 10.0}


def samples_linear(n, bag_bytes, cpu_per_sample, rss_start=50.0, rss_slope=0.0):
    """(wall, rss, cpu, bag offset) samples of a run reading the bag at a constant rate."""
    return [(0.5 * i, rss_start + rss_slope * i, cpu_per_sample * i, bag_bytes * i / (n - 1))
            for i in range(n)]


class FiguresTest(unittest.TestCase):
    def test_progress_maps_read_bytes_to_data_time(self):
        s = samples_linear(11, 1000, 0.1)
        np.testing.assert_allclose(figures.data_progress(s, 1000, 60.0), np.linspace(0, 60, 11))

    def test_progress_ignores_the_index_read_at_open(self):
        s = samples_linear(11, 1000, 0.1)
        s[1] = s[1][:3] + (990,)  # rosbag reads the index at the end of the file first
        s[0] = s[0][:3] + (990,)
        progress = figures.data_progress(s, 1000, 60.0)
        self.assertEqual(progress[1], 0.0)  # before the first offset in the first half
        self.assertAlmostEqual(progress[2], 12.0)
        s[1] = s[1][:3] + (100,)
        s[5] = s[5][:3] + (50,)  # a backward seek must not hold back the samples before it
        progress = figures.data_progress(s, 1000, 60.0)
        self.assertAlmostEqual(progress[4], 24.0)
        self.assertAlmostEqual(progress[5], 24.0)
        self.assertTrue(np.all(np.diff(progress) >= 0))

    def test_cpu_per_scan_is_cpu_over_replayed_scans(self):
        # 10 samples over 60 s of data: 6 s (= 60 scans of 0.1 s) per step, 0.3 CPU s per step
        s = samples_linear(11, 1000, 0.3)
        t, ms = figures.cpu_per_scan_series(s, figures.data_progress(s, 1000, 60.0), 0.1)
        np.testing.assert_allclose(ms, 5.0)  # 300 ms / 60 scans
        self.assertAlmostEqual(t[0], 3.0)

    def test_rss_growth_early_mark_is_first_minute_or_half(self):
        s = samples_linear(101, 1000, 0.1, rss_start=100.0, rss_slope=1.0)  # 100 .. 200 MB
        long_run = figures.rss_growth(s, figures.data_progress(s, 1000, 600.0), 600.0)
        self.assertEqual(long_run["mark_s"], 60.0)
        self.assertAlmostEqual(long_run["early_mb"], 110.0)
        self.assertAlmostEqual(long_run["growth_mb"], 90.0)
        short = figures.rss_growth(s, figures.data_progress(s, 1000, 30.0), 30.0)
        self.assertAlmostEqual(short["early_mb"], 150.0)

    def test_latency_is_sweep_wait_imu_period_and_scan_cpu(self):
        lat = figures.latency({"scan_cpu_ms_p50": 10.0, "scan_cpu_ms_max": 30.0}, {}, 0.1, 200.0)
        self.assertAlmostEqual(lat["p50_ms"], 50.0 + 2.5 + 10.0)
        self.assertAlmostEqual(lat["max_ms"], 100.0 + 5.0 + 30.0)

    def test_meta_get_reads_sections(self):
        meta = {"cloud": {"scan_period": 0.05}, "imu": {"rate": 400.0}}
        self.assertEqual(figures.meta_get(meta, "cloud", "scan_period", 0.1), 0.05)
        self.assertEqual(figures.meta_get(meta, "imu", "missing", 1.0), 1.0)


class TargetsTest(unittest.TestCase):
    def fig(self, ate, cpu_s_per_s, rtf, saturated=0):
        return {"ate_rmse_m": ate, "cpu_s_per_s": cpu_s_per_s, "rtf_cpu": rtf,
                "saturated_gyro": saturated}

    def test_speed_target(self):
        # The peers' ratios are measured beside ours (compare.py, test_compare.py).
        good = targets.verdicts(self.fig(0.006, 0.1, 12.0), {}, TARGETS)
        self.assertEqual(targets.summary(good), "met")
        bad = targets.verdicts(self.fig(0.008, 0.25, 9.0), {}, TARGETS)
        self.assertEqual([v[3] for v in bad], [False])

    def test_saturation_target_needs_clipped_samples(self):
        run = {"target": {"tracked_ate_m": 0.25}}
        self.assertTrue(targets.verdicts(self.fig(0.1, 0.1, 20, 100), run, TARGETS)[0][3])
        self.assertFalse(targets.verdicts(self.fig(0.1, 0.1, 20, 0), run, TARGETS)[0][3])
        self.assertFalse(targets.verdicts(self.fig(3.0, 0.1, 20, 100), run, TARGETS)[0][3])

    def test_comparison_run_has_no_targets(self):
        self.assertEqual(targets.verdicts(self.fig(80, 0.1, 20), {"comparison_only": True},
                                          TARGETS), [])


class SuiteTest(unittest.TestCase):
    def test_simulate_args_and_key(self):
        opts = {"scene": "campus", "accel_in_g": True, "moving_start": False, "duration": 30}
        self.assertEqual(suite.simulate_args(opts),
                         ["--accel-in-g", "--duration", "30", "--scene", "campus"])
        self.assertNotEqual(suite.recording_key(opts),
                            suite.recording_key(dict(opts, duration=31)))
        self.assertEqual(suite.recording_key(opts), suite.recording_key(dict(opts)))

    def test_shipped_suite_loads_and_quick_shortens(self):
        path = os.path.join(os.path.dirname(__file__), "..", "..", "benchmark", "suite.yaml")
        s = suite.load_suite(path)
        runs = suite.select_runs(s, quick=True)
        self.assertTrue(all(r["simulate"]["duration"] <= 20 for r in runs))
        with self.assertRaises(suite.SuiteError):
            suite.select_runs(s, only="no_such_run")



class LongRunDocumentTest(unittest.TestCase):
    def test_progress_ignores_the_index_sweep_of_a_large_bag_at_open(self):
        bag = 1000
        opening = [(0.0, 20.0, 0.0, 40), (0.5, 30.0, 0.0, 400), (1.0, 40.0, 0.0, 950)]
        replay = [(1.5 + 0.5 * i, 48.0, 0.1 * i, 10 + 99 * i) for i in range(11)]
        p = figures.data_progress(opening + replay, bag, 100.0)
        self.assertTrue(np.all(p[:3] == 0.0))
        self.assertAlmostEqual(p[3], 1.0)
        self.assertAlmostEqual(p[-1], 100.0)

    def test_sampled_peak_is_vmhwm_not_the_runner_maxrss(self):
        s = [(0.5 * i, 30.0 + (i == 3) * 5.0, 0.1 * i, 10 * i, 31.0 + i) for i in range(6)]
        self.assertAlmostEqual(figures.sampled_peak_mb(s), 36.0)  # VmHWM of the last sample
        old = [x[:4] for x in s]  # samples without VmHWM: the VmRSS maximum
        self.assertAlmostEqual(figures.sampled_peak_mb(old), 35.0)

    def test_rss_over_time_rows_at_marks_and_end(self):
        s = [(0.5 * i, 40.0 + 0.01 * i, 0.1 * i, 0, 41.0) for i in range(2001)]
        table = limits.rss_over_time({"samples": s, "progress": np.linspace(0, 1000, 2001)})
        rows = table.split("\n")[2:]
        self.assertEqual([r.split(" | ")[0] for r in rows],
                         ["| 60", "| 300", "| 600", "| 900", "| 1000"])

    def test_update_long_rewrites_only_the_long_parts(self):
        doc = ("# Benchmark\n\n| main | table |\n\n- `main_run`: keep\n- `long_x`: old line\n\n"
               "## Long run: does memory stay flat?\n\nold text\n\n## Plots\n\n"
               "| long_x | `old` | 1 | 1.0 / 1.0 |\n")
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "BENCHMARK.md")
            with open(path, "w", encoding="utf-8") as f:
                f.write(doc)
            run = {"name": "long_x", "title": "t", "config": "c", "long": True,
                   "simulate": {"duration": 1800, "seed": 1}}
            rec = [("long_x", {"folder": "/a/new", "bag_mb": 2.0,
                               "generation": {"cpu_s": 3.0, "wall_s": 4.0}})]
            document.update_long(path, {"command": "cmd", "runs": [run], "recordings": rec,
                                        "long_text": "new text"})
            with open(path, "r", encoding="utf-8") as f:
                out = f.read()
        self.assertIn("| main | table |", out)
        self.assertIn("- `main_run`: keep", out)
        self.assertIn("new text", out)
        self.assertNotIn("old text", out)
        self.assertIn("--duration 1800", out)
        self.assertIn("| long_x | `new` | 2 | 3.0 / 4.0 |", out)


if __name__ == "__main__":
    unittest.main()
