#!/usr/bin/python3
"""scripts/test_summary.py: nothing that did not run can pass."""
import importlib.util
import io
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stdout

sys.dont_write_bytecode = True
SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
spec = importlib.util.spec_from_file_location("test_summary",
                                              os.path.join(SCRIPTS, "test_summary.py"))
summary = importlib.util.module_from_spec(spec)
spec.loader.exec_module(summary)

MISSING = """<?xml version="1.0" encoding="UTF-8"?>
<testsuite tests="1" failures="1" time="1" errors="0" name="%s">
  <testcase name="test_ran" status="run" time="1" classname="Results">
    <failure message="Unable to find test results for %s, test did not run." type=""/>
  </testcase>
</testsuite>"""
PASSED = '<testsuite name="a"><testcase classname="A" name="%s"/></testsuite>'
SKIPPED = ('<testsuite name="s"><testcase classname="S" name="%s">'
           '<skipped message="clip x not found"/></testcase></testsuite>')


class Summary(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def run_summary(self, *args):
        out = io.StringIO()
        with redirect_stdout(out):
            rc = summary.main([self.dir] + list(args))
        return rc, out.getvalue().strip().splitlines()

    def test_each_missing_binary_is_its_own_failure(self):
        self.write("gtest-test_a.xml", PASSED % "one")
        self.write("MISSING-gtest-test_b.xml", MISSING % ("gtest-test_b.xml", "b"))
        self.write("MISSING-gtest-test_c.xml", MISSING % ("gtest-test_c.xml", "c"))
        rc, lines = self.run_summary()
        self.assertEqual(rc, 1)
        self.assertEqual(lines[-1], "1 passed, 2 failed, 0 skipped")

    def test_registered_test_without_result_fails(self):
        self.write("gtest-test_a.xml", PASSED % "one")
        registered = self.write("registered.txt", "gtest test_a\ngtest test_gone\n")
        rc, lines = self.run_summary("--registered", registered)
        self.assertEqual(rc, 1)
        self.assertIn("NO_RESULT.test_gone", "\n".join(lines))
        self.assertEqual(lines[-1], "1 passed, 1 failed, 0 skipped")

    def test_rostest_result_name_ends_at_the_first_dot(self):
        self.write("rostest-test_ros_bad.xml", PASSED % "bad")
        self.write("rostest-node__bag__work_ci_.xml", PASSED % "live")
        registered = self.write("registered.txt", "rostest test_ros_bad.test\n"
                                "rostest node__bag__work_ci_.build_synthetic.bag.test\n")
        rc, lines = self.run_summary("--registered", registered)
        self.assertEqual(rc, 0, lines)

    def test_unregistered_test_source_fails(self):
        src = os.path.join(self.dir, "src")
        os.makedirs(os.path.join(src, "unit"))
        open(os.path.join(src, "unit", "a_test.cpp"), "w").close()
        open(os.path.join(src, "unit", "lost_test.cpp"), "w").close()
        open(os.path.join(src, "node.test"), "w").close()
        open(os.path.join(src, "node_tf.test"), "w").close()
        self.write("gtest-test_unit_a_test.xml", PASSED % "one")
        self.write("rostest-node__bag__x_.xml", PASSED % "two")
        registered = self.write("registered.txt",
                                "gtest test_unit_a_test\nrostest node__bag__x_.y.bag.test\n")
        rc, lines = self.run_summary("--registered", registered, "--sources", src)
        self.assertEqual(rc, 1)
        text = "\n".join(lines)
        self.assertIn("UNREGISTERED.lost_test", text)
        self.assertIn("UNREGISTERED.node_tf.test", text)
        self.assertNotIn("UNREGISTERED.node.test", text)
        self.assertEqual(lines[-1], "2 passed, 2 failed, 0 skipped")

    def test_runner_exit_status_without_failing_case_fails(self):
        python = os.path.join(self.dir, "python.xml")  # never written: the runner crashed
        self.write("gtest-test_a.xml", PASSED % "one")
        rc, lines = self.run_summary("--extra", python, "--exit-status", python + "=1")
        self.assertEqual(rc, 1)
        self.assertEqual(lines[-1], "1 passed, 1 failed, 0 skipped")
        rc, _ = self.run_summary("--extra", python, "--exit-status", python + "=0")
        self.assertEqual(rc, 0)

    def test_skips_are_named_on_the_last_line(self):
        self.write("gtest-test_a.xml", PASSED % "one")
        self.write("gtest-test_s.xml", SKIPPED % "needs_clip")
        rc, lines = self.run_summary()
        self.assertEqual(rc, 0)
        self.assertEqual(lines[-1], "1 passed, 0 failed, 1 skipped (S.needs_clip)")
        self.assertTrue(any(l.startswith("SKIPPED S.needs_clip") and "clip x" in l for l in lines))

    def test_no_results_fail(self):
        rc, lines = self.run_summary()
        self.assertEqual(rc, 1)


if __name__ == "__main__":
    unittest.main()
