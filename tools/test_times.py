#!/usr/bin/env python3
# Usage: .venv/bin/python -m pytest --junitxml=times.xml && .venv/bin/python tools/test_times.py times.xml
"""The suite's time by file, longest first, from the JUnit XML report pytest writes with
``--junitxml``: the seconds of every test of a file (setup, call and teardown), summed. Under
pytest-xdist the two workers run files side by side, so the column adds up to about twice the
wall time of the run."""
import collections
import sys
import xml.etree.ElementTree as ET


def times_by_file(path):
    """``[(file, seconds, tests)]`` of the report at ``path``, the longest file first."""
    seconds, tests = collections.Counter(), collections.Counter()
    for case in ET.parse(path).getroot().iter("testcase"):
        name = case.get("classname") or ""
        # "tests.test_dq" or "tests.test_dq.TestClass": the module; a notebook's cells carry its path
        if ".ipynb" in name:   # "notebooks.solutions.02_homework_solution.ipynb"
            name = name[:name.index(".ipynb")].replace(".", "/") + ".ipynb"
        else:                  # "tests.browser.test_harness", "tests.test_dq.TestClass", "dqlesson.dq"
            name = "/".join(p for p in name.split(".") if not p[:1].isupper()) + ".py"
        seconds[name] += float(case.get("time") or 0.0)
        tests[name] += 1
    return [(name, total, tests[name]) for name, total in seconds.most_common()]


def main(path):
    rows = times_by_file(path)
    for name, total, count in rows:
        print(f"{total:8.1f} s {count:6d}  {name}")
    print(f"{sum(t for _, t, _ in rows):8.1f} s {sum(c for *_, c in rows):6d}  in all")


if __name__ == "__main__":
    main(*sys.argv[1:])
