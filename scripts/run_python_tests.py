#!/usr/bin/python3
"""Runs the Python unittest files (test_*.py) in one or more folders and writes their results as
JUnit XML:  run_python_tests.py OUT.xml FOLDER [FOLDER ...]"""
import sys
import unittest
import xml.etree.ElementTree as ET


class XmlResult(unittest.TextTestResult):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.cases = []

    def addSuccess(self, test):
        super().addSuccess(test)
        self.cases.append((test, "passed", ""))

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self.cases.append((test, "failed", self._exc_info_to_string(err, test)))

    def addError(self, test, err):
        super().addError(test, err)
        self.cases.append((test, "failed", self._exc_info_to_string(err, test)))

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self.cases.append((test, "skipped", reason))


def main():
    out_path, folders = sys.argv[1], sys.argv[2:]
    suite = unittest.TestSuite()
    for folder in folders:
        suite.addTests(unittest.defaultTestLoader.discover(folder, pattern="test_*.py",
                                                           top_level_dir=folder))
    runner = unittest.TextTestRunner(resultclass=XmlResult, verbosity=1)
    result = runner.run(suite)
    root = ET.Element("testsuite", name="python")
    for test, outcome, detail in result.cases:
        case = ET.SubElement(root, "testcase", classname="python." + type(test).__name__,
                             name=test.id().split(".")[-1])
        if outcome == "failed":
            ET.SubElement(case, "failure", message=detail[:2000])
        elif outcome == "skipped":
            ET.SubElement(case, "skipped", message=detail)
    ET.ElementTree(root).write(out_path)
    return 0 if result.wasSuccessful() else 1


if __name__ == "__main__":
    sys.exit(main())
