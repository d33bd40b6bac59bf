"""Homework checks: accept a right answer, reject each usual mistake naming the faulty method.

The numbers the messages quote are derived from the checks' own inputs
(``robot_class.LENGTHS``, ``robot_class.CONFIGURATIONS``) and from the lesson's homework task
(``lesson.HOMEWORK_*``), so that a change of those is one edit.
"""
import math
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dqlesson import DQ, E_, i_, k_, lesson, translation, vec3  # noqa: E402
from dqlesson import checks, homework  # noqa: E402
from dqlesson.control import closed_loop_position_control  # noqa: E402
from dqlesson.homework import (check_position_control, check_two_dof_planar_robot,  # noqa: E402
                               position_control_report, robot_class, sandbox, two_dof_planar_robot_report)
from dqlesson.robots import TwoDofPlanarRobot as Reference  # noqa: E402


def text(values):
    """Numbers as the reports write them (6 significant digits), joined by commas."""
    return ", ".join(f"{float(v):g}" for v in values)


#: The input the part-1 messages name first: the first length pair (l1 != l2), the first θ.
L1, L2 = robot_class.LENGTHS[0]
THETA = robot_class.CONFIGURATIONS[0]
WITH = f"with l1={L1:g}, l2={L2:g}"


# ---------------------------------------------------------------------- a student's right answer
def rot(theta):
    return math.cos(theta / 2) + k_ * math.sin(theta / 2)


def link(length):
    return 1 + 0.5 * E_ * i_ * length


class Student:
    """What a student writes: DQ products for fkm, a hand-derived Jacobian, a matplotlib plot."""

    def __init__(self, l1, l2):
        self.l1 = l1
        self.l2 = l2

    def pose(self, theta):
        return rot(theta[0]) * link(self.l1) * rot(theta[1]) * link(self.l2)

    def fkm(self, theta):
        return translation(self.pose(theta))

    def translation_jacobian(self, theta):
        a, b = theta
        s1, c1, s12, c12 = math.sin(a), math.cos(a), math.sin(a + b), math.cos(a + b)
        return np.array([[-self.l1 * s1 - self.l2 * s12, -self.l2 * s12],
                         [self.l1 * c1 + self.l2 * c12, self.l2 * c12],
                         [0.0, 0.0]])

    def plot(self, theta):
        elbow = vec3(translation(rot(theta[0]) * link(self.l1)))
        tip = vec3(Student.fkm(self, theta))
        plt.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "r-")
        plt.plot(0, 0, "o")
        plt.plot(tip[0], tip[1], "x")
        plt.show()


class ReturnsNumbers(Student):
    def fkm(self, theta):
        return list(vec3(super().fkm(theta)))


# ---------------------------------------------------------------------- the usual mistakes
class SwappedLengths(Student):
    def __init__(self, l1, l2):
        super().__init__(l2, l1)


class SwappedInFkm(Student):
    def fkm(self, theta):
        return translation(rot(theta[0]) * link(self.l2) * rot(theta[1]) * link(self.l1))


class AbsoluteTheta2(Student):
    def fkm(self, theta):
        a, b = theta
        return DQ([self.l1 * math.cos(a) + self.l2 * math.cos(b), self.l1 * math.sin(a) + self.l2 * math.sin(b), 0])


class AbsoluteTheta2Jacobian(Student):
    def translation_jacobian(self, theta):
        a, b = theta
        return np.array([[-self.l1 * math.sin(a), -self.l2 * math.sin(b)],
                         [self.l1 * math.cos(a), self.l2 * math.cos(b)], [0, 0]])


class SignSlip(Student):
    def translation_jacobian(self, theta):
        J = super().translation_jacobian(theta)
        J[1, 1] = -J[1, 1]
        return J


class SwappedColumns(Student):
    def translation_jacobian(self, theta):
        return super().translation_jacobian(theta)[:, ::-1]


