r"""Part 1 of the homework: the student's 2-DoF planar robot class, method by method.

:func:`two_dof_planar_robot_report` builds the student's class with each pair of
:data:`LENGTHS`, checks that the robot keeps its lengths, compares ``fkm`` and
``translation_jacobian`` with dqlesson's :class:`~dqlesson.robots.TwoDofPlanarRobot` on every
joint value of :data:`CONFIGURATIONS`, and looks in what ``plot`` draws for the two links:
base → elbow → end effector. Answers are compared as values (any container, shape or number
type; see :mod:`~dqlesson.homework.values`) within :data:`FKM_TOLERANCE` and
:data:`JACOBIAN_TOLERANCE`. A wrong method is reported with the first input that exposed it
and, when one usual mistake of :mod:`~dqlesson.homework.mistakes` explains all its answers,
that mistake. dqlesson's own robot class (or methods inherited from it) is refused: the check
judges the student's work.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .. import lesson
from ..dq import DQ
from . import mistakes
from .figures import watch_drawing
from .report import (FAILED, NOT_TESTED, PASSED, CheckReport, lengths_text, matrix_text, number_text, show,
                     theta_text, vector_text)
from .sandbox import call, call_with_theta, dqlesson_origin, time_budget
from .values import dq_coefficients, jacobian_of, number_of, stored_lengths, translation_of

__all__ = ["LENGTHS", "CONFIGURATIONS", "FKM_TOLERANCE", "JACOBIAN_TOLERANCE", "two_dof_planar_robot_report",
           "check_two_dof_planar_robot"]

#: Link lengths the class is tried with: (l1, l2) in metres. The first pair is the one the
#: messages name first, so it is the most telling (l1 != l2).
LENGTHS = ((1.0, 0.5), (0.7, 1.3), (1.0, 1.0))

#: Joint values (rad): the lesson's example, the homework's start, and seeded random ones.
#: The first two are the ones ``plot`` is tried with.
CONFIGURATIONS = ((0.3, -1.2), lesson.HOMEWORK_THETA0,
                  *(tuple(round(float(v), 4) for v in row)
                    for row in np.random.default_rng(2024).uniform(-math.pi, math.pi, size=(4, 2))))

#: Agreement asked of fkm, relative to the robot's reach l1 + l2: rounding noise passes, any
#: mistake of the catalogue is more than 1e-2 away.
FKM_TOLERANCE = 1e-6
#: Agreement asked of the Jacobian, relative to the reach: a numerical derivative passes —
#: forward differences err by about h·reach/2, so any step h up to 2e-5 rad does.
JACOBIAN_TOLERANCE = 1e-5
#: Answers this close (relative to the reach) but outside the tolerance get the hint that
#: they are nearly right (rounded numbers, too large a differentiation step).
NEARLY = 1e-2
#: How near [m, relative to the reach] a drawn point must be to the base, the elbow and the end effector.
PLOT_TOLERANCE = 1e-6
#: How near a stored length must be to the given one (relative).
LENGTH_MATCH = 1e-12

#: The methods the class must have.
METHODS = ("fkm", "translation_jacobian", "plot")


def _name(cls):
    name = getattr(cls, "__name__", None)
    return name if isinstance(name, str) else type(cls).__name__


# ---------------------------------------------------------------------- the constructor
def _numbers_in(robot):
    """The real numbers kept by a robot anywhere a user would put them (one level into containers)."""
    values = list(getattr(robot, "__dict__", {}).values()) if isinstance(getattr(robot, "__dict__", None), dict) else []
    for klass in type(robot).__mro__:
        for slot in getattr(klass, "__slots__", ()) if isinstance(getattr(klass, "__slots__", ()), (tuple, list)) else ():
            ok, value = call(getattr, robot, slot)
            if ok:
                values.append(value)
    if isinstance(robot, tuple):
        values.extend(robot)
    found = []
    for value in values:
        items = value.values() if isinstance(value, dict) else value if isinstance(value, (list, tuple, np.ndarray)) else [value]
        for item in (np.ravel(items) if isinstance(items, np.ndarray) else items):
            if not isinstance(item, bool) and number_of(item) is not None:
                found.append(number_of(item))
    return found


def _same(a, b):
    return math.isclose(a, b, rel_tol=LENGTH_MATCH)


@dataclasses.dataclass
class _Built:
    robots: dict            # {(l1, l2): robot}
    pending: str | None     # the constructor's fault if the methods do not show that the lengths are kept


def _construct(cls, report):
    """Build a robot for every pair of :data:`LENGTHS` and judge what they keep (the row ``constructor``)."""
    robots = {}
    for l1, l2 in LENGTHS:
        ok, robot = call(cls, l1, l2)
        if not ok:
            report.add("constructor", FAILED, f"{_name(cls)}({number_text(l1)}, {number_text(l2)}) {robot}")
            return None
        robots[l1, l2] = robot
    pending, elsewhere = None, False
    for (l1, l2), robot in robots.items():
        made = f"{_name(cls)}({number_text(l1)}, {number_text(l2)})"
        stored = stored_lengths(robot)
        if stored is not None:
            a, b, how = stored
            if _same(a, l2) and _same(b, l1) and l1 != l2:
                report.add("constructor", FAILED, f"{made} keeps {how} = {number_text(a)}, {number_text(b)}: "
                                                  f"the lengths are swapped")
                return _Built(robots, None)
            if not (_same(a, l1) and _same(b, l2)):
                report.add("constructor", FAILED, f"{made} keeps {how} = {number_text(a)}, {number_text(b)}; "
                                                  f"expected {number_text(l1)}, {number_text(l2)}")
                return _Built(robots, None)
            continue
        elsewhere = True
        values = _numbers_in(robot)
        for name, value in (("l1", l1), ("l2", l2)):
            if pending is None and not any(_same(v, value) for v in values):
                pending = (f"{made} keeps no attribute equal to {name} = {number_text(value)}: store the lengths, "
                           f"e.g. self.{name} = {name}")
    if elsewhere:
        report.add("constructor", PASSED, f"{_name(cls)}(l1, l2) keeps the lengths, though not as l1, l2 or lengths: "
                                          f"check_position_control then needs l1=…, l2=…")
    else:
        report.add("constructor", PASSED, f"{_name(cls)}(l1, l2) keeps the lengths for {len(LENGTHS)} pairs (l1, l2)")
    return _Built(robots, pending)


def _settle_constructor(report, built):
    """A constructor whose lengths no attribute shows fails, unless fkm and the Jacobian prove them kept."""
    if built.pending is None:
        return
    methods_right = report.status("fkm") == PASSED and report.status("translation_jacobian") == PASSED
    index = next(i for i, row in enumerate(report.rows) if row[0] == "constructor")
    if not methods_right:
        report.rows[index] = ("constructor", FAILED, built.pending)


# ---------------------------------------------------------------------- fkm and the Jacobian
def _method(robot, name, report):
    """``robot.<name>``, or None after a failed row ``name`` (missing, or dqlesson's own)."""
    ok, method = call(getattr, robot, name, None)
    if not ok or not callable(method):
        report.add(name, FAILED, f"the class has no method {name}(theta)")
        return None
    origin = dqlesson_origin(method)
    if origin:
        report.add(name, FAILED, f"{name} is dqlesson's own (from {origin}), inherited, not written by you: "
                                 f"write {name} in your class")
        return None
    return method


def _worst_entry(answer, expected):
    gap = np.abs(np.asarray(answer) - np.asarray(expected))
    index = np.unravel_index(int(np.argmax(gap)), gap.shape)
    where = f"J[{index[0]}, {index[1]}]" if gap.ndim == 2 else "xyz"[index[0]]
    return float(gap[index]), where


@dataclasses.dataclass(frozen=True)
class _MethodSpec:
    name: str
    reference: object       # (l1, l2, θ1, θ2) -> the right answer
    read: object            # (value, tolerance, expected) -> (array, None) or (None, problem)
    show: object            # (value, array) -> text of an answer, written as the student returned it
    mistakes: tuple
    tolerance: float        # relative to the reach
    nearly: str             # the hint for answers that are nearly right
    more_causes: object = None


def _check_method(robots, report, spec):
    """Compare ``robot.<name>(theta)`` with the reference on every input (the row ``spec.name``)."""
    answers, first, worst = [], None, 0.0
    for (l1, l2), robot in robots.items():
        method = _method(robot, spec.name, report)
        if method is None:
            return
        tolerance = spec.tolerance * (l1 + l2)
        for theta in CONFIGURATIONS:
            where = f"{spec.name}({theta_text(theta)}) with {lengths_text(l1, l2)}"
            expected = spec.reference(l1, l2, *theta)
            ok, value = call_with_theta(method, theta)
            answer, problem = spec.read(value, tolerance, expected) if ok else (None, value)
            if problem:
                report.add(spec.name, FAILED, f"{where} {problem}")
                return
            answers.append(((l1, l2, *theta), answer))
            gap, entry = _worst_entry(answer, expected)
            worst = max(worst, gap / (l1 + l2))
            if first is None and gap > tolerance:
                given, wanted = spec.show(value, answer), spec.show(value, expected)
                first = f"{where} gave {given}, expected {wanted}"
                if given == wanted or gap < 1e-3 * (l1 + l2):
                    first += f" (they differ by {number_text(gap)} in {entry})"
    if first is None:
        report.add(spec.name, PASSED, f"right for {len(answers)} inputs ({len(LENGTHS)} length pairs × "
                                      f"{len(CONFIGURATIONS)} joint values)")
        return
    def within(l1, l2):
        return 10 * spec.tolerance * (l1 + l2)

    cause = mistakes.diagnose(spec.mistakes, answers, within) or (spec.more_causes(answers, within)
                                                                  if spec.more_causes else None)
    if cause:
        first += f" — it looks as if {cause}"
    elif worst <= NEARLY:
        first += (f" — nearly right: every answer agrees to {number_text(worst)} of the reach, but the check asks "
                  f"{number_text(spec.tolerance)}: {spec.nearly}")
    report.add(spec.name, FAILED, first)


def _show_translation(value, t):
    q, _ = dq_coefficients(value)
    return repr(DQ(list(t))) if q is not None else vector_text(t)


FKM = _MethodSpec("fkm", mistakes.fkm, lambda value, tolerance, expected: translation_of(value, tolerance),
                  _show_translation, mistakes.FKM_MISTAKES, FKM_TOLERANCE,
                  "rounded numbers somewhere (π written as 3.14, lengths rounded)?")
JACOBIAN = _MethodSpec("translation_jacobian", mistakes.jacobian,
                       lambda value, tolerance, expected: jacobian_of(value, expected),
                       lambda value, J: matrix_text(J), mistakes.JACOBIAN_MISTAKES, JACOBIAN_TOLERANCE,
                       "a numerical derivative with too large a step? Forward differences err by about h·reach/2: "
                       "take h = 1e-6 rad, use central differences, or differentiate by hand",
                       mistakes.sign_slip)


# ---------------------------------------------------------------------- plot
def _plot_problem(drawing, base, elbow, tip, tolerance):
    """What is wrong with a drawing of the robot (base, elbow, tip as xy), or None."""
    if drawing.empty:
        return ("drew nothing: no line or marker in a figure, in your open figures or in what it returned "
                "(drawing without pyplot? return the figure or the axes)")
    for name, point in (("base", base), ("elbow (joint 2)", elbow), ("end effector", tip)):
        if not drawing.has_point(point, tolerance):
            return f"drew no point at the {name} {vector_text(point)}"
    if not drawing.paths:
        return "drew points but no lines: draw the links as lines, base → elbow → end effector"
    if not drawing.has_segment(base, elbow, tolerance):
        return f"drew no line from the base to the elbow {vector_text(elbow)} (link 1)"
    if not drawing.has_segment(elbow, tip, tolerance):
        if drawing.has_segment(base, tip, tolerance):
            return (f"drew link 2 from the base to the end effector: link 2 starts at the elbow "
                    f"{vector_text(elbow)} (the end of link 1)")
        return f"drew no line from the elbow {vector_text(elbow)} to the end effector {vector_text(tip)} (link 2)"
    for name, point in (("elbow", elbow), ("end effector", tip)):
        if not drawing.visible(point, tolerance):
            (x0, x1), (y0, y1) = drawing.views[0]
            return (f"puts the {name} {vector_text(point)} outside the axes' limits (x from {number_text(x0)} to "
                    f"{number_text(x1)}, y from {number_text(y0)} to {number_text(y1)}): make them the reach "
                    f"l1 + l2 plus a margin")
    return None


def _own_tip(robot, theta, tolerance):
    """Where the student's own fkm puts the end effector (xy), or None if it gives nothing usable."""
    method = getattr(robot, "fkm", None)
    ok, value = call_with_theta(method, theta) if callable(method) else (False, None)
    t, problem = translation_of(value, tolerance) if ok else (None, "failed")
    return None if problem else t[:2]


def _check_plot(robots, report):
    """Look for link 1 (base → elbow) and link 2 (elbow → end effector) in what ``plot`` draws."""
    l1, l2 = LENGTHS[0]
    robot = robots[l1, l2]
    plot = _method(robot, "plot", report)
    if plot is None:
        return
    tolerance = PLOT_TOLERANCE * (l1 + l2)
    for theta in CONFIGURATIONS[:2]:
        where = f"plot({theta_text(theta)}) with {lengths_text(l1, l2)}"
        with watch_drawing() as watch:
            ok, value = call_with_theta(plot, theta)
            if ok:
                ok, value = call(watch.drawing, value)
        base, elbow, tip = (p[:2] for p in mistakes.joint_positions(l1, l2, *theta))
        problem = _plot_problem(value, base, elbow, tip, tolerance) if ok else value
        if problem is None:
            continue
        if report.status("fkm") != FAILED or problem.startswith("raised NotImplementedError"):
            report.add("plot", FAILED, f"{where} {problem}")
        else:
            own = _own_tip(robot, theta, tolerance) if ok else None
            if own is not None and value.has_point(own, tolerance) and not value.has_point(tip, tolerance):
                report.add("plot", NOT_TESTED, f"{where} draws the end effector at {vector_text(own)}, where your "
                                               f"fkm puts it: plot uses your fkm — fix that first")
            else:
                report.add("plot", NOT_TESTED, f"{where} {problem}; fkm failed, and plot may use it — fix fkm first")
        return
    report.add("plot", PASSED, "draws link 1 from the base to the elbow and link 2 on to the end effector, "
                               f"inside the axes, for {len(CONFIGURATIONS[:2])} postures")


# ---------------------------------------------------------------------- the check
def _refuse_dqlesson(cls, origin, report):
    report.add("constructor", FAILED, f"{_name(cls)} here is dqlesson's own class (from {origin}), not the one you "
                                      f"wrote: define class {_name(cls)} in a cell of your notebook (and do not import "
                                      f"it from dqlesson), then run the check again")
    for part in METHODS:
        report.add(part, NOT_TESTED, "needs your own class")


def _build_report(cls, report):
    if not isinstance(cls, type):
        cls = type(cls)
    origin = dqlesson_origin(cls)
    if origin:
        _refuse_dqlesson(cls, origin, report)
        return
    built = _construct(cls, report)
    if built is None:
        for part in METHODS:
            report.add(part, NOT_TESTED, "needs a constructor that runs")
        return
    _check_method(built.robots, report, FKM)
    _check_method(built.robots, report, JACOBIAN)
    _check_plot(built.robots, report)
    _settle_constructor(report, built)


def two_dof_planar_robot_report(cls) -> CheckReport:
    """Check a student's 2-DoF planar robot class against dqlesson's.

    Parameters
    ----------
    cls : type
        The student's class, built as ``cls(l1, l2)``; an instance is accepted too, and its
        class used.

    Returns
    -------
    CheckReport
        Rows ``constructor``, ``fkm``, ``translation_jacobian``, ``plot``; the methods are
        ``"not tested"`` if the constructor cannot be called. Never raises: a fault of the
        check itself becomes a row ``check``. All calls together are bounded by
        :data:`~dqlesson.homework.sandbox.CHECK_TIME_LIMIT`.
    """
    report = CheckReport(f"Checking {_name(cls if isinstance(cls, type) else type(cls))}")
    try:
        with time_budget():
            _build_report(cls, report)
    except Exception as e:  # noqa: BLE001 — a check never raises
        report.add("check", FAILED, f"the check itself failed ({type(e).__name__}: {e}); your code may be right — "
                                    f"please tell your instructor")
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
