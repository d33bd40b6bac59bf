r"""Part 1 of the homework: the student's 2-DoF planar robot class, method by method.

:func:`two_dof_planar_robot_report` builds the student's class with each pair of
:data:`LENGTHS`, checks that the constructor keeps the lengths, then compares ``fkm`` and
``translation_jacobian`` with dqlesson's :class:`~dqlesson.robots.TwoDofPlanarRobot` on every
joint value of :data:`CONFIGURATIONS`, and looks for the elbow and the end effector in what
``plot`` draws. A wrong method is reported with the first input that exposed it, and with the
usual mistake (:data:`FKM_MISTAKES`, :data:`JACOBIAN_MISTAKES`) that explains all its answers,
if one does.
"""
from __future__ import annotations

import math

import numpy as np

from .. import lesson
from ..dq import DQ, translation
from ..robots import TwoDofPlanarRobot
from .report import (FAILED, NOT_TESTED, PASSED, CheckReport, lengths_text, matrix_text, number_text, show,
                     theta_text, vector_text)
from .sandbox import call, drawn_points, new_figures

__all__ = ["LENGTHS", "CONFIGURATIONS", "RELATIVE_TOLERANCE", "FKM_MISTAKES", "JACOBIAN_MISTAKES",
           "two_dof_planar_robot_report", "check_two_dof_planar_robot"]

#: Link lengths the class is tried with: (l1, l2) in metres. The first pair is the one the
#: messages name first, so it is the most telling (l1 != l2).
LENGTHS = ((1.0, 0.5), (0.7, 1.3), (1.0, 1.0))

#: Joint values (rad): the lesson's example, the homework's start, and seeded random ones.
#: The first two are the ones ``plot`` is tried with.
CONFIGURATIONS = ((0.3, -1.2), lesson.HOMEWORK_THETA0,
                  *(tuple(round(float(v), 4) for v in row)
                    for row in np.random.default_rng(2024).uniform(-math.pi, math.pi, size=(4, 2))))

#: Agreement asked of fkm and the Jacobian, relative to the robot's reach.
RELATIVE_TOLERANCE = 1e-9
#: The agreement [m] asked of a usual mistake to explain every answer (one for all lengths).
DIAGNOSIS_TOLERANCE = RELATIVE_TOLERANCE * 4
#: How near [m] a drawn point must be to the elbow and to the end effector.
PLOT_TOLERANCE = 1e-6
#: How near a stored attribute must be to a length (relative) to count as keeping it.
LENGTH_MATCH = 1e-12
#: How near a unit dual quaternion's norm and its real product must be to 1 and 0.
UNIT_TOLERANCE = 1e-9

#: The methods the class must have.
METHODS = ("fkm", "translation_jacobian", "plot")


# ---------------------------------------------------------------------- the reference
def _planar(x, y):
    return np.array([x, y, 0.0])


def _fkm(l1, l2, a, b):
    """The reference translation ``(x, y, z)`` from dqlesson's robot (DQ products)."""
    return TwoDofPlanarRobot(l1, l2).fkm([a, b]).vec3()


def _jacobian(l1, l2, a, b):
    """The reference translation Jacobian (3, 2) from dqlesson's robot."""
    return TwoDofPlanarRobot(l1, l2).translation_jacobian([a, b])