class Degrees(Student):
    def fkm(self, theta):
        return super().fkm([math.radians(t) for t in theta])


class DegreesJacobian(Student):
    def translation_jacobian(self, theta):
        return super().translation_jacobian([math.radians(t) for t in theta])


class ReturnsPose(Student):
    def fkm(self, theta):
        return self.pose(theta)


class IgnoresL2(Student):
    def fkm(self, theta):
        return translation(rot(theta[0]) * link(self.l1))


class IgnoresL2Jacobian(Student):
    def translation_jacobian(self, theta):
        J = super().translation_jacobian(theta)
        a = theta[0]
        return np.array([[-self.l1 * math.sin(a), 0], [self.l1 * math.cos(a), 0], [0, 0]]) + 0 * J


class PlotRaises(Student):
    def plot(self, theta):
        raise ZeroDivisionError("division by zero")


class FullAngleRotation(Student):
    def pose(self, theta):
        full = lambda a: math.cos(a) + k_ * math.sin(a)  # noqa: E731 — forgets the half angle
        return full(theta[0]) * link(self.l1) * full(theta[1]) * link(self.l2)


class Skeleton:
    """The exercise notebook's unfilled skeleton."""

    def __init__(self, l1, l2):
        pass

    def fkm(self, theta):
        raise NotImplementedError("fkm is not written yet")

    def translation_jacobian(self, theta):
        raise NotImplementedError("translation_jacobian is not written yet")

    def plot(self, theta):
        raise NotImplementedError("plot is not written yet")


def rows(cls):
    report = two_dof_planar_robot_report(cls)
    return report, {part: (status, message) for part, status, message in report.rows}


def test_reference_answer_passes_every_part():
    for cls in (Student, ReturnsNumbers, Reference):
        report, r = rows(cls)
        assert report.passed, str(report)
        assert [p for p, _, _ in report.rows] == ["constructor", "fkm", "translation_jacobian", "plot"]
    assert plt.get_fignums() == []          # the check closes the figures the plot opened


# a mistake shows in the method that has it, and in those that build on it (plot draws the pose)
ALSO = {SwappedLengths: ["fkm", "translation_jacobian", "plot"], FullAngleRotation: ["plot"]}


@pytest.mark.parametrize("cls,part,words", [
    (SwappedLengths, "constructor", [f"stored l1={L2:g}, l2={L1:g}", "swapped"]),
    (SwappedInFkm, "fkm", [f"fkm([{text(THETA)}]) {WITH} gave", "expected", "l1 and l2 are swapped"]),
    (AbsoluteTheta2, "fkm", [f"fkm([{text(THETA)}])", "θ2 is used as an absolute angle"]),
    (AbsoluteTheta2Jacobian, "translation_jacobian", [f"translation_jacobian([{text(THETA)}])", "absolute angle"]),
    (SignSlip, "translation_jacobian", ["sign slip", "J[1, 1] (∂y/∂θ2)"]),
    (SwappedColumns, "translation_jacobian", ["columns are swapped"]),
    (Degrees, "fkm", ["degrees"]),
    (DegreesJacobian, "translation_jacobian", ["degrees"]),
    (ReturnsPose, "fkm", ["returned the pose", "not the translation"]),
    (IgnoresL2, "fkm", ["l2 is ignored"]),
    (IgnoresL2Jacobian, "translation_jacobian", ["l2 is ignored"]),
    (PlotRaises, "plot", [f"plot([{text(THETA)}]) {WITH} raised ZeroDivisionError: division by zero"]),
    (FullAngleRotation, "fkm", ["2θ", "cos(θ/2)"]),
])
def test_each_usual_mistake_is_named_in_its_method(cls, part, words):
    report, r = rows(cls)
    assert not report.passed
    status, message = r[part]
    assert status == "failed", str(report)
    for word in words:
        assert word in message, message
    # the other methods of a class with one mistake are judged on their own
    failed = [p for p, (s, _) in r.items() if s == "failed"]
    assert failed == [part] + ALSO.get(cls, []), str(report)


