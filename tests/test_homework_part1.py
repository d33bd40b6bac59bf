"""Part 1's homework on the judging kernel: one verdict in the notebook and in the grader.

Every test student of the class (``tests/students.py``: right styles and usual mistakes) and of
the controller (``tests/test_homework_controller.py``: loops written in right styles and with the
usual mistakes) is judged twice — the notebook's way (``check_*``: the answer function, its
output sent through JSON, the judge) and the grader's way (``HOMEWORK.check`` / ``judge`` on the
answer as it comes) — and must get the same reports and the same points. Then the cases the issue
names: dqlesson's own run refused by origin (object and memory, never by value), every row one
array named as such, float32 histories, a plot saved and closed unseen, a slow right class under
a loaded CPU, the variations' re-runs, the withheld modules.
"""
import json
import math
import sys
import time

import numpy as np
import pytest

from dqlesson.lessons import part1 as lesson
from dqlesson.homework import check_position_control, fault, part1, position_control_report, two_dof_planar_robot_report

from . import test_homework_controller as loops
from .students import MISTAKES as CLASS_MISTAKES, RIGHT as CLASS_RIGHT, Student
from .submissions import as_the_grader_reads

HISTORY = loops.lesson_loop()


def points_of(robot_report, controller_report):
    """The points the notebook's two reports give, by the homework's rule."""
    points = dict.fromkeys(part1.PARTS, 0)
    for part in part1.ROBOT_PARTS:
        points[part] = part1.PARTS[part] if robot_report.status(part) == "passed" else 0
    points["controller"] = part1.PARTS["controller"] if controller_report.passed else 0
    return points


def both_ways(namespace, asked):
    """``(verdict in the notebook's way, verdict in the grader's way)`` on the same questions."""
    notebook = part1.judge({"main": json.loads(json.dumps(part1.answer(namespace, asked))), "variations": []}, asked)
    grader = part1.judge({"main": as_the_grader_reads(part1.answer(namespace, asked)), "variations": []}, asked)
    return notebook, grader


def rows(verdict):
    return [r.rows for r in verdict.reports]


@pytest.mark.parametrize("cls", CLASS_RIGHT + [m[0] for m in CLASS_MISTAKES], ids=lambda c: c.__name__)
def test_every_class_student_gets_one_verdict_in_the_notebook_and_the_grader(cls):
    namespace = {"TwoDofPlanarRobot": cls, "theta_history": HISTORY}
    robot, controller = two_dof_planar_robot_report(cls), position_control_report(cls, HISTORY)
    verdict = part1.HOMEWORK.check(namespace, None)
    assert [robot.rows, controller.rows] == rows(verdict)
    assert verdict.points == points_of(robot, controller)


@pytest.mark.parametrize("cls", CLASS_RIGHT[:3] + [m[0] for m in CLASS_MISTAKES[:3]], ids=lambda c: c.__name__)
def test_the_answer_sent_through_json_is_judged_as_the_answer_itself(cls):
    notebook, grader = both_ways({"TwoDofPlanarRobot": cls, "theta_history": HISTORY}, part1.questions(7))
    assert rows(notebook) == rows(grader) and notebook.points == grader.points


def _controller_students():
    for name, (make, options) in loops.RIGHT.items():
        yield name, make, options
    for name, make, options, _, _ in loops.MISTAKES:
        yield name, make, options


@pytest.mark.parametrize("name,make,options", list(_controller_students()), ids=lambda v: v if isinstance(v, str) else "")
def test_every_controller_student_gets_one_verdict_in_the_notebook_and_the_grader(name, make, options):
    options = dict(options)
    robot = options.pop("robot", loops.Robot)
    result = make()
    report = position_control_report(robot, result, **options)
    if not options:                                  # the homework's own task: HOMEWORK.check asks the same
        namespace = {"theta_history": result} | ({} if robot is None else {"TwoDofPlanarRobot": robot})
        verdict = part1.HOMEWORK.check(namespace, None)
        assert verdict.reports[-1].rows == report.rows
        assert verdict.points["controller"] == (part1.PARTS["controller"] if report.passed else 0)


def test_there_are_at_least_20_right_styles_and_40_mistakes_of_each_part():
    assert len(CLASS_RIGHT) >= 20 and len(CLASS_MISTAKES) >= 40
    assert len(loops.RIGHT) >= 20 and len(loops.MISTAKES) >= 40