#: The usual mistakes in fkm: ``(what it looks like, the function (l1, l2, θ1, θ2) -> xyz a
#: faulty fkm computes instead)``, tried in this order.
FKM_MISTAKES = (
    ("l1 and l2 are swapped", lambda l1, l2, a, b: _fkm(l2, l1, a, b)),
    ("θ2 is used as an absolute angle: it is measured from the first link, so the second link "
     "points at θ1 + θ2", lambda l1, l2, a, b: _planar(l1 * math.cos(a) + l2 * math.cos(b),
                                                        l1 * math.sin(a) + l2 * math.sin(b))),
    ("the angles are taken as degrees: they are radians", lambda l1, l2, a, b: _fkm(l1, l2, math.radians(a), math.radians(b))),
    ("l2 is ignored (only the first link counts)", lambda l1, l2, a, b: _planar(l1 * math.cos(a), l1 * math.sin(a))),
    ("l1 is used for both links", lambda l1, l2, a, b: _fkm(l1, l1, a, b)),
    ("each rotation turns by 2θ: the rotation by θ about z is cos(θ/2) + k̂ sin(θ/2)",
     lambda l1, l2, a, b: _fkm(l1, l2, 2 * a, 2 * b)),
    ("the translations lack their ½: a link of length l is 1 + ½ε l î",
     lambda l1, l2, a, b: _fkm(2 * l1, 2 * l2, a, b)),
    ("x and y are swapped", lambda l1, l2, a, b: _fkm(l1, l2, a, b)[[1, 0, 2]]),
)

#: The usual mistakes in translation_jacobian, as :data:`FKM_MISTAKES` (functions -> (3, 2)).
JACOBIAN_MISTAKES = (
    ("the columns are swapped: column i is ∂t/∂θi", lambda l1, l2, a, b: _jacobian(l1, l2, a, b)[:, ::-1]),
    ("l1 and l2 are swapped", lambda l1, l2, a, b: _jacobian(l2, l1, a, b)),
    ("θ2 is used as an absolute angle: the second link points at θ1 + θ2",
     lambda l1, l2, a, b: np.array([[-l1 * math.sin(a), -l2 * math.sin(b)], [l1 * math.cos(a), l2 * math.cos(b)], [0, 0]])),
    ("the angles are taken as degrees: they are radians",
     lambda l1, l2, a, b: _jacobian(l1, l2, math.radians(a), math.radians(b))),
    ("l2 is ignored", lambda l1, l2, a, b: np.array([[-l1 * math.sin(a), 0], [l1 * math.cos(a), 0], [0, 0]])),
    ("the whole matrix has the wrong sign", lambda l1, l2, a, b: -_jacobian(l1, l2, a, b)),
)


def _diagnose(mistakes, answers, tolerance):
    """The first mistake that explains every answer.

    Parameters
    ----------
    mistakes : sequence of (str, callable)
        :data:`FKM_MISTAKES` or :data:`JACOBIAN_MISTAKES`.
    answers : list of ((l1, l2, θ1, θ2), numpy.ndarray)
        The inputs and what the student's method gave for them.
    tolerance : float
        The agreement [m] asked.

    Returns
    -------
    str or None
        The name of the mistake, or None if none explains them all.
    """
    for name, model in mistakes:
        if all(np.allclose(model(*inputs), answer, rtol=0, atol=tolerance) for inputs, answer in answers):
            return name
    return None


def _sign_slip(answers, tolerance):
    """Which Jacobian entries have the right size but the wrong sign on every input.

    Parameters and tolerance as in :func:`_diagnose` (the answers are (3, 2) arrays).

    Returns
    -------
    str or None
        The entries, as text, or None if the sizes differ too or no sign is wrong.
    """
    wrong = np.zeros((3, 2), dtype=bool)
    for (l1, l2, a, b), answer in answers:
        expected = _jacobian(l1, l2, a, b)
        if not np.allclose(np.abs(answer), np.abs(expected), rtol=0, atol=tolerance):
            return None
        wrong |= (np.abs(answer - expected) > tolerance) & (np.abs(expected) > tolerance)
    if not wrong.any():
        return None
    entries = [f"J[{r}, {c}] (∂{'xyz'[r]}/∂θ{c + 1})" for r, c in zip(*np.nonzero(wrong))]
    return f"{', '.join(entries)} {'has' if len(entries) == 1 else 'have'} the wrong sign (a sign slip)"


