#!/usr/bin/python3
"""Counts test results for scripts/test and prints `N passed, M failed, K skipped` last.

Reads every JUnit XML file that `catkin_make run_tests` wrote for this package (gtest, rostest)
and the Python unittest result file that scripts/test wrote, de-duplicating test cases that
rostest reports twice (its own XML wraps the test node's). Nothing that did not run can pass:
  - each catkin MISSING-<file>.xml (a test binary that is missing, crashed or timed out before
    writing its XML) is one failure of its own;
  - --registered: each test catkin registered (`make help`: run_tests_<pkg>_gtest_<name>,
    run_tests_<pkg>_rostest_<path>) must have left its result file, else it is a failure;
  - --sources: each test source under the test folder (*_test.cpp, *.test) must be registered,
    else it is a failure (a test whose registration was lost would vanish silently);
  - --exit-status FILE=RC: a runner that exited non-zero without a failing case in FILE (or
    without writing FILE) is a failure.
Every skipped test is named, on its own line and on the last line. Exit status: 0 only when at
least one test ran and none failed.
"""
import argparse
import glob
import os
import sys
import xml.etree.ElementTree as ET

ORDER = {"passed": 0, "skipped": 1, "failed": 2}


def read_cases(path):
    """Yields (key, outcome, detail) for every testcase in a JUnit XML file."""
    base = os.path.basename(path)
    if base.startswith("MISSING-"):
        # catkin's placeholder; all of them have the same test case name, so key it by file.
        name = base[len("MISSING-"):-len(".xml")]
        yield ("MISSING." + name, "failed",
               "no result from %s: the test binary is missing, crashed or timed out before "
               "writing its XML" % name)
        return
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        yield (base, "failed", "unreadable XML: %s" % error)
        return
    for case in root.iter("testcase"):
        key = "%s.%s" % (case.get("classname", ""), case.get("name", ""))
        failure = case.find("failure")
        if failure is None:
            failure = case.find("error")
        if failure is not None:
            text = (failure.get("message") or failure.text or "").strip()
            yield (key, "failed", text[:2000])
        elif case.find("skipped") is not None or case.get("result") == "skipped" \
                or case.get("status") == "notrun":
            skipped = case.find("skipped")
            text = "" if skipped is None else (skipped.get("message") or skipped.text or "")
            yield (key, "skipped", text.strip()[:300])
        else:
            yield (key, "passed", "")


def expected_result(kind, name):
    """The result file catkin's run target of a registered test writes."""
    if kind == "gtest":
        return "gtest-%s.xml" % name
    # rostest's target name is <path>.test or <stem>__<args>.test; its XML is named by the part
    # before the first dot (CMake's NAME_WE), e.g. node__bag__work_ci_.build.. -> node__bag__work_ci_.
    return "rostest-%s.xml" % name.split(".")[0]


def read_registered(path):
    """(kind, name) pairs from `kind name` lines."""
    out = []
    with open(path) as f:
        for line in f:
            words = line.split()
            if len(words) == 2:
                out.append((words[0], words[1]))
    return out


def registration_failures(registered, files):
    """A failure per registered test without a result file (neither the XML nor MISSING-)."""
    names = {os.path.basename(f) for f in files}
    out = []
    for kind, name in registered:
        want = expected_result(kind, name)
        if want not in names and "MISSING-" + want not in names:
            out.append(("NO_RESULT." + name, "failed",
                        "registered %s %s wrote no %s" % (kind, name, want)))
    return out


