#!/usr/bin/python3
"""docs/ROBUSTNESS.md: every case names a test that exists (or says that it has none).

Each row of a table with a `test` column must name at least one test: a gtest (`Suite.Name`,
`Name` or a `Prefix*` of names), a test file (`cloud_malformed_test`, `bad_input.test`) or a
fuzz harness (`test/fuzz/fuzz_cloud.cpp`), and every test name it gives must exist in test/.
A row may say "same" (the test of the row above) or "no automated test".
"""
import glob
import os
import re
import sys
import unittest

sys.dont_write_bytecode = True
ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
DOC = os.path.join(ROOT, "docs", "ROBUSTNESS.md")

TEST_MACRO = re.compile(r"\b(?:TEST|TEST_F|TEST_P)\(\s*(\w+)\s*,\s*(\w+)\s*\)")
# Test names are CamelCase words of some length, optionally Suite.Name, optionally a prefix*.
NAME = re.compile(r"\b((?:[A-Z]\w+\.)?[A-Z][a-z0-9]+(?:[A-Z][A-Za-z0-9]*)+\*?)")
FILE = re.compile(r"\b(\w+_test|\w+\.test|test/[\w/]+\.cpp)\b")


def known_tests():
    names, files = set(), set()
    for path in glob.glob(os.path.join(ROOT, "test", "**", "*"), recursive=True):
        base = os.path.basename(path)
        if base.endswith("_test.cpp"):
            files.add(base[:-len(".cpp")])
        if base.endswith(".test"):
            files.add(base)
        if path.endswith(".cpp"):
            files.add(os.path.relpath(path, ROOT))
            with open(path, errors="replace") as f:
                for suite, name in TEST_MACRO.findall(f.read()):
                    names.update({suite, name, suite + "." + name})
    return names, files


def split_row(line):
    """Cells of a Markdown table row; `\\|` inside a cell is not a separator."""
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip().strip("|"))]


def rows_with_tests(text):
    """(case, test cell) of every table that has a `test` column."""
    out, test_col = [], None
    for line in text.splitlines():
        if not line.startswith("|"):
            test_col = None
            continue
        cells = split_row(line)
        if test_col is None:
            test_col = cells.index("test") if "test" in cells else -1
            continue
        if test_col < 0 or set(cells[0]) <= set("-: "):
            continue
        out.append((cells[0], cells[test_col] if test_col < len(cells) else ""))
    return out


def problems(text, names, files):
    found = []
    previous_ok = False
    for case, cell in rows_with_tests(text):
        lower = cell.lower()
        if lower == "same":
            if not previous_ok:
                found.append("#%s says 'same' after a case without a test" % case)
            continue
        if "no automated test" in lower:
            previous_ok = False
            continue
        wanted = [n for n in NAME.findall(cell) if len(n) >= 8]
        given = wanted + FILE.findall(cell)
        missing = [n for n in wanted if not (n in names or (n.endswith("*") and any(
            k.startswith(n[:-1]) for k in names)))]
        missing += [f for f in FILE.findall(cell) if f not in files]
        if not given:
            found.append("#%s names no test: %r" % (case, cell))
        for name in missing:
            found.append("#%s names %s, which is not a test in test/" % (case, name))
        previous_ok = bool(given) and not missing
    return found


class RobustnessDoc(unittest.TestCase):
    def test_every_case_names_existing_tests(self):
        with open(DOC) as f:
            text = f.read()
        names, files = known_tests()
        rows = rows_with_tests(text)
        self.assertGreater(len(rows), 60, "tables of docs/ROBUSTNESS.md not found")
        self.assertEqual(problems(text, names, files), [])

    def test_the_checker_catches_a_wrong_name_and_a_missing_test(self):
        names, files = {"Suite", "RealName", "Suite.RealName"}, {"a_test", "b.test"}
        doc = ("| # | input | test |\n|---|---|---|\n| 1 | x | a_test RealName |\n"
               "| 2 | y | same |\n| 3 | z | MisspeltName |\n| 4 | w | nothing here |\n"
               "| 5 | v | no automated test |\n")
        self.assertEqual(problems(doc, names, files), [
            "#3 names MisspeltName, which is not a test in test/",
            "#4 names no test: 'nothing here'"])


if __name__ == "__main__":
    unittest.main()