# ---------------------------------------------------------------------- what came back
def _as_dq(value):
    """A dqlesson DQ from a dqlesson DQ or a DQ Robotics one (anything with ``vec8()``), else None."""
    if isinstance(value, DQ):
        return value
    vec8 = getattr(value, "vec8", None)
    if callable(vec8):
        ok, q = call(vec8)
        if ok:
            try:
                return DQ([float(c) for c in np.ravel(q)])
            except (TypeError, ValueError):
                return None
    return None


def _translation_of(value, tolerance):
    """What a student's fkm returned, as a translation.

    Parameters
    ----------
    value : object
        The return value: a pure quaternion (dqlesson's or DQ Robotics') or 3 numbers.
    tolerance : float
        How near zero [m] the real and dual parts of a pure quaternion must be.

    Returns
    -------
    (numpy.ndarray or None, str or None)
        ``(xyz, None)``, or ``(None, what is wrong)``.
    """
    if value is None:
        return None, "returned None (is the `return` still missing?)"
    x = _as_dq(value)
    if x is not None:
        if x.is_symbolic:
            return None, f"returned the symbolic {x!r}; expected numbers for numeric θ"
        q = x.vec8()
        if abs(q[0]) <= tolerance and np.all(np.abs(q[4:]) <= tolerance):
            return np.array(q[1:4]), None
        if abs(np.linalg.norm(q[:4]) - 1) <= UNIT_TOLERANCE and abs(q[:4] @ q[4:]) <= UNIT_TOLERANCE:
            t = translation(DQ(list(q)))
            return None, (f"returned the pose {x!r} (a unit dual quaternion), not the translation; "
                          f"its translation would be {t!r}: return translation(x)")
        return None, f"returned {x!r}, which is no translation: expected a pure quaternion x·î + y·ĵ + z·k̂"
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None, (f"returned {type(value).__name__} {value!r:.60}; expected a pure quaternion (DQ) "
                      f"or 3 numbers (x, y, z)")
    if array.size != 3:
        return None, (f"returned {array.size} number(s) (shape {array.shape}); expected a pure quaternion "
                      f"or 3 numbers (x, y, z)")
    if not np.all(np.isfinite(array)):
        return None, f"returned {vector_text(array)}, which is not finite"
    return array.ravel(), None


def _jacobian_of(value):
    """What a student's translation_jacobian returned, as ``(J (3, 2), None)`` or ``(None, what is wrong)``."""
    if value is None:
        return None, "returned None (is the `return` still missing?)"
    if _as_dq(value) is not None:
        return None, "returned a dual quaternion; expected the 3×2 matrix of vec3 of ∂t/∂θ1, ∂t/∂θ2"
    try:
        J = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return None, f"returned {type(value).__name__}; expected a 3×2 array (rows x, y, z; one column per joint)"
    if J.shape == (2, 3):
        return None, "returned shape (2, 3): transposed? Expected 3×2: rows x, y, z; one column per joint"
    if J.shape == (2, 2):
        return None, "returned shape (2, 2); expected 3×2 — keep the z row (zeros), as vec3 gives"
    if J.shape != (3, 2):
        return None, f"returned shape {J.shape}; expected (3, 2): rows x, y, z; one column per joint"
    if not np.all(np.isfinite(J)):
        return None, f"returned {matrix_text(J)}, which is not finite"
    return J, None


# ---------------------------------------------------------------------- the parts
def _name(cls):
    return getattr(cls, "__name__", type(cls).__name__)


def _numbers_in(obj):
    """The real numbers among an object's attributes (one level into sequences)."""
    found = []
    for value in getattr(obj, "__dict__", {}).values():
        for v in (value if isinstance(value, (list, tuple, np.ndarray)) else [value]):
            if isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool):
                found.append(float(v))
    return found