# ---------------------------------------------------------------------- by origin, never by value
def test_dqlesson_s_own_run_is_refused_by_its_object_and_its_memory():
    from dqlesson.control import closed_loop_position_control
    from dqlesson.planar import TwoDofPlanarRobot
    run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), list(lesson.HOMEWORK_THETA0), lesson.HOMEWORK_TD)
    for answer in (run, run.theta, run.theta[:, :], list(run.theta)):
        report = position_control_report(Student, answer)
        assert report.status("run") == "failed", str(report)
        assert "comes from dqlesson's own code" in report.message("run") and "your own loop" in report.message("run")
    verdict = part1.HOMEWORK.check({"TwoDofPlanarRobot": Student, "theta_history": run}, 0)
    assert verdict.review and verdict.points["controller"] == 0


def test_dqlesson_s_own_run_is_refused_whatever_the_notebook_does_to_the_collector():
    """``gc.freeze()`` hides every object made so far from the collector's searches (``gc.get_referrers``,
    ``gc.get_objects``): a check that looked for the run there let its arrays through. The runs are known
    from dqlesson's own registry, so frozen, re-read from their buffer or strided anew they are still refused."""
    import gc

    from dqlesson.control import closed_loop_position_control, closed_loop_position_control_batch
    from dqlesson.planar import TwoDofPlanarRobot
    from dqlesson.robotics import ControlObjective, planar_robot_dh, pseudoinverse_control_run
    robot = TwoDofPlanarRobot(1, 1)
    run = closed_loop_position_control(robot, list(lesson.HOMEWORK_THETA0), lesson.HOMEWORK_TD)
    batch = closed_loop_position_control_batch(robot, [list(lesson.HOMEWORK_THETA0)], lesson.HOMEWORK_TD)
    dh = pseudoinverse_control_run(planar_robot_dh([1, 1]), list(lesson.HOMEWORK_THETA0),
                                   np.r_[0, lesson.HOMEWORK_TD], ControlObjective.Translation, gain=1.0, horizon=0.5)
    gc.freeze()
    try:
        for answer in (run.theta, run.theta[:, :], list(run.theta), np.frombuffer(run.theta).reshape(-1, 2),
                       np.lib.stride_tricks.as_strided(run.theta), batch.theta[0], dh.q):
            report = position_control_report(Student, answer)
            assert report.status("run") == "failed", str(report)
            assert "comes from dqlesson's own code" in report.message("run"), str(report)
    finally:
        gc.unfreeze()
    assert position_control_report(Student, run.theta.copy()).status("run") != "failed"    # a copy: judged by its law


def test_the_same_numbers_typed_out_are_judged_by_their_law_not_refused():
    """A right answer equals the reference to rounding: the check never refuses by value."""
    from dqlesson.control import closed_loop_position_control
    from dqlesson.planar import TwoDofPlanarRobot
    run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), list(lesson.HOMEWORK_THETA0), lesson.HOMEWORK_TD)
    typed = np.array(np.vstack([run.theta, run.final_theta]).tolist())
    assert position_control_report(Student, typed).status("run") == "note"


def _subclass_of_dqlessons_robot():
    from dqlesson.planar import TwoDofPlanarRobot

    class Mine(TwoDofPlanarRobot):          # every method the student's, each handing the call to dqlesson's
        def __init__(self, l1, l2):
            super().__init__(l1, l2)

        def fkm(self, theta):
            return super().fkm(theta)

        def translation_jacobian(self, theta):
            return super().translation_jacobian(theta)

        def plot(self, theta):
            from dqlesson.drawing import plot_robot
            return plot_robot(self, theta)
    return Mine


@pytest.mark.parametrize("given", ["class", "instance"])
def test_a_subclass_of_dqlesson_s_robot_with_super_earns_nothing(given):
    """Its methods are the student's, but each may be dqlesson's through super(): by its type, nothing is theirs."""
    mine = _subclass_of_dqlessons_robot()
    verdict = part1.HOMEWORK.check({"TwoDofPlanarRobot": mine if given == "class" else mine(1, 1)}, 0)
    robot, = verdict.reports
    assert robot.status("constructor") == "failed"
    assert "Mine is a subclass of dqlesson's TwoDofPlanarRobot (from dqlesson.planar)" in robot.message("constructor")
    assert "write class Mine: with no base class" in robot.message("constructor")
    assert [robot.status(p) for p in ("fkm", "translation_jacobian", "plot")] == ["not tested"] * 3
    assert sum(verdict.points.values()) == 0


def test_a_run_with_a_subclass_of_dqlesson_s_robot_earns_no_controller_points():
    from dqlesson.control import closed_loop_position_control
    from dqlesson.planar import TwoDofPlanarRobot
    run = closed_loop_position_control(TwoDofPlanarRobot(1, 1), list(lesson.HOMEWORK_THETA0), lesson.HOMEWORK_TD)
    typed = np.array(np.vstack([run.theta, run.final_theta]).tolist())     # the numbers of a right run
    report = position_control_report(_subclass_of_dqlessons_robot(), typed)
    assert report.status("run") == "failed" and not report.passed
    assert "is a subclass of dqlesson's TwoDofPlanarRobot (from dqlesson.planar): run your loop with the class you " \
           "wrote in part 1" in report.message("run")
    assert position_control_report(Student, typed).passed                 # the same run with the student's own class


