"""Part 1 of the homework check, tried as a class of students would: many right styles, all
accepted; many usual mistakes, each rejected in the method that has it and, where one known
mistake explains it, named.

The numbers the messages quote are derived from the check's own inputs
(``robot_class.LENGTHS``, ``robot_class.CONFIGURATIONS``).
"""
import dataclasses
import functools
import math
from typing import NamedTuple

import matplotlib
import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy

from dqlesson import D, DQ, E_, P, conj, i_, j_, k_, translation, vec3
from dqlesson.homework import robot_class, sandbox, two_dof_planar_robot_report
from dqlesson.robots import PlanarRobot
from dqlesson.robots import TwoDofPlanarRobot as Reference

matplotlib.use("Agg")

#: The input the messages name first: the first length pair (l1 != l2), the first θ.
L1, L2 = robot_class.LENGTHS[0]
THETA = robot_class.CONFIGURATIONS[0]
WITH = f"with l1={L1:g}, l2={L2:g}"
THETA0 = "[0, 1.5708]"              # the homework's start (0, π/2), as a message writes it
AT = f"([{THETA[0]:g}, {THETA[1]:g}]) {WITH}"


# ---------------------------------------------------------------------- the textbook answer
def rot(theta):
    return math.cos(theta / 2) + k_ * math.sin(theta / 2)


def link(length):
    return 1 + 0.5 * E_ * i_ * length


def xyz(t):
    """A translation as 3 floats, whichever form a student's fkm returns."""
    return np.asarray(t.vec3() if hasattr(t, "vec3") else t, dtype=float).ravel()


class Student:
    """What the exercise asks: DQ products for fkm, a hand-derived Jacobian, plt.plot."""

    def __init__(self, l1, l2):
        self.l1 = l1
        self.l2 = l2

    def pose(self, theta):
        return rot(theta[0]) * link(self.l1) * rot(theta[1]) * link(self.l2)

    def elbow(self, theta):
        return vec3(translation(rot(theta[0]) * link(self.l1)))

    def fkm(self, theta):
        return translation(self.pose(theta))

    def translation_jacobian(self, theta):
        a, b = theta
        s1, c1, s12, c12 = math.sin(a), math.cos(a), math.sin(a + b), math.cos(a + b)
        return np.array([[-self.l1 * s1 - self.l2 * s12, -self.l2 * s12],
                         [self.l1 * c1 + self.l2 * c12, self.l2 * c12],
                         [0.0, 0.0]])

    def plot(self, theta):
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        reach = 1.2 * (self.l1 + self.l2)
        plt.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "r-")
        plt.plot(0, 0, "o")
        plt.plot(tip[0], tip[1], "x")
        plt.xlim(-reach, reach)
        plt.ylim(-reach, reach)
        plt.show()


# ---------------------------------------------------------------------- right, in other styles
class ReturnsNumbers(Student):
    def fkm(self, theta):
        return list(vec3(super().fkm(theta)))


class ClosedForm:
    """No dual quaternions: sines and cosines, a list of lists for J, an axes-based plot."""

    def __init__(self, l1, l2):
        self.l1, self.l2 = l1, l2

    def fkm(self, theta):
        t1, t2 = theta
        return np.array([self.l1 * np.cos(t1) + self.l2 * np.cos(t1 + t2),
                         self.l1 * np.sin(t1) + self.l2 * np.sin(t1 + t2), 0.0])

    def translation_jacobian(self, theta):
        t1, t2 = theta
        return [[-self.l1 * np.sin(t1) - self.l2 * np.sin(t1 + t2), -self.l2 * np.sin(t1 + t2)],
                [self.l1 * np.cos(t1) + self.l2 * np.cos(t1 + t2), self.l2 * np.cos(t1 + t2)],
                [0, 0]]

    def plot(self, theta, ax=None):
        ax = ax or plt.gca()
        elbow = [self.l1 * np.cos(theta[0]), self.l1 * np.sin(theta[0])]
        tip = self.fkm(theta)
        ax.plot([0, elbow[0]], [0, elbow[1]], "b-", lw=3)          # one line per link
        ax.plot([elbow[0], tip[0]], [elbow[1], tip[1]], "g-", lw=3)
        ax.scatter([0], [0], marker="o")
        ax.scatter([tip[0]], [tip[1]], marker="x")
        ax.set_aspect("equal")
        reach = 1.1 * (self.l1 + self.l2)
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        return ax


class ForwardDifferences(Student):
    """The Jacobian by forward differences of fkm (h = 1e-6: error about 5e-7 of the reach)."""

    def translation_jacobian(self, theta, h=1e-6):
        t0 = xyz(self.fkm(theta))
        columns = []
        for i in range(2):
            moved = np.array(theta, dtype=float)
            moved[i] += h
            columns.append((vec3(self.fkm(moved)) - t0) / h)
        return np.column_stack(columns)


class CentralDifferences(Student):
    def translation_jacobian(self, theta, h=1e-4):
        columns = []
        for i in range(2):
            step = np.zeros(2)
            step[i] = h
            columns.append((vec3(self.fkm(np.add(theta, step))) - vec3(self.fkm(np.subtract(theta, step)))) / (2 * h))
        return np.array(columns).T


class SympyOnFloats(Student):
    """sympy.cos/sympy.sin on floats: sympy Float coefficients, a sympy Matrix for J."""

    def pose(self, theta):
        r = lambda a: sympy.cos(a / 2) + k_ * sympy.sin(a / 2)  # noqa: E731
        return r(theta[0]) * link(self.l1) * r(theta[1]) * link(self.l2)

    def translation_jacobian(self, theta):
        return sympy.Matrix(super().translation_jacobian(theta))


