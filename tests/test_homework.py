"""Homework checks: accept a right answer, reject each usual mistake naming the faulty method."""
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dqlesson import DQ, E_, i_, j_, k_, translation, vec3  # noqa: E402
from dqlesson import checks  # noqa: E402
from dqlesson.checks import (check_position_control, check_two_dof_planar_robot,  # noqa: E402
                             position_control_report, two_dof_planar_robot_report)
from dqlesson.control import closed_loop_position_control  # noqa: E402
from dqlesson.robots import TwoDofPlanarRobot as Reference  # noqa: E402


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
    (SwappedLengths, "constructor", ["stored l1=0.5, l2=1", "swapped"]),
    (SwappedInFkm, "fkm", ["fkm([0.3, -1.2]) with l1=1, l2=0.5 gave", "expected", "l1 and l2 are swapped"]),
    (AbsoluteTheta2, "fkm", ["fkm([0.3, -1.2])", "θ2 is used as an absolute angle"]),
    (AbsoluteTheta2Jacobian, "translation_jacobian", ["translation_jacobian([0.3, -1.2])", "absolute angle"]),
    (SignSlip, "translation_jacobian", ["sign slip", "J[1, 1] (∂y/∂θ2)"]),
    (SwappedColumns, "translation_jacobian", ["columns are swapped"]),
    (Degrees, "fkm", ["degrees"]),
    (DegreesJacobian, "translation_jacobian", ["degrees"]),
    (ReturnsPose, "fkm", ["returned the pose", "not the translation"]),
    (IgnoresL2, "fkm", ["l2 is ignored"]),
    (IgnoresL2Jacobian, "translation_jacobian", ["l2 is ignored"]),
    (PlotRaises, "plot", ["plot([0.3, -1.2]) with l1=1, l2=0.5 raised ZeroDivisionError: division by zero"]),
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
    expected = Reference(1, 0.5).fkm([0.3, -1.2])
    got = translation(rot(0.3) * link(0.5) * rot(-1.2) * link(1))
    message = r["fkm"][1]
    assert f"gave {DQ(list(vec3(got)))!r}" in message and f"expected {expected!r}" in message
    _, r = rows(type("Numbers", (ReturnsNumbers, SwappedInFkm), {}))
    assert "gave (" in r["fkm"][1]


def test_unfilled_skeleton_says_what_is_missing():
    report, r = rows(Skeleton)
    assert not report.passed
    assert r["constructor"][0] == "failed" and "keeps no attribute equal to l1 = 1" in r["constructor"][1]
    for part in ("fkm", "translation_jacobian", "plot"):
        assert r[part][0] == "failed"
        assert f"raised NotImplementedError: {part} is not written yet" in r[part][1]


def test_broken_constructor_leaves_the_methods_untested():
    class NoArgs(Student):
        def __init__(self):
            pass

    report, r = rows(NoArgs)
    assert r["constructor"][0] == "failed" and "NoArgs(1, 0.5) raised TypeError" in r["constructor"][1]
    assert all(r[p][0] == "not tested" for p in ("fkm", "translation_jacobian", "plot"))


@pytest.mark.parametrize("result,words", [
    (None, "returned None"), ("abc", "expected a pure quaternion (DQ) or 3 numbers"),
    ([1.0, 2.0], "returned 2 number(s)"), (DQ([1, 2, 3, 4]), "which is no translation"),
])
def test_wrong_types_from_fkm_are_described(result, words):
    cls = type("Odd", (Student,), {"fkm": lambda self, theta: result})
    _, r = rows(cls)
    assert r["fkm"][0] == "failed" and words in r["fkm"][1], r["fkm"][1]


@pytest.mark.parametrize("shape,words", [((2, 3), "transposed"), ((2, 2), "keep the z row"), ((3,), "shape (3,)")])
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

    monkeypatch.setattr(checks, "CALL_TIME_LIMIT", 0.2)
    _, r = rows(Endless)
    assert r["fkm"][0] == "failed" and "did not return within 0.2 s" in r["fkm"][1]
    assert r["translation_jacobian"][0] == "passed"


def test_check_function_shows_the_report_and_returns_bool(capsys):
    assert check_two_dof_planar_robot(Student) is True
    assert check_two_dof_planar_robot(SignSlip) is False
    out = capsys.readouterr().out          # outside IPython the report is printed as text
    assert "Checking Student: all checks passed" in out and "translation_jacobian  FAILED" in out
    html = two_dof_planar_robot_report(SignSlip)._repr_html_()
    assert "<table>" in html and "✘ failed" in html and "sign slip" in html


# ---------------------------------------------------------------------- the controller check
def student_loop(td=(0, 2, 0), theta=(0.0, math.pi / 2), eta=200.0, tau=0.001, steps=2000, l1=1.0, l2=1.0):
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