def test_a_right_loop_passes_with_a_function_that_builds_the_robot():
    """A function that builds the robot is a right style of the class check, so of the run's robot too: it means
    the homework's lengths, as a class does (it was "cannot tell the link lengths of function")."""
    from .students import make_robot
    history = loops.lesson_loop()
    assert two_dof_planar_robot_report(make_robot).passed
    report = position_control_report(make_robot, history)
    assert report.passed, str(report)
    assert "judged with dqlesson's TwoDofPlanarRobot(1, 1)" in report.message("run")


def test_a_forged_base_class_makes_the_record_malformed():
    """The record names the base; one outside dqlesson's reference modules is no answer of the kernel's."""
    data = {"class": {"type": True, "callable": True, "origin": "", "name": "R", "base": ["os", "system"]},
            "calls": {}, "missing": [], "history": None}
    with pytest.raises(ValueError, match="a base class outside dqlesson's reference modules"):
        part1.judge({"main": data, "variations": []}, part1.questions(0))


def test_the_answer_imports_nothing_of_the_withheld_modules():
    """In the grader's kernel the withheld modules are absent: answer() must not need them."""
    code = ("import sys, json\n"
            "class Block:\n"
            "    def find_spec(self, name, path=None, target=None):\n"
            f"        if any(name == w or name.startswith(w + '.') for w in {part1.WITHHELD!r}):\n"
            "            raise ImportError('withheld: ' + name)\n"
            "sys.meta_path.insert(0, Block())\n"
            "from dqlesson.homework import part1\n"
            "from dqlesson.checks import check_two_dof_planar_robot\n"
            "from dqlesson.homework.values import as_translation\n"
            "import math\n"
            "class Student:\n"
            "    def __init__(self, l1, l2):\n"
            "        self.l1, self.l2 = l1, l2\n"
            "    def fkm(self, q):\n"
            "        return [self.l1 * math.cos(q[0]) + self.l2 * math.cos(q[0] + q[1]), 0.0, 0.0]\n"
            "    translation_jacobian = fkm\n"
            "asked = json.loads(sys.argv[1])\n"
            "data = part1.answer({'TwoDofPlanarRobot': Student, 'theta_history': [[0, 1.5], [0.1, 1.4]]}, asked)\n"
            "print(json.dumps(sorted(m for m in sys.modules if m.startswith('dqlesson'))), len(data['calls']))\n")
    import subprocess
    out = subprocess.run([sys.executable, "-c", code, json.dumps(part1.questions(3))], capture_output=True, text=True,
                         check=True, cwd=str(__import__("pathlib").Path(__file__).parents[1]))
    loaded, calls = out.stdout.strip().rsplit(" ", 1)
    assert not [m for m in json.loads(loaded) if any(m == w or m.startswith(w + ".") for w in part1.WITHHELD)]
    assert int(calls) > 50


# ---------------------------------------------------------------------- causes named
def test_every_row_the_same_array_is_named_as_such():
    theta = np.array(lesson.HOMEWORK_THETA0, dtype=float)
    history = [theta]
    for _ in range(40):
        error = loops.ROBOT.fkm(theta) - np.array(lesson.HOMEWORK_TD)
        theta += -lesson.TAU * lesson.ETA * np.linalg.pinv(loops.ROBOT.translation_jacobian(theta)) @ error
        history.append(theta)
    report = position_control_report(loops.Robot, history)
    message = report.message("history")
    assert report.status("history") == "failed" and "one array" in message and "in place" in message
    assert "never changes" not in message and len(message) <= 200


def test_a_float32_history_is_judged_with_float32_s_rounding():
    theta = np.array(lesson.HOMEWORK_THETA0, dtype=np.float32)
    td = np.array(lesson.HOMEWORK_TD, dtype=np.float32)
    history, previous = [theta], None

    def fkm(q):
        a, b = q
        return np.array([np.cos(a) + np.cos(a + b), np.sin(a) + np.sin(a + b), 0], dtype=np.float32)

    def jac(q):
        a, b = q
        return np.array([[-np.sin(a) - np.sin(a + b), -np.sin(a + b)], [np.cos(a) + np.cos(a + b), np.cos(a + b)],
                         [0, 0]], dtype=np.float32)

    for _ in range(lesson.MAX_ITERATIONS):
        error = fkm(theta) - td
        theta = (theta - np.float32(lesson.TAU * lesson.ETA) * (np.linalg.pinv(jac(theta)) @ error)).astype(np.float32)
        history.append(theta)
        if previous is not None and np.linalg.norm(error - previous) / lesson.TAU <= lesson.THRESHOLD:
            break
        previous = error
    report = position_control_report(loops.Robot, history)
    assert report.passed, str(report)