@functools.lru_cache(maxsize=None)
def _lambdified():
    t1, t2, l1, l2 = sympy.symbols("theta1 theta2 l1 l2")
    r = lambda a: sympy.cos(a / 2) + k_ * sympy.sin(a / 2)  # noqa: E731
    t = vec3(translation(r(t1) * (1 + 0.5 * E_ * i_ * l1) * r(t2) * (1 + 0.5 * E_ * i_ * l2)))
    J = sympy.Matrix(t).jacobian([t1, t2])
    return sympy.lambdify((t1, t2, l1, l2), list(t)), sympy.lambdify((t1, t2, l1, l2), J)


class Lambdified(Student):
    """Derived once by sympy, evaluated by lambdify."""

    def fkm(self, theta):
        return _lambdified()[0](*theta, self.l1, self.l2)

    def translation_jacobian(self, theta):
        return _lambdified()[1](*theta, self.l1, self.l2)


class Properties(Student):
    def __init__(self, l1, l2):
        self._lengths = (l1, l2)

    l1 = property(lambda self: self._lengths[0])
    l2 = property(lambda self: self._lengths[1])


@dataclasses.dataclass(slots=True)
class Slotted:
    l1: float
    l2: float

    fkm, translation_jacobian, plot, pose, elbow = (Student.fkm, Student.translation_jacobian, Student.plot,
                                                     Student.pose, Student.elbow)


class Tupled(NamedTuple):
    l1: float
    l2: float

    fkm, translation_jacobian, plot, pose, elbow = (Student.fkm, Student.translation_jacobian, Student.plot,
                                                     Student.pose, Student.elbow)


class LengthsTuple(Student):
    """Keeps only ``self.lengths``."""

    def __init__(self, l1, l2):
        self.lengths = (l1, l2)

    l1 = property(lambda self: self.lengths[0])
    l2 = property(lambda self: self.lengths[1])


class OddNames(Student):
    """Keeps the lengths as self.a and self.b: nothing the check could read as l1, l2."""

    def __init__(self, l1, l2):
        self.a, self.b = l1, l2

    def pose(self, theta):
        return rot(theta[0]) * link(self.a) * rot(theta[1]) * link(self.b)

    def elbow(self, theta):
        return vec3(translation(rot(theta[0]) * link(self.a)))

    def translation_jacobian(self, theta):
        return ClosedForm(self.a, self.b).translation_jacobian(theta)

    def plot(self, theta):
        return ClosedForm(self.a, self.b).plot(theta)


class FigureWithoutPyplot(Student):
    """Builds a Figure without pyplot (nothing in pyplot's list of figures) and returns it."""

    def plot(self, theta):
        fig = matplotlib.figure.Figure(figsize=(3, 3))
        ax = fig.add_subplot()
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "k-o")
        ax.axis([-2 * self.l1 - 2 * self.l2, 2 * (self.l1 + self.l2), -2 * (self.l1 + self.l2), 2 * (self.l1 + self.l2)])
        return fig


class Subplots(Student):
    def plot(self, theta):
        fig, ax = plt.subplots()
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        lines = ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], linewidth=4)
        ax.plot(tip[0], tip[1], "rx", markersize=12)
        ax.set(xlim=(-2.5, 2.5), ylim=(-2.5, 2.5), aspect="equal")      # hard-coded, wide enough for every test robot
        return fig, ax, lines


class ManyPointsPerLink(Student):
    """Each link drawn through 20 points along it (np.linspace)."""

    def plot(self, theta):
        elbow, tip = self.elbow(theta)[:2], xyz(self.fkm(theta))[:2]
        s = np.linspace(0, 1, 20)[:, None]
        path = np.vstack([s * elbow, elbow + s * (tip - elbow)])
        lines = plt.plot(path[:, 0], path[:, 1], "-")
        plt.axis("equal")
        plt.xlim(-(self.l1 + self.l2), self.l1 + self.l2)                # exactly the reach: no margin, still whole
        plt.ylim(-(self.l1 + self.l2), self.l1 + self.l2)
        return lines


class Columns(Student):
    """θ made a column inside, results returned as columns: (3, 1) and (3, 2) built from them."""

    def fkm(self, theta):
        theta = np.asarray(theta, dtype=float).reshape(2, 1)
        return vec3(super().fkm([theta[0, 0], theta[1, 0]])).reshape(3, 1)

    def translation_jacobian(self, theta):
        theta = np.asarray(theta, dtype=float).reshape(2, 1)
        return super().translation_jacobian([theta[0, 0], theta[1, 0]]).reshape(1, 3, 2)


class WithDQRobotics(Student):
    """The official DQ Robotics library's DQ for the pose."""

    def fkm(self, theta):
        from dqrobotics import DQ as RDQ
        from dqrobotics import translation as rtranslation

        def r(a):
            return RDQ([math.cos(a / 2), 0, 0, math.sin(a / 2)])

        def t(length):
            return RDQ([1, 0, 0, 0, 0, 0.5 * length, 0, 0])

        return rtranslation(r(theta[0]) * t(self.l1) * r(theta[1]) * t(self.l2))


class ShowThenClose(Student):
    """Ends with plt.show(); plt.close() — in a notebook the figure shows, then is freed."""

    def plot(self, theta):
        super().plot(theta)
        plt.close()


class DisplayThenClose(Student):
    """Builds its own figure, displays it (IPython's display) and closes it."""

    def plot(self, theta):
        from IPython.display import display

        fig, ax = plt.subplots()
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "-o")
        ax.set_xlim(-1.5 * (self.l1 + self.l2), 1.5 * (self.l1 + self.l2))
        ax.set_ylim(-1.5 * (self.l1 + self.l2), 1.5 * (self.l1 + self.l2))
        display(fig)
        plt.close(fig)


class ClosesAllFirst(Student):
    """Starts with plt.close('all') and a figure of its own, drawn with plt.axis."""

    def plot(self, theta):
        plt.close("all")
        plt.figure(figsize=(4, 4))
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        plt.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "b-o")
        reach = 1.2 * (self.l1 + self.l2)
        plt.axis([-reach, reach, -reach, reach])