def source_failures(test_root, registered):
    """A failure per test source under test_root that no registered test builds."""
    gtests = [name for kind, name in registered if kind == "gtest"]
    rostests = [name for kind, name in registered if kind == "rostest"]
    out = []
    for path in sorted(glob.glob(os.path.join(test_root, "**", "*_test.cpp"), recursive=True)):
        stem = os.path.basename(path)[:-len(".cpp")]
        if not any(name == stem or name.endswith("_" + stem) for name in gtests):
            out.append(("UNREGISTERED." + stem, "failed",
                        "%s is not built as a registered gtest" % os.path.relpath(path, test_root)))
    for path in sorted(glob.glob(os.path.join(test_root, "**", "*.test"), recursive=True)):
        base = os.path.basename(path)
        stem = base[:-len(".test")]
        if not any(name == base or name.endswith("_" + base) or name.startswith(stem + "__")
                   for name in rostests):
            out.append(("UNREGISTERED." + base, "failed",
                        "%s is not registered as a rostest" % os.path.relpath(path, test_root)))
    return out


def exit_status_failures(specs, outcomes_by_file):
    out = []
    for spec in specs:
        path, _, rc = spec.rpartition("=")
        if rc in ("", "0"):
            continue
        if "failed" not in outcomes_by_file.get(path, set()):
            out.append(("EXIT." + os.path.basename(path), "failed",
                        "the runner writing %s exited %s without a failing test in it" % (path, rc)))
    return out


def collect(files):
    outcomes = {}
    by_file = {}
    for path in files:
        for key, outcome, detail in read_cases(path):
            by_file.setdefault(path, set()).add(outcome)
            # rostest's own XML repeats the node's cases: keep the worst outcome per case.
            previous = outcomes.get(key)
            if previous is None or ORDER[outcome] > ORDER[previous[0]]:
                outcomes[key] = (outcome, detail, os.path.basename(path))
    return outcomes, by_file


def summary_line(passed, failed, skipped):
    line = "%d passed, %d failed, %d skipped" % (passed, failed, len(skipped))
    if skipped:
        line += " (%s)" % ", ".join(skipped)
    return line


def main(argv):
    parser = argparse.ArgumentParser()
    parser.add_argument("results_dir", help="catkin test_results folder of the package")
    parser.add_argument("--extra", action="append", default=[], help="more JUnit XML files")
    parser.add_argument("--exit-status", action="append", default=[], metavar="FILE=RC",
                        help="exit status of the runner that wrote FILE")
    parser.add_argument("--registered", help="`kind name` lines of the registered tests")
    parser.add_argument("--sources", help="test source folder: every test in it must be registered")
    args = parser.parse_args(argv)

    files = sorted(glob.glob(os.path.join(args.results_dir, "**", "*.xml"), recursive=True))
    files += [f for f in args.extra if os.path.exists(f)]
    outcomes, by_file = collect(files)
    extra = exit_status_failures(args.exit_status, by_file)
    if args.registered:
        registered = read_registered(args.registered) if os.path.exists(args.registered) else []
        if not registered:
            extra.append(("NO_RESULT.registered_tests", "failed",
                          "no registered tests found in %s" % args.registered))
        extra += registration_failures(registered, files)
        if args.sources:
            extra += source_failures(args.sources, registered)
    for key, outcome, detail in extra:
        outcomes[key] = (outcome, detail, "scripts/test_summary.py")

    failed = [(k, v) for k, v in sorted(outcomes.items()) if v[0] == "failed"]
    skipped = [(k, v) for k, v in sorted(outcomes.items()) if v[0] == "skipped"]
    passed = sum(1 for v in outcomes.values() if v[0] == "passed")
    for key, (_, detail, source) in skipped:
        # gtest puts "file:line" first and the GTEST_SKIP() message after it: show the message.
        lines = [line.strip() for line in detail.splitlines() if line.strip()]
        print("SKIPPED %s (%s): %s" % (key, source, " ".join(lines[-2:]) if lines else ""))
    for key, (_, detail, source) in failed:
        print("FAILED  %s (%s)\n        %s" % (key, source, detail.replace("\n", "\n        ")))
    if not outcomes:
        print("no test results found in %s" % args.results_dir)
    print(summary_line(passed, len(failed), [k for k, _ in skipped]))
    return 0 if outcomes and not failed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