def test_fkm_message_shows_what_came_back_and_what_was_expected():
    _, r = rows(SwappedInFkm)
    expected = Reference(L1, L2).fkm(list(THETA))
    got = translation(rot(THETA[0]) * link(L2) * rot(THETA[1]) * link(L1))
    message = r["fkm"][1]
    assert f"gave {DQ(list(vec3(got)))!r}" in message and f"expected {expected!r}" in message
    _, r = rows(type("Numbers", (ReturnsNumbers, SwappedInFkm), {}))
    assert "gave (" in r["fkm"][1]


def test_unfilled_skeleton_says_what_is_missing():
    report, r = rows(Skeleton)
    assert not report.passed
    assert r["constructor"][0] == "failed" and f"keeps no attribute equal to l1 = {L1:g}" in r["constructor"][1]
    for part in ("fkm", "translation_jacobian", "plot"):
        assert r[part][0] == "failed"
        assert f"raised NotImplementedError: {part} is not written yet" in r[part][1]


def test_broken_constructor_leaves_the_methods_untested():
    class NoArgs(Student):
        def __init__(self):
            pass

    report, r = rows(NoArgs)
    assert r["constructor"][0] == "failed" and f"NoArgs({L1:g}, {L2:g}) raised TypeError" in r["constructor"][1]
    assert all(r[p][0] == "not tested" for p in ("fkm", "translation_jacobian", "plot"))


TWO_NUMBERS = [1.0, 2.0]            # an xy pair where xyz is asked
NOT_PURE = DQ([1, 2, 3, 4])          # a quaternion with a real part: no translation, no unit pose


@pytest.mark.parametrize("result,words", [
    (None, "returned None"), ("abc", "expected a pure quaternion (DQ) or 3 numbers"),
    (TWO_NUMBERS, f"returned {len(TWO_NUMBERS)} number(s)"), (NOT_PURE, "which is no translation"),
])
def test_wrong_types_from_fkm_are_described(result, words):
    cls = type("Odd", (Student,), {"fkm": lambda self, theta: result})
    _, r = rows(cls)
    assert r["fkm"][0] == "failed" and words in r["fkm"][1], r["fkm"][1]


JACOBIAN_SHAPE = (3, 2)              # rows x, y, z; one column per joint


@pytest.mark.parametrize("shape,words", [
    (JACOBIAN_SHAPE[::-1], "transposed"), ((2, JACOBIAN_SHAPE[1]), "keep the z row"),
    (JACOBIAN_SHAPE[:1], f"shape {JACOBIAN_SHAPE[:1]}"),
])
def test_wrong_jacobian_shapes_are_described(shape, words):
    cls = type("Odd", (Student,), {"translation_jacobian": lambda self, theta: np.ones(shape)})
    _, r = rows(cls)
    assert r["translation_jacobian"][0] == "failed" and words in r["translation_jacobian"][1]


def test_missing_plot_point_and_endless_loop_are_reported(monkeypatch):
    class NoElbow(Student):
        def plot(self, theta):
            tip = vec3(self.fkm(theta))
            plt.plot([0, tip[0]], [0, tip[1]])

    _, r = rows(NoElbow)
    assert r["plot"][0] == "failed" and "drew no point at the elbow" in r["plot"][1]

    class Endless(Student):
        def fkm(self, theta):
            while True:
                pass

    short = sandbox.CALL_TIME_LIMIT / 10
    monkeypatch.setattr(sandbox, "CALL_TIME_LIMIT", short)
    _, r = rows(Endless)
    assert r["fkm"][0] == "failed" and f"did not return within {short:g} s" in r["fkm"][1]
    assert r["translation_jacobian"][0] == "passed"


