"""Notebooks 04a, 04b and the solution as committed: the facts' re-run numbers are in their
outputs (nbval then holds them), exercises come before what reveals them and start unanswered,
and the exercise notebook leaves every part for the student."""
import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def cells(name):
    return json.loads((NOTEBOOKS / name).read_text(encoding="utf-8"))["cells"]


def text_of(cell):
    out = []
    for o in cell.get("outputs", []):
        out.append("".join(o.get("text", "")))
        out.append("".join(o.get("data", {}).get("text/plain", "")))
    return "".join(out)


def outputs(name):
    return "\n".join(text_of(c) for c in cells(name) if c["cell_type"] == "code")


def test_the_lessons_numbers_are_in_the_committed_outputs():
    text = outputs("04a_dh_pose_control.ipynb")
    assert "t = [ 2.7374 -0.2045] m" in text                       # the FKM demo
    assert "0.9597 - 0.2812k + E*(1.3422i + 0.2867j)" in text
    assert "t after 1 s: [1.2465 1.2509] m" in text                # translation control
    assert "angle after 1 s: 0.500 rad" in text                     # rotation control
    assert "t after 1 s: [1.2445 1.2516] m, angle 0.500 rad | max |u| = 9.77 rad/s" in text   # pose control
    assert text.count("same run: True") == 3 and "False" not in re.sub(r"check.*failed", "", text)


def test_the_solution_reproduces_the_homework_reference_table():
    text = outputs("solutions/04b_homework_solution.ipynb")
    assert "['0.035', '0.015', '0.017']" in text
    assert text.count("all checks passed") == 4


def test_the_exercise_notebook_leaves_every_part_open():
    text = outputs("04b_homework.ipynb")
    assert "all checks passed" not in text and text.count("some checks failed") == 4


@pytest.mark.parametrize("exercise, reveal", [
    ('check_exercise("phi"', "rotation angle ="),
    ('check_exercise("rank_jt"', "J_t =\n"),
    ('check_exercise("remaining"', "error left:"),
])
def test_each_exercise_comes_before_what_reveals_it_and_starts_unanswered(exercise, reveal):
    code = [c for c in cells("04a_dh_pose_control.ipynb") if c["cell_type"] == "code"]
    asked = next(i for i, c in enumerate(code) if exercise in "".join(c["source"]))
    shown = next(i for i, c in enumerate(code) if reveal in text_of(c))
    assert asked < shown
    assert "= None" in "".join(code[asked]["source"]) and "not answered yet" in text_of(code[asked])