class Float32Lengths(Student):
    """Keeps the lengths as numpy float32 (7 digits): as exact as its fkm."""

    def __init__(self, l1, l2):
        super().__init__(np.float32(l1), np.float32(l2))


class A1A2(ClosedForm):
    """Keeps the lengths as self.a1, self.a2 (the names of a textbook): its fkm tells them."""

    def __init__(self, a1, a2):
        self.a1, self.a2 = a1, a2

    def fkm(self, theta):
        return ClosedForm(self.a1, self.a2).fkm(theta)

    def translation_jacobian(self, theta):
        return ClosedForm(self.a1, self.a2).translation_jacobian(theta)

    def plot(self, theta):
        return ClosedForm(self.a1, self.a2).plot(theta)


def make_robot(l1, l2):
    """A function instead of a class: closures in a namespace."""
    from types import SimpleNamespace

    textbook = Student(l1, l2)
    return SimpleNamespace(fkm=lambda theta: textbook.fkm(theta),
                           translation_jacobian=lambda theta: textbook.translation_jacobian(theta),
                           plot=lambda theta: textbook.plot(theta))


class DictLengths(Student):
    """Keeps the lengths in a dict: no attribute named l1, l2 or lengths."""

    def __init__(self, l1, l2):
        self.links = {"first": l1, "second": l2}

    l1 = property(lambda self: self.links["first"])
    l2 = property(lambda self: self.links["second"])


class SympyMatrixFkm(Student):
    """fkm returns a sympy column Matrix, J built with np.column_stack of two hand-derived columns."""

    def fkm(self, theta):
        return sympy.Matrix(list(vec3(super().fkm(theta))))

    def translation_jacobian(self, theta):
        a, b = theta
        d1 = [-self.l1 * math.sin(a) - self.l2 * math.sin(a + b), self.l1 * math.cos(a) + self.l2 * math.cos(a + b), 0]
        d2 = [-self.l2 * math.sin(a + b), self.l2 * math.cos(a + b), 0]
        return np.column_stack([d1, d2])


class TupleFkm(Student):
    """fkm returns a plain tuple (x, y, 0.0); plot uses scatter for the joints and a LineCollection."""

    def fkm(self, theta):
        x, y, _ = vec3(super().fkm(theta))
        return (float(x), float(y), 0.0)

    def plot(self, theta):
        from matplotlib.collections import LineCollection

        elbow, tip = self.elbow(theta)[:2], np.asarray(self.fkm(theta))[:2]
        ax = plt.gca()
        ax.add_collection(LineCollection([[(0, 0), elbow], [elbow, tip]], linewidths=3))
        ax.scatter([0, tip[0]], [0, tip[1]], marker="o")
        ax.set_xlim(-2.5, 2.5)
        ax.set_ylim(-2.5, 2.5)


RIGHT = [Student, ReturnsNumbers, ClosedForm, ForwardDifferences, CentralDifferences, SympyOnFloats, Lambdified,
         Properties, Slotted, Tupled, LengthsTuple, OddNames, FigureWithoutPyplot, Subplots, ManyPointsPerLink,
         Columns, WithDQRobotics, ShowThenClose, DisplayThenClose, ClosesAllFirst, Float32Lengths, A1A2, make_robot,
         DictLengths, SympyMatrixFkm, TupleFkm, lambda l1, l2: Student(l1, l2)]


def parts(report):
    """``{part: (status, message)}`` of a report."""
    return {part: (status, message) for part, status, message in report.rows}


@functools.lru_cache(maxsize=None)
def rows(cls):
    report = two_dof_planar_robot_report(cls)
    return report, parts(report)


@pytest.mark.parametrize("cls", RIGHT, ids=lambda c: c.__name__)
def test_every_right_style_passes(cls):
    """27 styles here, and two more below (drawing into the student's own axes; an instance)."""
    report, r = rows(cls)
    assert report.passed, str(report)
    assert [p for p, _, _ in report.rows] == ["constructor", "fkm", "translation_jacobian", "plot"]
    assert plt.get_fignums() == []          # the check closes the figures it made


def test_lengths_kept_under_other_names_are_read_from_the_fkm():
    _, r = rows(OddNames)
    assert r["constructor"][0] == "passed" and "as your fkm tells" in r["constructor"][1]


def test_an_instance_is_accepted_for_the_class():
    report = two_dof_planar_robot_report(Student(3.0, 4.0))
    assert report.passed and report.title == "Checking Student", str(report)


def test_plot_leaves_the_students_open_figure_alone():
    fig, ax = plt.subplots()
    ax.plot([5, 6], [7, 8], label="mine")
    ax.set_xlim(4, 9)
    try:
        report = two_dof_planar_robot_report(Student)
        assert report.passed, str(report)
        assert plt.get_fignums() == [fig.number] and plt.gcf() is fig      # still open, still current
        assert [line.get_label() for line in ax.get_lines()] == ["mine"]  # the test robot was not drawn in it
        assert ax.get_xlim() == (4, 9)
    finally:
        plt.close(fig)


def test_plot_into_the_students_own_axes_is_found_and_taken_out_again():
    fig, ax = plt.subplots()

    class IntoMyAxes(Student):
        def plot(self, theta):
            elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
            ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]])
            ax.set_xlim(-3, 3)
            ax.set_ylim(-3, 3)

    try:
        report = two_dof_planar_robot_report(IntoMyAxes)
        assert report.passed, str(report)
        assert ax.get_lines() == [] and plt.get_fignums() == [fig.number]
    finally:
        plt.close(fig)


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
        a = theta[0]
        return np.array([[-self.l1 * math.sin(a), 0], [self.l1 * math.cos(a), 0], [0, 0]])


