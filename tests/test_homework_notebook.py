"""The exercise notebook, filled in as a student fills it — right, then with fkm broken and the
cells run again — in one clean kernel: the report each check cell shows is the one the student
should read.

What is not here because other tests run it: the exercise as handed out and the solution
notebook (nbval compares every output; tests/test_grade.py grades both), and the points a right
and a wrong notebook get (tests/test_grade.py, tests/test_nbgrader.py). What only this test
runs: the exercise's own cells with their TODOs filled in, and its check cells' display."""
import asyncio
import concurrent.futures
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

EXERCISE = Path(__file__).resolve().parents[1] / "notebooks" / "02_homework.ipynb"

RIGHT_CLASS = '''
class TwoDofPlanarRobot:
    """Two revolute joints about z; theta2 is measured from link 1."""

    def __init__(self, l1, l2):
        self.l1, self.l2 = l1, l2

    def fkm(self, theta):
        r = lambda a: math.cos(a / 2) + k_ * math.sin(a / 2)
        t = lambda l: 1 + 0.5 * E_ * i_ * l
        return translation(r(theta[0]) * t(self.l1) * r(theta[1]) * t(self.l2))

    def translation_jacobian(self, theta):
        a, b = theta
        return np.array([[-self.l1 * math.sin(a) - self.l2 * math.sin(a + b), -self.l2 * math.sin(a + b)],
                         [self.l1 * math.cos(a) + self.l2 * math.cos(a + b), self.l2 * math.cos(a + b)],
                         [0.0, 0.0]])

    def plot(self, theta):
        elbow = [self.l1 * math.cos(theta[0]), self.l1 * math.sin(theta[0])]
        tip = vec3(self.fkm(theta))
        plt.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "r-", lw=3)
        plt.plot(0, 0, "ko")
        plt.plot(tip[0], tip[1], "kx")
        reach = 1.2 * (self.l1 + self.l2)
        plt.axis([-reach, reach, -reach, reach])
'''

#: θ2 taken as the absolute angle of link 2 — in fkm (the Jacobian is right).
WRONG_CLASS = RIGHT_CLASS.replace(
    "return translation(r(theta[0]) * t(self.l1) * r(theta[1]) * t(self.l2))",
    "return translation(r(theta[0]) * t(self.l1) * r(theta[1] - theta[0]) * t(self.l2))")

LOOP_BODY = ('''
    error = robot.fkm(theta) - t_d
    theta_dot = -eta * np.linalg.pinv(robot.translation_jacobian(theta)) @ vec3(error)
''', '''
    if previous_error is not None and np.linalg.norm(vec3(error - previous_error)) / tau <= threshold:
        break
''')


def filled(class_source, then=None):
    """The exercise notebook with the student's class and the loop's TODOs written; with
    ``then`` (a class), followed by that class and the check, loop and check cells again."""
    nb = nbformat.read(EXERCISE, as_version=4)
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        if cell.source.startswith("class TwoDofPlanarRobot"):
            cell.source = class_source.strip()
        elif "theta_history = [theta]" in cell.source:
            lines = [line for line in cell.source.splitlines() if not line.lstrip().startswith(("break", "error = ...",
                                                                                                 "theta_dot = ..."))]
            source = "\n".join(lines)
            source = source.replace("    theta = theta + tau", LOOP_BODY[0].strip("\n") + "\n    theta = theta + tau")
            source = source.replace("    # TODO 3", LOOP_BODY[1].strip("\n") + "\n    # TODO 3")
            cell.source = source
    if then is not None:
        code = [cell for cell in nb.cells if cell.cell_type == "code"]
        start = next(i for i, cell in enumerate(code) if cell.source.startswith("class TwoDofPlanarRobot"))
        again = [nbformat.v4.new_code_cell(then.strip())]
        again += [nbformat.v4.new_code_cell(cell.source) for cell in code[start + 1:]]
        nb.cells += again
    return nb


def shown(nb):
    """The text each check cell of an executed notebook shows, in order, per check's name."""
    texts = {"check_two_dof_planar_robot": [], "check_position_control": []}
    for cell in nb.cells:
        for name, found in texts.items():
            if cell.cell_type == "code" and cell.source.startswith(name):
                assert not [o for o in cell.outputs if o.output_type == "error"], cell.outputs
                found.append("\n".join(o.data["text/plain"] for o in cell.outputs if "text/plain" in o.get("data", {})))
                assert any("text/html" in o.get("data", {}) for o in cell.outputs)      # the table a student sees
    return texts


@pytest.fixture(scope="module")
def students():
    """The right notebook, then the wrong class and the cells after it run again, in one clean kernel."""
    nb = filled(RIGHT_CLASS, then=WRONG_CLASS)
    client = NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(EXERCISE.parent)}})
    # in a thread of its own: a browser test earlier in the session may keep an event loop
    # running in this one, where asyncio.run refuses to start
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        pool.submit(asyncio.run, client.async_execute()).result()
    texts = shown(nb)
    assert [len(t) for t in texts.values()] == [2, 2]
    return {who: {name: t[i] for name, t in texts.items()} for i, who in enumerate(("right", "wrong"))}


@pytest.fixture
def right(students):
    return students["right"]


@pytest.fixture
def wrong(students):
    return students["wrong"]


def test_a_right_notebook_passes_both_checks(right):
    assert "Checking TwoDofPlanarRobot: all checks passed" in right["check_two_dof_planar_robot"]
    assert right["check_two_dof_planar_robot"].endswith("True")
    part2 = right["check_position_control"]
    assert "Checking the position-control run: all checks passed" in part2 and part2.endswith("True")
    assert "as soon as the stopping rule held" in part2


def test_a_wrong_fkm_is_named_and_the_run_it_drives_misses(wrong):
    part1 = wrong["check_two_dof_planar_robot"]
    assert "fkm                   FAILED      fkm([0.3, -1.2]) with l1=1, l2=0.5 gave" in part1
    assert "θ2 is used as an absolute angle" in part1
    assert "translation_jacobian  PASSED" in part1 and "plot                  NOT TESTED" in part1
    assert part1.endswith("False")
    part2 = wrong["check_position_control"]
    assert "robot    NOTE        your robot's fkm gives" in part2 and "fix part 1 first" in part2
    assert "reached  FAILED" in part2 and part2.endswith("False")
