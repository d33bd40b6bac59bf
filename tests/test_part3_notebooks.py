"""Part 3's notebooks as a student meets them: the lesson's exercises checked on the spot, and the
homework notebook worked from the exercise (its skeleton filled with the solution's cells), run in
a real kernel and recorded there, then judged outside it as the class grader does."""
from __future__ import annotations

import json
import math
from pathlib import Path

import nbformat
import numpy as np
import pytest
from nbclient import NotebookClient

from dqlesson.homework import part3 as check
from dqlesson.homework.report import FAILED, NOT_TESTED

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


# ---------------------------------------------------------------------- the lesson's exercises
@pytest.mark.parametrize("name, right, wrong, words", [
    ("rank_B", 2, 1, "1×12 row"),
    ("rank_at_zero", 1, 2, "every column of J_t points along ĵ"),
    ("max_abs_u", 25.0, 15.0, "max(u), the largest signed entry"),
    ("final_error_damped", 0.0908, 4e-4, "the plain pseudo-inverse's"),
])
def test_exercises_take_right_answers_and_name_the_slip(name, right, wrong, words):
    assert check.check_exercise(name, right, show_report=False)
    assert check.check_exercise(name, np.float64(right) * 1.004, show_report=False)      # within 0.5 %
    assert not check.check_exercise(name, right * 1.01, show_report=False)
    assert not check.check_exercise(name, wrong, show_report=False)
    exercise = check.EXERCISES[name]
    assert any(words in message for _, message in exercise.mistakes())
    assert exercise.right() == pytest.approx(right, rel=5e-3)


def test_exercises_unanswered_and_typed_text():
    from dqlesson.homework.checkpoints import checkpoint_report

    report = checkpoint_report("rank_B", "the rank of B", None, lambda v: (True, ""))
    assert report.rows[0][1] == NOT_TESTED and "not answered yet" in report.rows[0][2]
    assert not check.check_exercise("rank_B", "two", show_report=False)
    assert not check.check_exercise("rank_B", [2, 2], show_report=False)
    with pytest.raises(ValueError, match="exercise 'rank'"):
        check.check_exercise("rank", 2)


def test_lesson_notebook_has_each_exercise_before_what_reveals_it():
    cells = [c.source for c in nbformat.read(NOTEBOOKS / "05a_singularities.ipynb", 4).cells]
    code = "\n".join(cells)
    for name, reveal in (("rank_B", 'print("rank B ='), ("rank_at_zero", 'print("rank J_t(0) ='),
                         ("max_abs_u", "for posture in part3.ONE_STEP_POSTURES"),
                         ("final_error_damped", "controller.set_damping(1.0)")):
        assert code.index(f'check_exercise("{name}"') < code.index(reveal), name


# ---------------------------------------------------------------------- the homework notebook, worked and graded
def worked(solution_sources):
    """The exercise notebook with its two skeleton cells replaced by the solution's."""
    exercise = nbformat.read(NOTEBOOKS / "05b_homework.ipynb", 4)
    for cell in exercise.cells:
        for name in ("def damping_comparison", "def plot_damping_comparison"):
            if cell.cell_type == "code" and cell.source.startswith(name):
                cell.source = next(s for s in solution_sources if s.startswith(name))
    return exercise


def run_and_record(nb, tmp_path):
    nb.cells.append(nbformat.v4.new_code_cell(
        "import json as _json\nfrom dqlesson.homework.part3 import HOMEWORK as _H\n"
        "print('RECORD' + _json.dumps(_H.answer_function()(dict(globals()), _H.questions(0))))"))
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.output_type == "stream")
    return json.loads(text.split("RECORD", 1)[1])


def test_the_exercise_worked_from_the_solution_earns_every_point(tmp_path):
    solution = nbformat.read(NOTEBOOKS / "solutions" / "05b_homework_solution.ipynb", 4)
    sources = [c.source for c in solution.cells if c.cell_type == "code"]
    verdict = check.judge(run_and_record(worked(sources), tmp_path), 0)
    assert verdict.points == check.PARTS and verdict.missing == [], [str(r) for r in verdict.reports]


def test_the_unworked_exercise_earns_nothing_and_says_why(tmp_path):
    nb = nbformat.read(NOTEBOOKS / "05b_homework.ipynb", 4)
    verdict = check.judge(run_and_record(nb, tmp_path), 0)
    assert sum(verdict.points.values()) == 0 and verdict.missing == []
    assert verdict.reports[0].status("error norms") == FAILED
    assert "raised NotImplementedError" in verdict.reports[2].message("figure")


def test_the_exercise_keeps_the_names_the_check_reads():
    code = "\n".join(c.source for c in nbformat.read(NOTEBOOKS / "05b_homework.ipynb", 4).cells if c.cell_type == "code")
    for names in check.NAMES.values():
        assert all(name in code for name in names.values())
    assert f"def {check.PLOT_NAME}(" in code and math.isclose(check.HOMEWORK.parts["figure"], 2.0)


def test_the_lessons_exercises_answered_in_the_notebook_pass(tmp_path):
    answers = {
        "rank_B = None": "rank_B = np.linalg.matrix_rank(B)",
        "rank_at_zero = None": "rank_at_zero = 1",
        "max_abs_u = None": "max_abs_u = np.abs(controller.compute_setpoint_control_signal(q_half_pi, vec4(td))).max()",
        "final_error_damped = None": ("controller.set_damping(1.0)\n"
                                      "final_error_damped = run_controller(controller, np.zeros(n))[2][-1]\n"
                                      "controller.set_damping(0.0)"),
    }
    nb = nbformat.read(NOTEBOOKS / "05a_singularities.ipynb", 4)
    answered = []
    for cell in nb.cells:
        for blank, answer in answers.items():
            if cell.cell_type == "code" and blank in cell.source:
                cell.source = cell.source.replace(blank, answer)
                answered.append(cell)
    assert len(answered) == 4
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    for cell in answered:
        text = "".join(o.get("data", {}).get("text/plain", "") for o in cell.outputs)
        assert "all checks passed" in text, text