class FullAngle(Student):
    def pose(self, theta):
        full = lambda a: math.cos(a) + k_ * math.sin(a)  # noqa: E731 — forgets the half angle
        return full(theta[0]) * link(self.l1) * full(theta[1]) * link(self.l2)


class NoHalfInLinks(Student):
    def pose(self, theta):
        return rot(theta[0]) * (1 + E_ * i_ * self.l1) * rot(theta[1]) * (1 + E_ * i_ * self.l2)


class DoubledTranslation(Student):
    def fkm(self, theta):
        return 2 * translation(self.pose(theta))


class MissingTwo(Student):
    def fkm(self, theta):
        x = self.pose(theta)
        return D(x) * conj(P(x))


class WrongOrder(Student):
    def fkm(self, theta):
        x = self.pose(theta)
        return 2 * conj(P(x)) * D(x)


class SwappedXY(Student):
    def fkm(self, theta):
        x, y, z = vec3(super().fkm(theta))
        return y * i_ + x * j_


class TranslateThenRotate(Student):
    def pose(self, theta):
        return link(self.l1) * rot(theta[0]) * link(self.l2) * rot(theta[1])


class ChangesTheta(Student):
    def fkm(self, theta):
        theta[1] = theta[0] + theta[1]             # "absolute angle of link 2", written into the argument
        a, b = theta
        return DQ([self.l1 * math.cos(a) + self.l2 * math.cos(b), self.l1 * math.sin(a) + self.l2 * math.sin(b), 0])


class ChangesThetaJacobian(Student):
    def translation_jacobian(self, theta):
        theta += 0.0
        theta *= 1.0
        theta[0] -= 2 * math.pi                    # "wrap the angle"
        return super().translation_jacobian(theta)


class SignSlip(Student):
    def translation_jacobian(self, theta):
        J = super().translation_jacobian(theta)
        J[1, 1] = -J[1, 1]
        return J


class SwappedColumns(Student):
    def translation_jacobian(self, theta):
        return super().translation_jacobian(theta)[:, ::-1]


class SwappedRows(Student):
    def translation_jacobian(self, theta):
        return super().translation_jacobian(theta)[[1, 0, 2]]


class Transposed(Student):
    def translation_jacobian(self, theta):
        return super().translation_jacobian(theta).T


class L1ForBoth(Student):
    def translation_jacobian(self, theta):
        return Student(self.l1, self.l1).translation_jacobian(theta)


class Column2WithL1(Student):
    def translation_jacobian(self, theta):
        J = super().translation_jacobian(theta)
        J[:, 1] *= self.l1 / self.l2
        return J


class Column1WithoutLink2(Student):
    def translation_jacobian(self, theta):
        J = super().translation_jacobian(theta)
        J[:, 0] -= J[:, 1]
        return J


class NegatedJacobian(Student):
    def translation_jacobian(self, theta):
        return -super().translation_jacobian(theta)


class CoarseDifferences(ForwardDifferences):
    def translation_jacobian(self, theta):
        return super().translation_jacobian(theta, h=1e-3)


class V(Student):
    """Both links drawn from the base."""

    def plot(self, theta):
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        plt.plot([elbow[0], 0, tip[0]], [elbow[1], 0, tip[1]], "r-")


class OnlyMarkers(Student):
    def plot(self, theta):
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        plt.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "o")


class NoElbow(Student):
    def plot(self, theta):
        tip = xyz(self.fkm(theta))
        plt.plot([0, tip[0]], [0, tip[1]])


class LimitsFromL1(Student):
    """Limits from link 1 alone: right while l1 >= l2, the arm cut off once l2 > l1."""

    def plot(self, theta):
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        plt.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "r-o")
        plt.xlim(-1.5 * self.l1, 1.5 * self.l1)
        plt.ylim(-1.5 * self.l1, 1.5 * self.l1)
        plt.show()


class NoLimits(Student):
    """Draws the arm and leaves the view to matplotlib: it follows the arm, not the reach."""

    def plot(self, theta):
        elbow, tip = self.elbow(theta), xyz(self.fkm(theta))
        plt.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], "r-o")
        plt.axis("equal")


def rotation(theta, full=False):
    return math.cos(theta) + k_ * math.sin(theta) if full else rot(theta)


class FullAngleJoint1(Student):
    def pose(self, theta):
        return rotation(theta[0], full=True) * link(self.l1) * rot(theta[1]) * link(self.l2)


class FullAngleJoint2(Student):
    def pose(self, theta):
        return rot(theta[0]) * link(self.l1) * rotation(theta[1], full=True) * link(self.l2)


class NoHalfInLink1(Student):
    def pose(self, theta):
        return rot(theta[0]) * (1 + E_ * i_ * self.l1) * rot(theta[1]) * link(self.l2)


class NoHalfInLink2(Student):
    def pose(self, theta):
        return rot(theta[0]) * link(self.l1) * rot(theta[1]) * (1 + E_ * i_ * self.l2)


class DualPartDoubled(Student):
    """4·D(x)·P(x)*: the 2 of the translation written twice."""

    def fkm(self, theta):
        x = self.pose(theta)
        return 4 * D(x) * conj(P(x))


class RotationsFirst(Student):
    def pose(self, theta):
        return rot(theta[0]) * rot(theta[1]) * link(self.l1) * link(self.l2)


class RotationLast(Student):
    def pose(self, theta):
        return rot(theta[0]) * link(self.l1) * link(self.l2) * rot(theta[1])


class TipToBase(Student):
    def pose(self, theta):
        return link(self.l2) * rot(theta[1]) * link(self.l1) * rot(theta[0])


class UnitLinks(Student):
    def pose(self, theta):
        return rot(theta[0]) * link(1) * rot(theta[1]) * link(1)