def test_check_function_shows_the_report_and_returns_bool(capsys):
    assert check_two_dof_planar_robot(Student) is True
    assert check_two_dof_planar_robot(SignSlip) is False
    out = capsys.readouterr().out          # outside IPython the report is printed as text
    assert "Checking Student: all checks passed" in out and "translation_jacobian  FAILED" in out
    html = two_dof_planar_robot_report(SignSlip)._repr_html_()
    assert "<table>" in html and "✘ failed" in html and "sign slip" in html


# ---------------------------------------------------------------------- the controller check
#: The homework's task, as the lesson states it.
TD, THETA0, (HL1, HL2) = lesson.HOMEWORK_TD, lesson.HOMEWORK_THETA0, lesson.HOMEWORK_LENGTHS
REACH = HL1 + HL2
#: Steps of the student's loop (η τ = 0.2 per step): settled, settled for a wrong target or a
#: wrong start, and a few (enough to tell a start, far from settling).
SETTLED, LONG, FEW = 200, 300, 10
#: A gain too small to settle in SLOW_STEPS steps.
SLOW_ETA, SLOW_STEPS = 5.0, 50
#: Targets [m]: short of t_d on the same line; beyond the reach (the stretched arm's nearest
#: point); inside the inner circle of an arm with l1 != l2 (given as xy).
SHORT_TD = (TD[0], 0.75 * TD[1], TD[2])
BEYOND_TD = (TD[0], 1.25 * TD[1], TD[2])
INNER_TD, INNER_LENGTHS = (0.1, 0.0), (1.0, 0.5)
#: Damping [m] that lets the loop settle at the stretched arm.
DAMPING = 0.3
#: A start other than the task's (θ2 short of π/2).
WRONG_THETA0 = (THETA0[0], 1.0)


def student_loop(td=TD, theta=THETA0, eta=lesson.ETA, tau=lesson.TAU, steps=SETTLED, l1=HL1, l2=HL2):
    """A student's control loop: fixed number of steps, history of theta."""
    robot = Student(l1, l2)
    theta = np.array(theta, dtype=float)
    history = [theta.copy()]
    for _ in range(steps):
        error = vec3(robot.fkm(theta)) - np.asarray(td, dtype=float)
        theta = theta - tau * eta * np.linalg.pinv(robot.translation_jacobian(theta)) @ error
        history.append(theta.copy())
    return np.array(history)


def control_rows(*args, **kwargs):
    report = position_control_report(*args, **kwargs)
    return report, {part: (status, message) for part, status, message in report.rows}


def homework_run(td=TD, **options):
    """dqlesson's closed loop on the homework's robot, from the homework's start."""
    return closed_loop_position_control(Reference(HL1, HL2), list(THETA0), td, **options)


def test_a_good_run_passes_as_trajectory_history_or_final_theta():
    run = homework_run(DQ(list(TD)))          # a pure quaternion, as the lesson writes 2ĵ
    for result in (run, student_loop(steps=SETTLED), [list(row) for row in student_loop(steps=SETTLED)]):
        report, r = control_rows(Student, result)
        assert report.passed, str(report)
        assert r["start"][0] == r["reached"][0] == r["target"][0] == "passed"
    report, r = control_rows(Student, student_loop(steps=SETTLED)[-1])
    assert report.passed and r["start"][0] == "note" and "not checked" in r["start"][1]
    assert check_position_control(Student(HL1, HL2), run) is True


def test_wrong_target_is_named():
    run = homework_run(list(SHORT_TD))
    report, r = control_rows(Student, run)
    assert not report.passed
    assert r["target"][0] == "failed" and f"aimed at td = ({text(SHORT_TD)})" in r["target"][1]
    assert f"t_d = ({text(TD)})" in r["target"][1]
    report, r = control_rows(Student, student_loop(td=SHORT_TD, steps=LONG))
    assert r["reached"][0] == "failed" and "stalled" in r["reached"][1] and "wrong point" in r["reached"][1]