def _construct(cls, report):
    """Build the robots and check the constructor (the row ``constructor``).

    Parameters
    ----------
    cls : type
        The student's class.
    report : CheckReport
        Gets the row.

    Returns
    -------
    dict or None
        ``{(l1, l2): robot}`` for every pair of :data:`LENGTHS`, or None if a call failed.
    """
    robots = {}
    for l1, l2 in LENGTHS:
        ok, robot = call(cls, l1, l2)
        if not ok:
            report.add("constructor", FAILED, f"{_name(cls)}({number_text(l1)}, {number_text(l2)}) {robot}")
            return None
        robots[l1, l2] = robot
    missing = [m for m in METHODS if not callable(getattr(robot, m, None))]
    for (l1, l2), robot in robots.items():
        stored = getattr(robot, "l1", None), getattr(robot, "l2", None)
        if stored == (l2, l1) and l1 != l2:
            report.add("constructor", FAILED, f"{_name(cls)}({number_text(l1)}, {number_text(l2)}) stored "
                                              f"l1={number_text(l2)}, l2={number_text(l1)}: the lengths are swapped")
            return robots
        values = _numbers_in(robot)
        for name, value in (("l1", l1), ("l2", l2)):
            if not any(math.isclose(v, value, rel_tol=LENGTH_MATCH) for v in values):
                report.add("constructor", FAILED,
                           f"{_name(cls)}({number_text(l1)}, {number_text(l2)}) keeps no attribute equal to "
                           f"{name} = {number_text(value)}: store the lengths, e.g. self.{name} = {name}")
                return robots
    if missing:
        report.add("constructor", PASSED, f"stores l1 and l2 (but has no method {', '.join(missing)})")
    else:
        report.add("constructor", PASSED, f"{_name(cls)}(l1, l2) stores the lengths for {len(LENGTHS)} pairs (l1, l2)")
    return robots


def _method(robot, name, report):
    """``robot.<name>``, or None after a failed row ``name`` if it has no such method."""
    method = getattr(robot, name, None)
    if not callable(method):
        report.add(name, FAILED, f"the class has no method {name}(theta)")
        return None
    return method


def _check_method(robots, report, name, reference, convert, show_answer, mistakes, more_causes=None):
    """Compare ``robot.<name>(theta)`` with ``reference(l1, l2, *theta)`` on every input (the row ``name``).

    Parameters
    ----------
    robots : dict
        ``{(l1, l2): robot}`` from :func:`_construct`.
    report : CheckReport
        Gets the row.
    name : str
        The method.
    reference : callable
        ``(l1, l2, θ1, θ2) -> array``, the right answer.
    convert : callable
        ``(value, tolerance) -> (array, None) or (None, problem text)`` for what came back.
    show_answer : callable
        ``(value, array) -> str``: an answer written as the student returned it.
    mistakes : sequence of (str, callable)
        The usual mistakes, tried first when an answer is wrong.
    more_causes : callable, optional
        ``(answers, tolerance) -> str or None``, tried when no usual mistake explains the answers.

    The first wrong answer is reported, with the mistake that explains all of them, if one does.
    """
    answers, first = [], None
    for (l1, l2), robot in robots.items():
        method = _method(robot, name, report)
        if method is None:
            return
        tolerance = RELATIVE_TOLERANCE * (l1 + l2)
        for theta in CONFIGURATIONS:
            where = f"{name}({theta_text(theta)}) with {lengths_text(l1, l2)}"
            ok, value = call(method, list(theta))
            answer, problem = convert(value, tolerance) if ok else (None, value)
            if problem:
                report.add(name, FAILED, f"{where} {problem}")
                return
            answers.append(((l1, l2, *theta), answer))
            expected = reference(l1, l2, *theta)
            if first is None and not np.allclose(answer, expected, rtol=0, atol=tolerance):
                first = f"{where} gave {show_answer(value, answer)}, expected {show_answer(value, expected)}"
    if first is None:
        report.add(name, PASSED, f"right for {len(answers)} inputs ({len(LENGTHS)} length pairs × "
                                 f"{len(CONFIGURATIONS)} joint values)")
        return
    cause = (_diagnose(mistakes, answers, DIAGNOSIS_TOLERANCE)
             or (more_causes(answers, DIAGNOSIS_TOLERANCE) if more_causes else None))
    report.add(name, FAILED, first + (f" — it looks as if {cause}" if cause else ""))