class UnitLinksJacobian(Student):
    def translation_jacobian(self, theta):
        return Student(1.0, 1.0).translation_jacobian(theta)


class ReshapedJacobian(Student):
    """The two columns written as rows, then reshape(3, 2) where .T was meant."""

    def translation_jacobian(self, theta):
        J = super().translation_jacobian(theta)
        return np.array([J[:, 0], J[:, 1]]).reshape(3, 2)


class RotationJacobian(Student):
    """Differentiates the rotation r = P(x) (4 rows) instead of the translation."""

    def translation_jacobian(self, theta):
        column = (0.5 * k_ * P(self.pose(theta))).vec4()
        return np.column_stack([column, column])


class RotationJacobian3(Student):
    """The rotation's derivative, its vec3."""

    def translation_jacobian(self, theta):
        column = vec3(0.5 * k_ * P(self.pose(theta)))
        return np.column_stack([column, column])


class FactoryOfNothing:
    """Not a mistake of a class: see test_a_factory_that_returns_nothing_is_told_so."""


class DrawsNothing(Student):
    def plot(self, theta):
        fig = matplotlib.figure.Figure()           # built without pyplot and not returned
        fig.add_subplot().plot([0, 1], [0, 1])


class PlotRaises(Student):
    def plot(self, theta):
        raise ZeroDivisionError("division by zero")


class MissingReturn(Student):
    def fkm(self, theta):
        translation(self.pose(theta))


class SymbolicFkm(SympyOnFloats):
    def fkm(self, theta):
        return super().fkm(sympy.symbols("theta1 theta2"))          # forgot to substitute theta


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


class Inherits(Reference):
    """Subclasses dqlesson's robot and writes only the plot."""

    def plot(self, theta):
        p = self.joint_positions(theta)
        plt.plot(p[:, 0], p[:, 1], "k-o")


#: (class, the part that fails, words its message must hold). The method is named in every
#: message (``fkm([θ1, θ2]) with l1=…, l2=…``), the mistake where one explains it.
MISTAKES = [
    (SwappedLengths, "constructor", ["keeps l1, l2 = 0.5, 1", "swapped"]),
    (SwappedInFkm, "fkm", [f"fkm{AT} gave", "expected", "l1 and l2 are swapped", "link 1, from the base, is l1"]),
    (AbsoluteTheta2, "fkm", [f"fkm{AT}", "θ2 is used as an absolute angle"]),
    (AbsoluteTheta2Jacobian, "translation_jacobian", [f"translation_jacobian{AT}", "absolute angle"]),
    (Degrees, "fkm", [f"fkm{AT}", "degrees", "radians"]),
    (DegreesJacobian, "translation_jacobian", [f"translation_jacobian{AT}", "degrees", "radians"]),
    (ReturnsPose, "fkm", [f"fkm{AT}", "returned the pose", "return translation(x)"]),
    (IgnoresL2, "fkm", [f"fkm{AT}", "link 2 is missing", "r(θ1) t(l1) r(θ2) t(l2)"]),
    (IgnoresL2Jacobian, "translation_jacobian", [f"translation_jacobian{AT}", "link 2 is missing"]),
    (FullAngle, "fkm", [f"fkm{AT}", "each joint turns by 2θ", "half angle", "cos(θ/2)"]),
    (FullAngleJoint1, "fkm", [f"fkm{AT}", "joint 1 turns by 2θ1", "half angle", "cos(θ1/2)"]),
    (FullAngleJoint2, "fkm", [f"fkm{AT}", "joint 2 turns by 2θ2", "half angle", "cos(θ2/2)"]),
    (NoHalfInLinks, "fkm", [f"fkm{AT}", "twice as far", "dual part is doubled", "1 + ½ε l î"]),
    (NoHalfInLink1, "fkm", [f"fkm{AT}", "link 1 is twice as long", "½ is missing", "t(l1) = 1 + ½ε l1 î"]),
    (NoHalfInLink2, "fkm", [f"fkm{AT}", "link 2 is twice as long", "½ is missing", "t(l2) = 1 + ½ε l2 î"]),
    (DoubledTranslation, "fkm", [f"fkm{AT}", "twice as far", "translation(x) has the 2"]),
    (DualPartDoubled, "fkm", [f"fkm{AT}", "twice as far", "dual part is doubled"]),
    (MissingTwo, "fkm", [f"fkm{AT}", "half as far", "the 2 is missing"]),
    (RotationsFirst, "fkm", [f"fkm{AT}", "both rotations come before the links", "r(θ1) t(l1) r(θ2) t(l2)"]),
    (RotationLast, "fkm", [f"fkm{AT}", "r(θ2) comes after link 2", "r(θ1) t(l1) r(θ2) t(l2)"]),
    (TipToBase, "fkm", [f"fkm{AT}", "from the tip back to the base", "r(θ1) t(l1) r(θ2) t(l2)"]),
    (UnitLinks, "fkm", [f"fkm{AT}", "lengths are left out", "1 + ½ε l î"]),
    (UnitLinksJacobian, "translation_jacobian", [f"translation_jacobian{AT}", "lengths are left out",
                                                 "−l2 sin(θ1 + θ2)"]),
    (ReshapedJacobian, "translation_jacobian", [f"translation_jacobian{AT}", "reshape(3, 2)", "use .T"]),
    (RotationJacobian, "translation_jacobian", [f"translation_jacobian{AT} returned shape (4, 2)",
                                                "Jacobian of the rotation", "translation's, 3×2"]),
    (RotationJacobian3, "translation_jacobian", [f"translation_jacobian{AT}", "rotation's Jacobian",
                                                 "differentiate the translation"]),
    (WrongOrder, "fkm", [f"fkm{AT}", "2·P(x)*·D(x)"]),
    (SwappedXY, "fkm", [f"fkm{AT}", "x and y are swapped"]),
    (TranslateThenRotate, "fkm", [f"fkm{AT}", "turn, then walk"]),
    (ChangesTheta, "fkm", [f"fkm{AT} changed its argument in place", "controller"]),
    (ChangesThetaJacobian, "translation_jacobian", [f"translation_jacobian{AT} changed its argument in place"]),
    (SignSlip, "translation_jacobian", [f"translation_jacobian{AT}", "sign slip", "J[1, 1] (∂y/∂θ2)"]),
    (SwappedColumns, "translation_jacobian", [f"translation_jacobian{AT}", "columns are swapped"]),
    (SwappedRows, "translation_jacobian", [f"translation_jacobian{AT}", "x and y rows are swapped"]),
    (Transposed, "translation_jacobian", [f"translation_jacobian{AT}", "the transpose", "return J.T"]),
    (L1ForBoth, "translation_jacobian", [f"translation_jacobian{AT}", "l1 is used for both links"]),
    (Column2WithL1, "translation_jacobian", [f"translation_jacobian{AT}", "column 2 (∂t/∂θ2) has l1"]),
    (Column1WithoutLink2, "translation_jacobian", [f"translation_jacobian{AT}", "column 1 lacks link 2"]),
    (NegatedJacobian, "translation_jacobian", [f"translation_jacobian{AT}", "wrong sign"]),
    (CoarseDifferences, "translation_jacobian", [f"translation_jacobian{AT}", "nearly right", "h = 1e-6 rad"]),
    (V, "plot", [f"plot{AT}", "link 2 from the base", "starts at the elbow"]),
    (OnlyMarkers, "plot", [f"plot{AT}", "no lines"]),
    (NoElbow, "plot", [f"plot{AT}", "no point at the elbow"]),
    (LimitsFromL1, "plot", [f"plot({THETA0}) with l1=0.7, l2=1.3 cuts the end effector (0.7, 1.3) off",
                            "plt.xlim(-1.2*(l1+l2), 1.2*(l1+l2))"]),
    (NoLimits, "plot", [f"plot{AT} shows x", "not the whole reach l1 + l2 = 1.5", "plt.xlim(-1.2*(l1+l2)"]),
    (DrawsNothing, "plot", [f"plot{AT} drew nothing", "return the figure"]),
    (PlotRaises, "plot", [f"plot{AT} raised ZeroDivisionError: division by zero"]),
    (MissingReturn, "fkm", [f"fkm{AT} returned None", "return"]),
    (SymbolicFkm, "fkm", [f"fkm{AT}", "symbols (theta1, theta2)"]),
    (Inherits, "fkm", ["fkm is dqlesson's own (from dqlesson.robots)", "write fkm"]),
]

