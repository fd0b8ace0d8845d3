#!/usr/bin/python3
"""scripts/regression_baseline.py: the margin rule and the rewritten baseline."""
import importlib.util
import io
import math
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stdout

import yaml

sys.dont_write_bytecode = True
SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
spec = importlib.util.spec_from_file_location("regression_baseline",
                                              os.path.join(SCRIPTS, "regression_baseline.py"))
rb = importlib.util.module_from_spec(spec)
spec.loader.exec_module(rb)


def seed(n, ate, drift=0.01, rot=0.1, poses=3900, fused=600000):
    return {"seed": n, "ate_m": ate, "end_drift_m": drift, "rotation_deg": rot, "poses": poses,
            "points_fused": fused, "scans": 200, "scans_refused": 0, "points": 6100000 + n,
            "imu_refused": 0, "saturated_gyro": 0, "saturated_accel": 0}


class MarginRule(unittest.TestCase):
    def test_three_standard_errors_between_floor_and_cap(self):
        mean, sigma, m = rb.margin([1.0, 1.1, 0.9], 0.10, 0.25)
        self.assertAlmostEqual(mean, 1.0)
        self.assertAlmostEqual(sigma, 0.1)
        self.assertAlmostEqual(m, 3 * 0.1 / math.sqrt(3))  # 0.173: between 0.10 and 0.25

    def test_floor_for_identical_seeds_and_cap_for_wild_ones(self):
        self.assertAlmostEqual(rb.margin([2.0, 2.0, 2.0], 0.10, 0.25)[2], 0.2)
        self.assertAlmostEqual(rb.margin([1.0, 3.0, 5.0], 0.10, 0.25)[2], 0.75)

    def test_a_thirty_percent_worse_ate_always_exceeds_the_limit(self):
        for values in ([1.0, 1.0, 1.0], [1.0, 2.0, 9.0], [0.001, 0.0012, 0.0018]):
            mean, _, m = rb.margin(values, *rb.UPPER["ate_m"])
            self.assertGreater(1.3 * mean, mean + m)

    def test_other_upper_figures_stay_within_twice_the_measured(self):
        mean, _, m = rb.margin([1.0, 5.0, 9.0], *rb.UPPER["end_drift_m"])
        self.assertLessEqual(mean + m, 2.0 * mean)


class Rewrite(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        d = self.tmp.name
        self.results = os.path.join(d, "results")
        os.makedirs(self.results)
        self.cases = os.path.join(d, "cases.yaml")
        self.baseline = os.path.join(d, "baseline.yaml")
        with open(self.cases, "w") as f:
            yaml.safe_dump({"simulated": [{"name": "a", "seeds": [1, 2]},
                                          {"name": "later", "requires_option": "--x"}],
                            "real": [{"name": "clip"}]}, f)
        self.write_results(0.002)
        with open(os.path.join(self.results, "clip.yaml"), "w") as f:
            yaml.safe_dump({"kind": "real", "case": "clip", "scans": 2, "scans_refused": 0,
                            "points": 91525, "imu_samples": 17, "imu_refused": 0,
                            "point_times": "per-point time from field 't' (uint32, ns)"}, f)

    def tearDown(self):
        self.tmp.cleanup()

    def write_results(self, ate):
        with open(os.path.join(self.results, "a.yaml"), "w") as f:
            yaml.safe_dump({"kind": "simulated", "case": "a",
                            "seeds": [seed(1, ate), seed(2, 1.2 * ate)]}, f)

    def run_update(self):
        out = io.StringIO()
        with redirect_stdout(out):
            rc = rb.main(["--results", self.results, "--baseline", self.baseline,
                          "--cases", self.cases])
        return rc, out.getvalue()

    def test_written_baseline_reads_back_and_changes_are_printed(self):
        rc, out = self.run_update()
        self.assertEqual(rc, 0, out)
        with open(self.baseline) as f:
            base = yaml.safe_load(f)
        a = base["simulated"]["a"]
        self.assertEqual(a["seeds"], [1, 2])
        self.assertAlmostEqual(a["upper"]["ate_m"]["measured"], 0.0022)
        self.assertEqual(a["exact"]["points"], [6100001, 6100002])
        self.assertEqual(base["real"]["clip"]["point_times"],
                         "per-point time from field 't' (uint32, ns)")
        self.assertIn("a: new case", out)
        self.write_results(0.003)
        rc, out = self.run_update()
        self.assertEqual(rc, 0)
        self.assertIn("a ate_m: 0.0022 -> 0.0033 (+50.0 %)", out)

    def test_a_case_without_results_keeps_the_old_baseline(self):
        os.remove(os.path.join(self.results, "a.yaml"))
        rc, out = self.run_update()
        self.assertEqual(rc, 1)
        self.assertIn("no results for case a", out)
        self.assertFalse(os.path.exists(self.baseline))


if __name__ == "__main__":
    unittest.main()
