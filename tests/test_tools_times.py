"""tools/test_times.py: the suite's time by file from pytest's JUnit XML report."""
import importlib.util
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("test_times", REPO / "tools" / "test_times.py")
test_times = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(test_times)

REPORT = """<?xml version="1.0" encoding="utf-8"?><testsuites><testsuite name="pytest">
<testcase classname="tests.test_dq" name="test_a" time="1.5" />
<testcase classname="tests.test_dq.TestProducts" name="test_b" time="0.25" />
<testcase classname="tests.browser.test_harness" name="test_lab" time="12.0" />
<testcase classname="notebooks.solutions.02_homework_solution.ipynb" name="Cell 0" time="3.0" />
<testcase classname="notebooks.solutions.02_homework_solution.ipynb" name="Cell 1" time="4.0" />
<testcase classname="dqlesson.dq" name="dqlesson.dq.DQ" time="0.5" />
</testsuite></testsuites>"""


def test_times_are_summed_by_file_longest_first(tmp_path):
    path = tmp_path / "times.xml"
    path.write_text(REPORT)
    assert test_times.times_by_file(path) == [
        ("tests/browser/test_harness.py", 12.0, 1), ("notebooks/solutions/02_homework_solution.ipynb", 7.0, 2),
        ("tests/test_dq.py", 1.75, 2), ("dqlesson/dq.py", 0.5, 1)]