# a mistake shows in the method that has it; a plot drawn with a wrong fkm waits for it (not tested)
ALSO = {SwappedLengths: ["fkm", "translation_jacobian"], Inherits: ["translation_jacobian"]}


@pytest.mark.parametrize("cls,part,words", MISTAKES, ids=[m[0].__name__ for m in MISTAKES])
def test_each_usual_mistake_is_named_in_its_method(cls, part, words):
    report, r = rows(cls)
    assert not report.passed
    status, message = r[part]
    assert status == "failed", str(report)
    for word in words:
        assert word in message, message
    failed = [p for p, (s, _) in r.items() if s == "failed"]
    assert failed == [part] + ALSO.get(cls, []), str(report)
    if r["fkm"][0] == "failed" and part != "plot":
        assert r["plot"][0] in ("passed", "not tested"), str(report)


def test_a_plot_drawn_with_a_wrong_fkm_waits_for_fkm():
    _, r = rows(SwappedInFkm)
    assert r["plot"] == ("not tested", r["plot"][1]) and "where your fkm puts it: fix fkm first" in r["plot"][1]


def test_numbers_that_print_alike_get_their_difference():
    _, r = rows(CoarseDifferences)
    message = r["translation_jacobian"][1]
    assert " gave J[" in message and "nearly right" in message and "h = 1e-6 rad" in message

    class Offset(Student):                 # 3 µm off in x: prints as the right number, fails the 1e-6 tolerance
        def fkm(self, theta):
            return super().fkm(theta) + 3e-6 * i_

    _, r = rows(Offset)
    assert "(they differ by 3.00e-06 in x)" in r["fkm"][1] and "nearly right" in r["fkm"][1]


def test_fkm_message_shows_what_came_back_and_what_was_expected():
    _, r = rows(SwappedInFkm)
    expected = Reference(L1, L2).fkm(list(THETA))
    got = translation(rot(THETA[0]) * link(L2) * rot(THETA[1]) * link(L1))
    message = r["fkm"][1]
    def written(t):
        return "(" + ", ".join(f"{v:.6g}" if abs(v) > 1e-12 else "0" for v in vec3(t)) + ")"

    assert f"gave {written(got)}, expected {written(expected)}" in message


def test_dqlesson_own_class_is_refused_kindly():
    for given in (Reference, Reference(1, 1), PlanarRobot):
        report = two_dof_planar_robot_report(given)
        r = parts(report)
        assert not report.passed
        assert r["constructor"][0] == "failed" and "dqlesson's own class (from dqlesson.robots)" in r["constructor"][1]
        assert "define class" in r["constructor"][1]
        assert all(r[p] == ("not tested", "needs your own class") for p in ("fkm", "translation_jacobian", "plot"))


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


def test_a_wrong_stored_length_is_named():
    class Rounded(Student):
        def __init__(self, l1, l2):
            super().__init__(round(l1 + 0.2, 1), l2)

    _, r = rows(Rounded)
    assert r["constructor"][0] == "failed" and f"expected {L1:g}, {L2:g}" in r["constructor"][1]


TWO_NUMBERS = [1.0, 2.0]            # an xy pair where xyz is asked
NOT_PURE = DQ([1, 2, 3, 4])          # a quaternion with a real part: no translation, no unit pose


