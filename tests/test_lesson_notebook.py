"""Notebook 01 as committed (its outputs are those of Run All): each exercise comes before what
gives its answer away, an unanswered exercise shows no red table, what an app user cannot use is
tagged for Voilà to drop, and the two loops the notebook writes run a robot with two joints."""
import math
from pathlib import Path

import nbformat
import numpy as np
import pytest

from dqlesson import DQ, planar, vec3
from dqlesson.control import closed_loop_position_control, open_loop_velocity_control

LESSON = Path(__file__).resolve().parents[1] / "notebooks" / "01_robot_control_basics.ipynb"
CELLS = nbformat.read(LESSON, as_version=4).cells


def text(cell):
    """A cell's source and the text of its outputs."""
    outputs = [str(o.get("text", "")) + str(o.get("data", {}).get("text/plain", "")) + str(o.get("data", {}).get("text/html", ""))
               for o in cell.get("outputs", [])]
    return cell.source + "\n".join(outputs)


def index(needle):
    """The index of the first cell whose source holds ``needle``."""
    return next(i for i, cell in enumerate(CELLS) if needle in cell.source)


#: exercise (the call of its check) → texts that give its answer away. The answers are written
#: here from the maths: −arccos 0.5 = −π/3 = −1.0472; ‖(2.4, −1.8)‖ − 1 = 2; 0 < ητ < 2;
#: 2 l1/‖(0.16, −0.78)‖ = 2.51.
REVEALS = {
    "check_other_ikm_branch(": ["-1.0472", "−1.0472", "-\\pi/3", "−π/3", "-1.047"],
    "check_final_error(": ["(0.8, -0.6", "3 - 1 = 2", "l_1\\,\\boldsymbol{t}_d/\\lVert\\boldsymbol{t}_d\\rVert"],
    "check_stable_range(": ["0 < \\eta\\tau < 2", "0 < ητ < 2", "\\eta\\tau < 2"],
    "check_gain_limit(": ["2l_1/\\lVert", "2 l1/‖", "2.51"],
}


@pytest.mark.parametrize("call", REVEALS)
def test_each_exercise_comes_before_what_answers_it(call):
    at = index(call)
    for i, cell in enumerate(CELLS[:at]):
        for reveal in REVEALS[call]:
            assert reveal not in text(cell), f"cell {i} gives away the answer of {call}…) in cell {at}: {reveal!r}"
    # ... and the answer is given after it (else the test above would hold for any text)
    assert any(any(r in text(cell) for r in REVEALS[call]) for cell in CELLS[at:])


def test_after_run_all_no_exercise_reads_as_failed():
    checks = [cell for cell in CELLS if cell.cell_type == "code" and "passed = check_" in cell.source]
    assert len(checks) == 5
    for cell in checks:
        shown = text(cell)
        assert "not answered yet" in shown
        assert "failed" not in shown and "#cf222e" not in shown and "<table" not in shown


def test_what_an_app_user_cannot_use_is_hidden_from_voila():
    def hidden(cell):
        return "voila-hide" in cell.metadata.get("tags", [])

    cannot = [cell for cell in CELLS if any(s in cell.source for s in ("passed = check_", "eplace `None", "Run All"))]
    assert len(cannot) == 11 and all(hidden(cell) for cell in cannot)
    # every exercise's answer goes with it, and no panel is hidden
    assert all(hidden(CELLS[index(call) + 1]) for call in REVEALS)
    assert not any(hidden(cell) for cell in CELLS if "widgets." in cell.source and "_panel(" in cell.source)


def loops():
    """The notebook's own open_loop and closed_loop functions."""
    namespace = {"np": np, "vec3": vec3, "DQ": DQ}
    for name in ("def open_loop(", "def closed_loop("):
        source = CELLS[index(name)].source
        exec(source[:source.index("\n\n\n")], namespace)        # the function, not the example run after it
    return namespace["open_loop"], namespace["closed_loop"]


def test_the_notebooks_loops_run_a_robot_with_two_joints():
    open_loop, closed_loop = loops()
    arm = planar.TwoDofPlanarRobot(1.0, 1.0)
    thetas = closed_loop(arm, [0.0, math.pi / 2], DQ([0.0, 2.0, 0.0]))
    run = closed_loop_position_control(arm, [0.0, math.pi / 2], [0.0, 2.0, 0.0])
    assert thetas.shape == run.theta.shape and thetas.shape[1] == 2
    np.testing.assert_allclose(thetas, run.theta, rtol=0, atol=1e-9)
    thetas = open_loop(arm, [0.3, 1.2], DQ([0.5, -0.2, 0.0]), t_final=0.05)
    run = open_loop_velocity_control(arm, [0.3, 1.2], [0.5, -0.2, 0.0], tau=0.001, t_final=0.05)
    np.testing.assert_allclose(thetas, run.theta, rtol=0, atol=1e-9)
