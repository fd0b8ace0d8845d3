"""Live runs that cannot start name the missing tool / Python module and its Debian package
(no ROS master or peer needed)."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from pwlio_bench import live, odom_recorder  # noqa: E402


def _shadow(tmp, module):
    """A package `module` without its .msg submodule, first on PYTHONPATH (as if the Debian
    package of the message module were not installed)."""
    os.makedirs(os.path.join(tmp, module))
    open(os.path.join(tmp, module, "__init__.py"), "w").close()
    return dict(os.environ, PATH="/usr/bin:/bin", PYTHONPATH=tmp + os.pathsep +
                os.environ.get("PYTHONPATH", ""))


class MissingModules(unittest.TestCase):
    def test_unknown_module_is_named(self):
        missing = odom_recorder.missing_modules(("no_such_module_pwlio.msg",))
        self.assertEqual(list(missing), ["no_such_module_pwlio"])
        self.assertIn("provides 'no_such_module_pwlio'", odom_recorder.missing_text(missing))

    def test_every_import_has_a_debian_package(self):
        for module in odom_recorder.IMPORTS:
            self.assertIn(module.split(".")[0], odom_recorder.DEBIAN_PACKAGES)

    def test_recorder_check_names_the_package(self):
        with tempfile.TemporaryDirectory() as tmp:
            env = _shadow(tmp, "geometry_msgs")
            r = subprocess.run(["/usr/bin/python3", live.RECORDER, "--check"], env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.assertEqual(r.returncode, odom_recorder.MISSING_EXIT)
        self.assertIn("python3-geometry-msgs", r.stderr)
        self.assertNotIn("python3-nav-msgs", r.stderr)  # installed; it failed on geometry_msgs


class Preflight(unittest.TestCase):
    def test_missing_tools_named_with_their_packages(self):
        env = dict(os.environ, PATH="/nonexistent")
        with self.assertRaises(live.LiveError) as ctx:
            live.preflight(env)
        text = str(ctx.exception)
        for tool, pkg in live.TOOL_PACKAGES:
            self.assertIn("'{}' not found".format(tool), text)
            self.assertIn(pkg, text)

    @unittest.skipUnless(shutil.which("roscore", path="/usr/bin"), "ROS tools not installed")
    def test_missing_module_stops_the_preflight(self):
        with tempfile.TemporaryDirectory() as tmp:
            with self.assertRaises(live.LiveError) as ctx:
                live.preflight(_shadow(tmp, "nav_msgs"))
        self.assertIn("Python module 'nav_msgs' missing", str(ctx.exception))
        self.assertIn("python3-nav-msgs", str(ctx.exception))


if __name__ == "__main__":
    unittest.main()