@pytest.mark.parametrize("result,words", [
    (None, "returned None"), ("abc", "expected a pure quaternion (DQ) or 3 numbers"),
    (TWO_NUMBERS, f"returned {len(TWO_NUMBERS)} number(s)"), (NOT_PURE, "which is no translation"),
    ([np.nan, 0, 0], "not finite"),
])
def test_wrong_types_from_fkm_are_described(result, words):
    cls = type("Odd", (Student,), {"fkm": lambda self, theta: result})
    _, r = rows(cls)
    assert r["fkm"][0] == "failed" and words in r["fkm"][1], r["fkm"][1]


JACOBIAN_SHAPE = (3, 2)              # rows x, y, z; one column per joint


@pytest.mark.parametrize("shape,words", [
    (JACOBIAN_SHAPE[::-1], "transposed?"), ((2, JACOBIAN_SHAPE[1]), "keep the z row"),
    (JACOBIAN_SHAPE[:1], f"shape {JACOBIAN_SHAPE[:1]}"),
])
def test_wrong_jacobian_shapes_are_described(shape, words):
    cls = type("Odd", (Student,), {"translation_jacobian": lambda self, theta: np.ones(shape)})
    _, r = rows(cls)
    assert r["translation_jacobian"][0] == "failed" and words in r["translation_jacobian"][1]


def test_an_endless_method_is_stopped_and_the_others_judged(monkeypatch):
    class Endless(Student):
        def fkm(self, theta):
            while True:
                pass

    short = sandbox.CALL_TIME_LIMIT / 20
    monkeypatch.setattr(sandbox, "CALL_TIME_LIMIT", short)
    r = parts(two_dof_planar_robot_report(Endless))
    assert r["fkm"][0] == "failed" and f"did not return within {short:g} s" in r["fkm"][1]
    assert r["translation_jacobian"][0] == "passed"


def test_a_slow_class_runs_out_of_the_checks_time_not_forever(monkeypatch):
    class Slow(Student):
        def fkm(self, theta):
            import time
            time.sleep(0.02)
            return super().fkm(theta)

    monkeypatch.setattr(sandbox, "CHECK_TIME_LIMIT", 0.1)
    r = parts(two_dof_planar_robot_report(Slow))
    assert r["fkm"][0] == "failed" and "the check's time for all calls ran out" in r["fkm"][1]


def test_a_check_never_raises_even_on_hostile_answers():
    class Hostile:
        def __array__(self, *args, **kwargs):
            raise RuntimeError("no arrays here")

        def __repr__(self):
            raise RuntimeError("no repr either")

    class Weird(Student):
        def fkm(self, theta):
            return Hostile()

        def translation_jacobian(self, theta):
            return Hostile()

        @property
        def plot(self):
            raise RuntimeError("a property that fails")

    report, r = rows(Weird)
    assert [r[p][0] for p in ("fkm", "translation_jacobian", "plot")] == ["failed"] * 3, str(report)
    assert "not numbers" in r["fkm"][1] and "has no method plot" in r["plot"][1]


# ---------------------------------------------------------------------- messages a student can act on
#: About 200 characters: a row says what is wrong and what to do, in one reading.
MESSAGE_LENGTH = 200


@pytest.mark.parametrize("cls", [m[0] for m in MISTAKES], ids=[m[0].__name__ for m in MISTAKES])
def test_every_failing_row_is_short(cls):
    report, _ = rows(cls)
    for part, status, message in report.rows:
        if status != "passed":
            assert len(message) <= MESSAGE_LENGTH, (part, len(message), message)


def test_float32_lengths_are_as_exact_as_fkm():
    _, r = rows(Float32Lengths)
    assert r["constructor"][0] == "passed", r["constructor"]


# ---------------------------------------------------------------------- a function or an instance for the class
def test_a_factory_that_returns_nothing_is_told_so():
    def build(l1, l2):
        Student(l1, l2)                      # the return forgotten

    report, r = rows(build)
    assert report.title == "Checking build"
    assert r["constructor"] == ("failed", "build(1, 0.5) returned None: return the robot it builds")
    assert "check" not in r


def test_an_instance_of_an_unbuildable_type_is_told_what_to_pass():
    robot = make_robot(1.0, 1.0)             # a SimpleNamespace: SimpleNamespace(l1, l2) builds no robot
    report = two_dof_planar_robot_report(robot)
    r = parts(report)
    message = r["constructor"][1]
    assert r["constructor"][0] == "failed" and "check" not in r, str(report)
    assert message.startswith("your robot is a SimpleNamespace and SimpleNamespace(1, 0.5) raised TypeError")
    assert "pass the class (or the function) that builds your robot" in message
    assert all(r[p][0] == "not tested" for p in ("fkm", "translation_jacobian", "plot"))


def test_lengths_named_otherwise_with_a_wrong_fkm_blame_the_fkm():
    class A1A2Swapped(A1A2):
        def fkm(self, theta):
            return ClosedForm(self.a2, self.a1).fkm(theta)

    _, r = rows(A1A2Swapped)
    assert r["fkm"][0] == "failed" and "l1 and l2 are swapped" in r["fkm"][1]
    assert r["constructor"] == ("passed", "A1A2Swapped(l1, l2) keeps the lengths (as its attributes) for 3 pairs (l1, l2)")


def test_lengths_nowhere_to_be_seen_fail_the_constructor_once_fkm_fails():
    class Forgets(Student):
        def __init__(self, l1, l2):
            self.sizes = "l1, l2"

        def fkm(self, theta):
            return DQ([1.0, 0.0, 0.0])

    _, r = rows(Forgets)
    assert r["constructor"] == ("failed", "Forgets(1, 0.5) keeps no attribute equal to l1 = 1: store the lengths, "
                                          "e.g. self.l1 = l1")


