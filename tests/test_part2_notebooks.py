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


STUDENT_CLASS = '''
class NDofPlanarRobotDH:
    def kinematics(self, n):                       # an instance method, a table of joint rows transposed
        joints = [[0, 0, 1, 0, 0] for _ in range(n)]
        return DQ_SerialManipulatorDH(np.array(joints, dtype=float).T)
'''
STUDENT_LOOP = '''
def run_controller(robot, objective, target):
    reference = vec8(target) if objective == ControlObjective.Pose else vec4(target)
    controller = DQ_PseudoinverseController(robot)
    controller.set_control_objective(objective)
    controller.set_gain(eta)
    controller.set_damping(0.0)
    q = q_init.copy()
    stored_q, stored_error = [], []
    for time in np.arange(0.0, T + tau / 2, tau):
        u = controller.compute_setpoint_control_signal(q, reference)
        stored_q.append(q)
        stored_error.append(np.linalg.norm(controller.get_last_error_signal()))
        q = q + tau * u
    return np.array(stored_q), np.array(stored_error)
'''

STUDENT_REFERENCES = '''
t_d = target_position[0] * i_ + target_position[1] * j_
r_d = math.cos(target_turn / 2) + k_ * math.sin(target_turn / 2)
x_d = r_d + 0.5 * E_ * t_d * r_d
'''


def test_the_given_values_are_plain_assignments_in_a_cell_tagged_given():
    given = [c for c in cells("04b_homework.ipynb") if "given" in c.get("metadata", {}).get("tags", [])]
    assert len(given) == 1
    source = "".join(given[0]["source"])
    for name in ("q_init", "target_position", "target_turn", "eta", "tau", "T"):
        assert re.search(rf"^{name} = ", source, re.M), name
    assert "r_d" not in source and "x_d" not in source          # the student writes the references


def test_a_student_works_the_homework_in_the_exercise_notebook(tmp_path):
    """The exercise's skeleton cells replaced as a student fills them in (the robot used as an
    instance: the notebook's `kinematics(n)` call then goes through NDofPlanarRobotDH())."""
    from nbclient import NotebookClient
    import nbformat

    nb = nbformat.read(NOTEBOOKS / "04b_homework.ipynb", as_version=4)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        if cell.source.startswith("class NDofPlanarRobotDH"):
            cell.source = STUDENT_CLASS.strip()
        elif cell.source.startswith("def run_controller"):
            cell.source = STUDENT_LOOP.strip() + "\n\n" + cell.source.split("\n\n\n", 1)[1]
        elif "robot = NDofPlanarRobotDH.kinematics(n)" in cell.source:
            for line in STUDENT_REFERENCES.strip().splitlines():
                cell.source = cell.source.replace(line.split(" = ")[0] + " = None", line)
            cell.source = cell.source.replace("NDofPlanarRobotDH.kinematics(n)", "NDofPlanarRobotDH().kinematics(n)")
    NotebookClient(nb, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    shown = "\n".join(text_of(c) for c in nb.cells if c.cell_type == "code")
    assert shown.count("all checks passed") == 4, shown
    assert "some checks failed" not in shown


@pytest.mark.parametrize("name", ["04a_dh_pose_control.ipynb", "05a_singularities.ipynb"])
def test_the_app_leaves_out_what_an_app_user_cannot_use(name):
    """Voilà drops the cells tagged voila-hide (tools/voila/voila.py): every exercise, its check cell and
    the Run-All how-to are tagged; the cells that only print or draw are not."""
    for cell in cells(name):
        source = "".join(cell["source"])
        asks = "**Exercise" in source or "= None" in source or "Run All Cells" in source
        tagged = "voila-hide" in cell.get("metadata", {}).get("tags", [])
        assert tagged or not asks, f"{name}: shown in the app but asks for typing: {source[:80]!r}"
        if tagged and cell["cell_type"] == "code":
            assert "= None" in source, f"{name}: a hidden code cell that is no exercise: {source[:80]!r}"