def test_run_that_never_converged_is_named():
    report, r = control_rows(Student, student_loop(eta=SLOW_ETA, steps=SLOW_STEPS))
    assert not report.passed and r["reached"][0] == "failed" and "never converged" in r["reached"][1]
    run = homework_run(eta=SLOW_ETA, max_iterations=SLOW_STEPS)
    report, r = control_rows(Student, run)
    assert r["converged"][0] == "failed" and "converged=False" in r["converged"][1]
    report, r = control_rows(Student, student_loop(steps=0))
    assert r["reached"][0] == "failed" and "the loop made no steps" in r["reached"][1]


def test_wrong_start_is_named():
    report, r = control_rows(Student, student_loop(theta=WRONG_THETA0, steps=LONG))
    assert not report.passed and r["start"][0] == "failed"
    assert f"started at θ = [{text(WRONG_THETA0)}], expected θ(0) = [{text(THETA0)}]" in r["start"][1]
    # the same posture one turn further is the same start
    report, _ = control_rows(Student, student_loop(theta=(THETA0[0] + 2 * math.pi, THETA0[1]), steps=LONG))
    assert report.passed


def test_unreachable_target_is_said_and_the_nearest_point_accepted():
    run = homework_run(list(BEYOND_TD), damping=DAMPING)
    report, r = control_rows(Student, run, td=list(BEYOND_TD))
    rho = math.hypot(*BEYOND_TD)
    assert r["target"][0] == "note" and f"out of reach (|t_d| = {rho:g} m > l1 + l2 = {REACH:g} m)" in r["target"][1]
    assert f"nearest point ({text(np.array(BEYOND_TD) * REACH / rho)}), {rho - REACH:g} m away" in r["target"][1]
    assert report.passed, str(report)
    # the undamped pseudo-inverse chatters at the stretched arm: it never settles
    run = homework_run(list(BEYOND_TD))
    report, r = control_rows(Student, run, td=list(BEYOND_TD))
    assert not report.passed and r["converged"][0] == "failed"
    # inside the inner circle of an arm with l1 != l2
    l1, l2 = INNER_LENGTHS
    loop = student_loop(td=(*INNER_TD, 0.0), l1=l1, l2=l2, steps=FEW)
    report, r = control_rows(Student, loop, td=INNER_TD, l1=l1, l2=l2)
    assert f"|t_d| = {math.hypot(*INNER_TD):g} m < |l1 - l2| = {abs(l1 - l2):g} m" in r["target"][1]


def test_diverged_runs_and_bad_histories_are_named():
    diverges_at = FEW
    history = student_loop(steps=2 * FEW)
    history[diverges_at:] = np.nan
    report, r = control_rows(Student, history)
    assert r["finite"][0] == "failed" and f"not finite from step {diverges_at}" in r["finite"][1]
    history = student_loop(steps=SETTLED // 2)
    history[-1] = [0, 0]                  # stretched along x: ends farther away than it began
    _, r = control_rows(Student, history)
    assert r["finite"][0] == "failed" and "diverged" in r["finite"][1]
    transposed, three_joints = np.zeros((2, 7)), np.zeros((4, 3))
    for bad, words in [(transposed, "transposed"), ("x", "expected a Trajectory"), (three_joints, "(N, 2)")]:
        report, r = control_rows(Student, bad)
        assert not report.passed and words in r["run"][1]
    report, r = control_rows(object(), student_loop(steps=FEW))
    assert "cannot tell the link lengths" in r["run"][1]


def test_lengths_come_from_the_robot_not_its_code():
    class Lies(Student):
        def fkm(self, theta):
            return DQ(list(TD))          # always claims to be at the target

    report, r = control_rows(Lies(HL1, HL2), student_loop(steps=0))
    assert not report.passed and r["reached"][0] == "failed"


# ---------------------------------------------------------------------- the package
def test_old_module_name_gives_the_same_checks():
    for name in homework.__all__:
        assert getattr(checks, name) is getattr(homework, name)


def test_importing_the_checks_loads_no_matplotlib():
    code = "import sys, dqlesson.checks; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