def test_a_loop_right_for_the_student_s_wrong_robot_costs_once():
    """fkm twice as far: the class loses its fkm points, the loop (right for that robot) keeps its own."""
    history = loops.lesson_loop(robot=loops.TwiceAsFar(1, 1))
    report = position_control_report(loops.TwiceAsFar, history)
    assert report.status("robot") == "note"
    assert report.status("law") == "passed" and "your loop is right for your robot; the robot is wrong" in report.message("law")


def test_a_plot_saved_and_closed_unseen_is_no_shown_plot():
    import matplotlib.pyplot as plt
    from .students import xyz

    class SavedOnly(Student):
        def plot(self, theta):
            fig, ax = plt.subplots()
            e, t, r = self.elbow(theta), xyz(self.fkm(theta)), 1.2 * (self.l1 + self.l2)
            ax.plot([0, e[0], t[0]], [0, e[1], t[1]], "-o")
            ax.set_xlim(-r, r)
            ax.set_ylim(-r, r)
            fig.savefig(__import__("io").BytesIO(), format="png")
            plt.close(fig)

    report = two_dof_planar_robot_report(SavedOnly)
    assert report.status("plot") == "failed"
    assert "without showing it" in report.message("plot") and "plt.show()" in report.message("plot")


def test_a_slow_right_class_under_a_loaded_cpu_is_not_an_endless_loop(monkeypatch):
    """A right fkm that waits (the machine is busy) passes; only CPU time counts, and the text says so."""
    class Waits(Student):
        def fkm(self, theta):
            time.sleep(0.05)                        # wall time, not CPU time: a loaded machine
            return super().fkm(theta)

    monkeypatch.setattr(fault, "CALL_CPU_LIMIT", 0.5)
    report = two_dof_planar_robot_report(Waits)
    assert report.status("fkm") == "passed", str(report)

    class Spins(Student):
        def fkm(self, theta):
            while True:
                pass

    report = two_dof_planar_robot_report(Spins)
    assert "took more than 0.5 s of CPU" in report.message("fkm") and "endless" not in report.message("fkm")


# ---------------------------------------------------------------------- variations
def test_a_variation_s_run_must_follow_its_own_given_values():
    asked = part1.HOMEWORK.questions(5)
    variation, = part1.variations(5)
    given = variation["given"]
    own = loops.lesson_loop(td=given["td"], theta0=given["theta0"])
    main = part1.answer({"TwoDofPlanarRobot": loops.Robot, "theta_history": HISTORY}, asked)
    rerun = part1.answer({"TwoDofPlanarRobot": loops.Robot, "theta_history": own}, dict(asked, variation=variation))
    verdict = part1.judge({"main": main, "variations": [rerun]}, asked)
    assert verdict.points["controller"] == 2, "\n".join(map(str, verdict.reports))
    assert verdict.reports[-1].status("re-run") == "passed"
    pasted = part1.answer({"TwoDofPlanarRobot": loops.Robot, "theta_history": HISTORY}, dict(asked, variation=variation))
    verdict = part1.judge({"main": main, "variations": [pasted]}, asked)
    assert verdict.points["controller"] == 0
    assert "theta_history stayed the same" in verdict.reports[-1].message("re-run")


def test_variations_are_within_reach_and_json():
    for secret in range(5):
        variation, = part1.variations(secret)
        json.dumps(variation)
        assert 0.6 <= math.hypot(*variation["given"]["td"][:2]) <= 1.7


def test_none_is_not_answered_and_earns_nothing():
    verdict = part1.HOMEWORK.check({"TwoDofPlanarRobot": Student, "theta_history": None}, 0)
    assert verdict.points["controller"] == 0
    assert not check_position_control(Student, None)


def test_a_wrong_product_order_is_named_as_such_not_as_a_flipped_sign():
    """A loop run with an fkm of 2·P(x)*·D(x): the class names the order; the run is right for that robot."""
    from .students import WrongOrder
    from dqlesson import vec3

    class Loop(WrongOrder):
        def fkm(self, theta):
            return vec3(super().fkm(theta))

    history = loops.lesson_loop(robot=Loop(1.0, 1.0))
    report = position_control_report(Loop, history)
    assert "sign is flipped" not in str(report)
    assert report.status("robot") == "note"
    robot = two_dof_planar_robot_report(WrongOrder)
    assert "2·P(x)*·D(x)" in robot.message("fkm")
