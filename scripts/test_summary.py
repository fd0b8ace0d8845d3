#!/usr/bin/python3
"""Counts test results for scripts/test and prints `N passed, M failed[, K skipped]` last.

Reads every JUnit XML file that `catkin_make run_tests` wrote for this package (gtest, rostest)
and the Python unittest result file that scripts/test wrote, de-duplicating test cases that
rostest reports twice (its own XML wraps the test node's). A MISSING-*.xml (a test binary that
crashed or never wrote its XML) counts as a failure. Exit status: 0 only when at least one test
ran and none failed.
"""
import argparse
import glob
import os
import sys
import xml.etree.ElementTree as ET


def read_cases(path):
    """Yields (key, outcome, detail) for every testcase in a JUnit XML file."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as error:
        yield (os.path.basename(path), "failed", "unreadable XML: %s" % error)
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


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("results_dir", help="catkin test_results folder of the package")
    parser.add_argument("--extra", action="append", default=[], help="more JUnit XML files")
    args = parser.parse_args()

    files = sorted(glob.glob(os.path.join(args.results_dir, "**", "*.xml"), recursive=True))
    files += [f for f in args.extra if os.path.exists(f)]
    outcomes = {}
    order = {"passed": 0, "skipped": 1, "failed": 2}
    for path in files:
        for key, outcome, detail in read_cases(path):
            # rostest's own XML repeats the node's cases: keep the worst outcome per case.
            previous = outcomes.get(key)
            if previous is None or order[outcome] > order[previous[0]]:
                outcomes[key] = (outcome, detail, os.path.basename(path))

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
    line = "%d passed, %d failed" % (passed, len(failed))
    if skipped:
        line += ", %d skipped" % len(skipped)
    print(line)
    return 0 if outcomes and not failed else 1


if __name__ == "__main__":
    sys.exit(main())
