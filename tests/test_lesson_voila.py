"""The Voilà apps keep every heading and every introduction (issue 26, item 5): the app leaves out
the cells tagged ``voila-hide`` (tools/voila/voila.py), so such a markdown cell must hold only
what an app user cannot use — an exercise, its answer, the "Run All" how-to — and never a
section's heading or the sentence that introduces the next cell."""
import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
#: The tag the app's prelaunch hook leaves out (read from the configuration, which only Voilà can load).
HIDDEN_TAG = re.search(r'HIDDEN_TAG = "([^"]+)"', (ROOT / "tools" / "voila" / "voila.py").read_text()).group(1)
LESSONS = ["01_robot_control_basics", "03_explorations", "04a_dh_pose_control", "05a_singularities", "06a_qp_control"]


@pytest.mark.parametrize("name", LESSONS)
def test_hidden_cells_hold_no_heading_and_no_introduction(name):
    nb = nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4)
    hidden = [(i, cell.source) for i, cell in enumerate(nb.cells)
              if cell.cell_type == "markdown" and HIDDEN_TAG in cell.metadata.get("tags", [])]
    problems = []
    for i, source in hidden:
        if re.search(r"^\s{0,3}#+\s", source, flags=re.MULTILINE):
            problems.append(f"cell {i}: a heading in a hidden cell: {source.strip()[:60]!r}")
        if "</details>" in source and source.rsplit("</details>", 1)[1].strip():
            problems.append(f"cell {i}: text after the answer, lost in the app: "
                            f"{source.rsplit('</details>', 1)[1].strip()[:60]!r}")
    assert not problems, "\n".join(problems)


def test_the_lessons_do_hide_cells():
    """The check above has something to check: Parts 1–4 hide their exercises in the app."""
    for name in ("01_robot_control_basics", "04a_dh_pose_control", "05a_singularities", "06a_qp_control"):
        nb = nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4)
        assert any(HIDDEN_TAG in cell.metadata.get("tags", []) for cell in nb.cells), name