def _check_fkm(robots, report):
    def show_answer(value, t):
        return repr(DQ(list(t))) if _as_dq(value) is not None else vector_text(t)

    _check_method(robots, report, "fkm", _fkm, _translation_of, show_answer, FKM_MISTAKES)


def _check_jacobian(robots, report):
    _check_method(robots, report, "translation_jacobian", _jacobian, lambda value, tolerance: _jacobian_of(value),
                  lambda value, J: matrix_text(J), JACOBIAN_MISTAKES, _sign_slip)


def _check_plot(robots, report):
    """Look for the elbow and the end effector in what ``plot`` draws (the row ``plot``)."""
    l1, l2 = LENGTHS[0]
    plot = _method(robots[l1, l2], "plot", report)
    if plot is None:
        return
    for theta in CONFIGURATIONS[:2]:
        where = f"plot({theta_text(theta)}) with {lengths_text(l1, l2)}"
        with new_figures() as before:
            ok, value = call(plot, list(theta))
            points = drawn_points(value, before) if ok else None
        if not ok:
            report.add("plot", FAILED, f"{where} {value}")
            return
        if points is None:
            report.add("plot", FAILED, f"{where} drew nothing: no matplotlib figure and no axes returned")
            return
        p = TwoDofPlanarRobot(l1, l2).joint_positions(list(theta))
        for name, point in (("elbow (joint 2)", p[1, :2]), ("end effector", p[2, :2])):
            if not len(points) or np.min(np.linalg.norm(points - point, axis=1)) > PLOT_TOLERANCE:
                report.add("plot", FAILED, f"{where} drew no point at the {name} {vector_text(point)}")
                return
    report.add("plot", PASSED, "draws the base, the elbow and the end effector where fkm puts them")


# ---------------------------------------------------------------------- the check
def two_dof_planar_robot_report(cls) -> CheckReport:
    """Check a student's 2-DoF planar robot class against dqlesson's.

    Parameters
    ----------
    cls : type
        The student's class, built as ``cls(l1, l2)`` (an instance is accepted too and its
        class used).

    Returns
    -------
    CheckReport
        Rows ``constructor``, ``fkm``, ``translation_jacobian``, ``plot``; the methods are
        ``"not tested"`` if the constructor cannot be called.
    """
    report = CheckReport(f"Checking {_name(cls)}")
    if not isinstance(cls, type):
        cls = type(cls)
    robots = _construct(cls, report)
    if robots is None:
        for part in METHODS:
            report.add(part, NOT_TESTED, "needs a constructor that runs")
        return report
    _check_fkm(robots, report)
    _check_jacobian(robots, report)
    _check_plot(robots, report)
    return report


def check_two_dof_planar_robot(cls) -> bool:
    """Show the report of :func:`two_dof_planar_robot_report` and return whether all passed.

    Parameters
    ----------
    cls : type
        The student's class (or an instance of it).

    Returns
    -------
    bool
        True when every part passed. The report is shown as a table in a notebook and
        printed elsewhere:

    >>> class Robot:
    ...     pass
    >>> check_two_dof_planar_robot(Robot)
    Checking Robot: some checks failed
      constructor           FAILED      Robot(1, 0.5) raised TypeError: Robot() takes no arguments
      fkm                   NOT TESTED  needs a constructor that runs
      translation_jacobian  NOT TESTED  needs a constructor that runs
      plot                  NOT TESTED  needs a constructor that runs
    False
    """
    report = two_dof_planar_robot_report(cls)
    show(report)
    return report.passed