def test_a_good_run_passes_as_trajectory_history_or_final_theta():
    run = closed_loop_position_control(Reference(1, 1), [0, math.pi / 2], 2 * j_)
    for result in (run, student_loop(steps=200), [list(row) for row in student_loop(steps=200)]):
        report, r = control_rows(Student, result)
        assert report.passed, str(report)
        assert r["start"][0] == r["reached"][0] == r["target"][0] == "passed"
    report, r = control_rows(Student, student_loop(steps=200)[-1])
    assert report.passed and r["start"][0] == "note" and "not checked" in r["start"][1]
    assert check_position_control(Student(1, 1), run) is True


def test_wrong_target_is_named():
    run = closed_loop_position_control(Reference(1, 1), [0, math.pi / 2], [0, 1.5, 0])
    report, r = control_rows(Student, run)
    assert not report.passed
    assert r["target"][0] == "failed" and "aimed at td = (0, 1.5, 0)" in r["target"][1]
    assert "t_d = (0, 2, 0)" in r["target"][1]
    report, r = control_rows(Student, student_loop(td=(0, 1.5, 0), steps=300))
    assert r["reached"][0] == "failed" and "stalled" in r["reached"][1] and "wrong point" in r["reached"][1]


def test_run_that_never_converged_is_named():
    report, r = control_rows(Student, student_loop(eta=5, steps=50))
    assert not report.passed and r["reached"][0] == "failed" and "never converged" in r["reached"][1]
    run = closed_loop_position_control(Reference(1, 1), [0, math.pi / 2], 2 * j_, eta=5, max_iterations=50)
    report, r = control_rows(Student, run)
    assert r["converged"][0] == "failed" and "converged=False" in r["converged"][1]
    report, r = control_rows(Student, student_loop(steps=0))
    assert r["reached"][0] == "failed" and "the loop made no steps" in r["reached"][1]


def test_wrong_start_is_named():
    report, r = control_rows(Student, student_loop(theta=(0.0, 1.0), steps=300))
    assert not report.passed and r["start"][0] == "failed"
    assert "started at θ = [0, 1], expected θ(0) = [0, 1.5708]" in r["start"][1]
    # the same posture one turn further is the same start
    report, _ = control_rows(Student, student_loop(theta=(2 * math.pi, math.pi / 2), steps=300))
    assert report.passed


def test_unreachable_target_is_said_and_the_nearest_point_accepted():
    run = closed_loop_position_control(Reference(1, 1), [0, math.pi / 2], [0, 2.5, 0], damping=0.3)
    report, r = control_rows(Student, run, td=[0, 2.5, 0])
    assert r["target"][0] == "note" and "out of reach (|t_d| = 2.5 m > l1 + l2 = 2 m)" in r["target"][1]
    assert "nearest point (0, 2, 0), 0.5 m away" in r["target"][1]
    assert report.passed, str(report)
    # the undamped pseudo-inverse chatters at the stretched arm: it never settles
    run = closed_loop_position_control(Reference(1, 1), [0, math.pi / 2], [0, 2.5, 0])
    report, r = control_rows(Student, run, td=[0, 2.5, 0])
    assert not report.passed and r["converged"][0] == "failed"
    # inside the inner circle of an arm with l1 != l2
    report, r = control_rows(Student, student_loop(td=(0.1, 0, 0), l2=0.5, steps=10), td=(0.1, 0), l1=1, l2=0.5)
    assert "|t_d| = 0.1 m < |l1 - l2| = 0.5 m" in r["target"][1]


def test_diverged_runs_and_bad_histories_are_named():
    history = student_loop(steps=20)
    history[10:] = np.nan
    report, r = control_rows(Student, history)
    assert r["finite"][0] == "failed" and "not finite from step 10" in r["finite"][1]
    history = student_loop(steps=100)
    history[-1] = [0, 0]                  # ends farther away than it began
    _, r = control_rows(Student, history)
    assert r["finite"][0] == "failed" and "diverged" in r["finite"][1]
    for bad, words in [(np.zeros((2, 7)), "transposed"), ("x", "expected a Trajectory"), (np.zeros((4, 3)), "(N, 2)")]:
        report, r = control_rows(Student, bad)
        assert not report.passed and words in r["run"][1]
    report, r = control_rows(object(), student_loop(steps=10))
    assert "cannot tell the link lengths" in r["run"][1]


def test_lengths_come_from_the_robot_not_its_code():
    class Lies(Student):
        def fkm(self, theta):
            return DQ([0, 2, 0])          # always claims to be at the target

    report, r = control_rows(Lies(1, 1), student_loop(steps=0))
    assert not report.passed and r["reached"][0] == "failed"
