"""The class of students part 1 of the homework check is tried on: right styles (:data:`RIGHT`)
and usual mistakes (:data:`MISTAKES`, with the part that fails and the words its message must
hold). Shared by the tests of the check, of the grader and of the homework's skeleton.
"""
import dataclasses
import functools
import math
from typing import NamedTuple

import matplotlib
import matplotlib.figure
import matplotlib.pyplot as plt
import numpy as np
import sympy

from dqlesson import D, DQ, E_, P, conj, i_, j_, k_, translation, vec3
from dqlesson.homework.part1 import robot_class
from dqlesson.planar import TwoDofPlanarRobot as Reference


#: The input the messages name first: the first length pair (l1 != l2), the first θ.
L1, L2 = robot_class.LENGTH_PAIRS[0]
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


class Borrowed(Student):
    """Takes fkm from dqlesson's robot class, without deriving from it."""

    fkm = Reference.fkm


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
    (Borrowed, "fkm", ["fkm is dqlesson's own (from dqlesson.planar), not written by you", "write fkm in your class"]),
    (Inherits, "constructor", ["is a subclass of dqlesson's TwoDofPlanarRobot (from dqlesson.planar)",
                               "write class Inherits: with no base class"]),
]

# a mistake shows in the method that has it; a plot drawn with a wrong fkm waits for it (not tested)
ALSO = {SwappedLengths: ["fkm", "translation_jacobian"]}