def test_closing_all_figures_inside_plot_leaves_the_students_figures_open():
    fig, ax = plt.subplots()
    ax.plot([5, 6], [7, 8])
    try:
        report = two_dof_planar_robot_report(ClosesAllFirst)
        assert report.passed, str(report)
        assert plt.get_fignums() == [fig.number] and len(ax.get_lines()) == 1
    finally:
        plt.close(fig)


# ---------------------------------------------------------------------- fresh joint values for a grader
class Spy(Student):
    """Right, and notes every joint value its fkm is asked at."""

    asked = []

    def fkm(self, theta):
        Spy.asked.append(tuple(float(v) for v in theta))
        return super().fkm(theta)


def asked_with(seed):
    Spy.asked = []
    report = two_dof_planar_robot_report(Spy, seed=seed)
    assert report.passed, str(report)
    return sorted(set(Spy.asked)), str(report)


def test_a_seed_draws_fresh_joint_values_and_keeps_the_fixed_postures():
    fixed, _ = asked_with(None)
    assert set(fixed) == set(robot_class.CONFIGURATIONS)
    one, text_one = asked_with(11)
    again, text_again = asked_with(11)
    other, _ = asked_with(12)
    assert one == again and text_one == text_again            # a function of the seed (and the answers)
    assert one != other and one != fixed
    assert set(robot_class.FIXED_CONFIGURATIONS) <= set(one) & set(other)
    assert robot_class.inputs(11).configurations == robot_class.inputs(11).configurations


def test_a_seeded_check_still_names_the_mistake():
    report = two_dof_planar_robot_report(SwappedInFkm, seed=3)
    assert "l1 and l2 are swapped" in parts(report)["fkm"][1]


@pytest.mark.parametrize("seed", [-1, 1.5, "7", True])
def test_a_bad_seed_is_the_callers_error(seed):
    with pytest.raises(ValueError, match=r"seed must be None \(the fixed inputs\) or an integer >= 0, got"):
        two_dof_planar_robot_report(Student, seed=seed)


def test_the_target_posture_reaches_the_homeworks_target():
    from dqlesson import lesson

    reached = Reference(*lesson.HOMEWORK_LENGTHS).fkm(list(robot_class.TARGET_POSTURE)).vec3()
    assert np.allclose(reached, lesson.HOMEWORK_TD, atol=1e-12)


# ---------------------------------------------------------------------- judged from recorded answers
def recorded(cls, seed):
    """Everything the check asks, answered by ``cls`` and kept as plain numbers, as a grader records them."""
    from dqlesson.homework.figures import watch_drawing

    asked = robot_class.inputs(seed)
    answers = {}
    for lengths in asked.lengths:
        robot = cls(*lengths)
        plots = {}
        for plot_lengths, theta in asked.plots:
            if plot_lengths == lengths:
                with watch_drawing() as watch:
                    drawn = watch.drawing(robot.plot(np.array(theta)))
                plots[theta] = ([p.tolist() for p in drawn.paths], [m.tolist() for m in drawn.marks], drawn.views[0])
        answers[lengths] = dict(l1=float(robot.l1), l2=float(robot.l2), plot=plots,
                                fkm={th: xyz(robot.fkm(np.array(th))).tolist() for th in asked.configurations},
                                J={th: np.asarray(robot.translation_jacobian(np.array(th)), dtype=float).tolist()
                                   for th in asked.configurations})
    return answers


def replay_of(name, answers):
    """A class that answers only from the record (a question not in it raises KeyError)."""
    def __init__(self, l1, l2):
        self.record = answers[l1, l2]
        self.l1, self.l2 = self.record["l1"], self.record["l2"]

    def plot(self, theta):
        paths, marks, (xlim, ylim) = self.record["plot"][tuple(theta)]
        for path in paths:
            plt.plot(*np.transpose(path), "-")
        for mark in marks:
            plt.plot(*np.transpose(mark), "o")
        plt.xlim(xlim)
        plt.ylim(ylim)

    return type(name, (), {"__init__": __init__, "plot": plot,
                           "fkm": lambda self, theta: self.record["fkm"][tuple(theta)],
                           "translation_jacobian": lambda self, theta: self.record["J"][tuple(theta)]})


@pytest.mark.parametrize("cls", [Student, SwappedInFkm, NoLimits, SignSlip], ids=lambda c: c.__name__)
def test_the_report_is_a_function_of_the_seed_and_the_answers(cls):
    seed = 5
    live = two_dof_planar_robot_report(cls, seed=seed)
    replayed = two_dof_planar_robot_report(replay_of(cls.__name__, recorded(cls, seed)), seed=seed)
    assert str(replayed) == str(live)


def test_a_dq_robotics_fkm_is_judged_as_the_controller_runs_it(user_robot):
    """One reader of a translation: what the class check accepts, the controller runs; what it refuses, too."""
    import dqrobotics

    from dqlesson import lesson
    from dqlesson.control import RobotMethodError, closed_loop_position_control

    cls = type(user_robot)
    _, r = rows(cls)
    assert r["fkm"][0] == "passed", r["fkm"]
    run = closed_loop_position_control(cls(*lesson.HOMEWORK_LENGTHS), lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD)
    assert run.converged

    class PoseFkm(cls):
        """fkm returns a pose (DQ Robotics' fkm), not the translation: no pure quaternion."""

        def fkm(self, theta):
            return dqrobotics.DQ([1.0, 0.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0])

    _, r = rows(PoseFkm)
    assert r["fkm"][0] == "failed" and "not the translation" in r["fkm"][1], r["fkm"]
    with pytest.raises(RobotMethodError, match="expected a pure quaternion"):
        closed_loop_position_control(PoseFkm(*lesson.HOMEWORK_LENGTHS), lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD)
