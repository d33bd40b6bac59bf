r"""Checks for the homework: a 2-DoF planar robot class and its position controller.

A student calls one function after each part and reads a short report::

    check_two_dof_planar_robot(TwoDofPlanarRobot)          # part 1: the class
    check_position_control(TwoDofPlanarRobot, theta_history) # part 2: the controller run

Each shows a table (HTML in a notebook, text elsewhere) with one row per part — passed, or the
input that exposed the fault, what came back and what was expected, and a guess at the usual
mistake behind it — and returns ``True`` or ``False``. The ``*_report`` functions return the
report object instead, for tests and for instructors.

Rules the checks keep:

- The judge is dqlesson's own :class:`~dqlesson.robots.TwoDofPlanarRobot`; the student's code is
  only ever the thing judged, never the reference.
- Inputs are seeded and fixed: several link lengths (always some with :math:`l_1 \ne l_2`, so that
  swapped lengths show) and several joint values, the same every run.
- A check never raises because of the student's code: every call into it is wrapped and an
  exception becomes a line of the report ("fkm raised ZeroDivisionError: …").
- A check is bounded in time: it makes a fixed, small number of calls and no loops of its own
  that depend on the student. Each call into student code gets :data:`CALL_TIME_LIMIT` seconds,
  enforced with ``SIGALRM`` where Python allows it (the main thread on Unix — a notebook
  kernel). Elsewhere, or in C code that never returns to Python, a method that loops forever
  cannot be stopped from inside; interrupt the kernel.
"""
from __future__ import annotations

import contextlib
import dataclasses
import html
import math
import signal
import sys
import threading

import numpy as np

from .dq import DQ, j_, translation
from .robots import TwoDofPlanarRobot

__all__ = ["CheckReport", "two_dof_planar_robot_report", "check_two_dof_planar_robot",
           "position_control_report", "check_position_control", "CALL_TIME_LIMIT"]

#: Seconds that one call into the student's code may take before it counts as hanging.
CALL_TIME_LIMIT = 2.0

#: Link lengths the class is tried with: (l1, l2) in metres. The first pair is the one the
#: messages name first, so it is the most telling (l1 != l2).
LENGTHS = ((1.0, 0.5), (0.7, 1.3), (1.0, 1.0))

#: Joint values (rad): the lesson's example, the homework's start, and seeded random ones.
CONFIGURATIONS = ((0.3, -1.2), (0.0, math.pi / 2),
                  *(tuple(round(float(v), 4) for v in row)
                    for row in np.random.default_rng(2024).uniform(-math.pi, math.pi, size=(4, 2))))

#: Agreement asked of fkm and the Jacobian, relative to the robot's reach.
RELATIVE_TOLERANCE = 1e-9

PASSED, FAILED, NOT_TESTED, NOTE = "passed", "failed", "not tested", "note"


# ---------------------------------------------------------------------- the report
@dataclasses.dataclass
class CheckReport:
    """The result of a check: a title and rows ``(part, status, message)``.

    ``status`` is ``"passed"``, ``"failed"``, ``"not tested"`` (a part that could not run
    because an earlier one failed) or ``"note"`` (information that does not fail the check).
    """

    title: str
    rows: list = dataclasses.field(default_factory=list)

    def add(self, part, status, message=""):
        self.rows.append((part, status, message))

    @property
    def passed(self) -> bool:
        """True when no row failed and none was left untested."""
        return all(status in (PASSED, NOTE) for _, status, _ in self.rows)

    def status(self, part):
        """The status of ``part`` (the first row with that name)."""
        return next(s for p, s, _ in self.rows if p == part)

    def message(self, part):
        """The message of ``part`` (the first row with that name)."""
        return next(m for p, _, m in self.rows if p == part)

    def __str__(self):
        verdict = "all checks passed" if self.passed else "some checks failed"
        width = max(len(p) for p, _, _ in self.rows) if self.rows else 0
        lines = [f"{self.title}: {verdict}"]
        lines += [f"  {p:<{width}}  {s.upper():<10}  {m}".rstrip() for p, s, m in self.rows]
        return "\n".join(lines)

    __repr__ = __str__

    _COLOURS = {PASSED: "#1a7f37", FAILED: "#cf222e", NOT_TESTED: "#9a6700", NOTE: "#0969da"}
    _MARKS = {PASSED: "✔", FAILED: "✘", NOT_TESTED: "–", NOTE: "ℹ"}

    def _repr_html_(self):
        verdict = ("<span style='color:#1a7f37'>all checks passed</span>" if self.passed
                   else "<span style='color:#cf222e'>some checks failed</span>")
        cells = "".join(
            f"<tr><td style='text-align:left'><code>{html.escape(p)}</code></td>"
            f"<td style='text-align:left;color:{self._COLOURS[s]};white-space:nowrap'>{self._MARKS[s]} {s}</td>"
            f"<td style='text-align:left'>{html.escape(m)}</td></tr>"
            for p, s, m in self.rows)
        return (f"<div><b>{html.escape(self.title)}</b>: {verdict}"
                f"<table><thead><tr><th style='text-align:left'>part</th><th style='text-align:left'>result</th>"
                f"<th style='text-align:left'>details</th></tr></thead><tbody>{cells}</tbody></table></div>")


def _show(report):
    try:
        from IPython.display import display
    except ImportError:  # plain Python without IPython
        print(report)
    else:
        display(report)


# ---------------------------------------------------------------------- calling student code
class _TooSlow(Exception):
    pass


@contextlib.contextmanager
def _time_limit(seconds):
    """Raise :class:`_TooSlow` in the block after ``seconds`` (main thread on Unix only)."""
    usable = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def alarm(signum, frame):
        raise _TooSlow(f"did not return within {seconds:g} s (an endless loop?)")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _call(function, *args):
    """``(True, value)`` or ``(False, "raised KeyError: …")`` — never raises for the caller."""
    try:
        with _time_limit(CALL_TIME_LIMIT):
            return True, function(*args)
    except _TooSlow as e:
        return False, str(e)
    except Exception as e:  # noqa: BLE001 — any student bug becomes a report line
        text = str(e).strip().splitlines()[0] if str(e).strip() else ""
        text = text if len(text) <= 160 else text[:157] + "..."
        return False, f"raised {type(e).__name__}" + (f": {text}" if text else "")


# ---------------------------------------------------------------------- formatting
def _num(x):
    x = float(x)
    if abs(x) < 1e-12:          # rounding noise of a zero: show it as one
        return "0"
    return f"{x:.6g}" if abs(x) >= 1e-4 else f"{x:.2e}"


def _vector(v):
    return "(" + ", ".join(_num(x) for x in np.ravel(v)) + ")"


def _theta(theta):
    return "[" + ", ".join(_num(x) for x in theta) + "]"


def _matrix(M):
    return "[" + "; ".join(", ".join(_num(x) for x in row) for row in np.asarray(M)) + "]"


def _lengths(l1, l2):
    return f"l1={_num(l1)}, l2={_num(l2)}"


def _as_dq(value):
    """A dqlesson DQ from a dqlesson DQ or a DQ Robotics one (anything with ``vec8()``), else None."""
    if isinstance(value, DQ):
        return value
    vec8 = getattr(value, "vec8", None)
    if callable(vec8) and not isinstance(value, np.ndarray):
        ok, q = _call(vec8)
        if ok:
            try:
                return DQ([float(c) for c in np.ravel(q)])
            except (TypeError, ValueError):
                return None
    return None


def _translation_of(value, tolerance):
    """``(xyz array, None)`` from what a student's fkm returned, or ``(None, what is wrong)``."""
    if value is None:
        return None, "returned None (is the `return` still missing?)"
    x = _as_dq(value)
    if x is not None:
        if x.is_symbolic:
            return None, f"returned the symbolic {x!r}; expected numbers for numeric θ"
        q = x.vec8()
        if abs(q[0]) <= tolerance and np.all(np.abs(q[4:]) <= tolerance):
            return np.array(q[1:4]), None
        if abs(np.linalg.norm(q[:4]) - 1) <= 1e-9 and abs(q[:4] @ q[4:]) <= 1e-9:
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
        return None, f"returned {_vector(array)}, which is not finite"
    return array.ravel(), None


# ---------------------------------------------------------------------- part 1: the class
def _planar(x, y):
    return np.array([x, y, 0.0])


def _fkm(l1, l2, a, b):
    """The reference translation, from dqlesson's robot (DQ products)."""
    return TwoDofPlanarRobot(l1, l2).fkm([a, b]).vec3()


def _jacobian(l1, l2, a, b):
    return TwoDofPlanarRobot(l1, l2).translation_jacobian([a, b])


# The usual mistakes, each as the function a faulty fkm / Jacobian computes instead.
_FKM_MISTAKES = (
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

_JACOBIAN_MISTAKES = (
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
    """The first mistake that explains every (inputs, answer) pair, or None."""
    for name, model in mistakes:
        if all(np.allclose(model(*inputs), answer, rtol=0, atol=tolerance) for inputs, answer in answers):
            return name
    return None


def _sign_slip(answers, tolerance):
    """Which entries have the right size but the wrong sign on every input, as text (or None)."""
    wrong = None
    for (l1, l2, a, b), answer in answers:
        expected = _jacobian(l1, l2, a, b)
        if not np.allclose(np.abs(answer), np.abs(expected), rtol=0, atol=tolerance):
            return None
        flipped = (np.abs(answer - expected) > tolerance) & (np.abs(expected) > tolerance)
        wrong = flipped if wrong is None else wrong | flipped
    if wrong is None or not wrong.any():
        return None
    entries = [f"J[{r}, {c}] (∂{'xyz'[r]}/∂θ{c + 1})" for r, c in zip(*np.nonzero(wrong))]
    return f"{', '.join(entries)} {'has' if len(entries) == 1 else 'have'} the wrong sign (a sign slip)"


def _construct(cls, report):
    """Build the robots, check the constructor; returns {(l1, l2): robot} or None."""
    robots = {}
    for l1, l2 in LENGTHS:
        ok, robot = _call(cls, l1, l2)
        if not ok:
            report.add("constructor", FAILED, f"{_name(cls)}({_num(l1)}, {_num(l2)}) {robot}")
            return None
        robots[l1, l2] = robot
    missing = [m for m in ("fkm", "translation_jacobian", "plot") if not callable(getattr(robot, m, None))]
    for (l1, l2), robot in robots.items():
        stored = getattr(robot, "l1", None), getattr(robot, "l2", None)
        if stored == (l2, l1) and l1 != l2:
            report.add("constructor", FAILED, f"{_name(cls)}({_num(l1)}, {_num(l2)}) stored l1={_num(l2)}, "
                                              f"l2={_num(l1)}: the lengths are swapped")
            return robots
        values = _numbers_in(robot)
        for name, value in (("l1", l1), ("l2", l2)):
            if not any(math.isclose(v, value, rel_tol=1e-12) for v in values):
                report.add("constructor", FAILED,
                           f"{_name(cls)}({_num(l1)}, {_num(l2)}) keeps no attribute equal to {name} = {_num(value)}: "
                           f"store the lengths, e.g. self.{name} = {name}")
                return robots
    if missing:
        report.add("constructor", PASSED, f"stores l1 and l2 (but has no method {', '.join(missing)})")
    else:
        report.add("constructor", PASSED, f"{_name(cls)}(l1, l2) stores the lengths for {len(LENGTHS)} pairs (l1, l2)")
    return robots


def _numbers_in(obj):
    """The real numbers among an object's attributes (one level into sequences)."""
    found = []
    for value in getattr(obj, "__dict__", {}).values():
        for v in (value if isinstance(value, (list, tuple, np.ndarray)) else [value]):
            if isinstance(v, (int, float, np.floating, np.integer)) and not isinstance(v, bool):
                found.append(float(v))
    return found


def _name(cls):
    return getattr(cls, "__name__", type(cls).__name__)


def _method(robot, name, report):
    method = getattr(robot, name, None)
    if not callable(method):
        report.add(name, FAILED, f"the class has no method {name}(theta)")
        return None
    return method


def _check_method(robots, report, name, reference, convert, show, mistakes, more_causes=None):
    """Compare ``robot.<name>(theta)`` with ``reference(l1, l2, *theta)`` on every input.

    ``convert(value, tolerance)`` turns what came back into an array or a problem text;
    ``show(value, array)`` formats an answer as the student returned it. The first wrong answer
    is reported, with the usual mistake (from ``mistakes``, then ``more_causes``) that explains
    all of them, if one does.
    """
    answers, first = [], None
    for (l1, l2), robot in robots.items():
        method = _method(robot, name, report)
        if method is None:
            return
        tolerance = RELATIVE_TOLERANCE * (l1 + l2)
        for theta in CONFIGURATIONS:
            where = f"{name}({_theta(theta)}) with {_lengths(l1, l2)}"
            ok, value = _call(method, list(theta))
            answer, problem = convert(value, tolerance) if ok else (None, value)
            if problem:
                report.add(name, FAILED, f"{where} {problem}")
                return
            answers.append(((l1, l2, *theta), answer))
            expected = reference(l1, l2, *theta)
            if first is None and not np.allclose(answer, expected, rtol=0, atol=tolerance):
                first = f"{where} gave {show(value, answer)}, expected {show(value, expected)}"
    if first is None:
        report.add(name, PASSED, f"right for {len(answers)} inputs ({len(LENGTHS)} length pairs × "
                                 f"{len(CONFIGURATIONS)} joint values)")
        return
    tolerance = RELATIVE_TOLERANCE * 4
    cause = _diagnose(mistakes, answers, tolerance) or (more_causes(answers, tolerance) if more_causes else None)
    report.add(name, FAILED, first + (f" — it looks as if {cause}" if cause else ""))


def _check_fkm(robots, report):
    def show(value, t):
        return repr(DQ(list(t))) if _as_dq(value) is not None else _vector(t)

    _check_method(robots, report, "fkm", _fkm, _translation_of, show, _FKM_MISTAKES)


def _check_jacobian(robots, report):
    _check_method(robots, report, "translation_jacobian", _jacobian, lambda value, tolerance: _jacobian_of(value),
                  lambda value, J: _matrix(J), _JACOBIAN_MISTAKES, _sign_slip)


def _jacobian_of(value):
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
        return None, f"returned {_matrix(J)}, which is not finite"
    return J, None


def _check_plot(robots, report):
    l1, l2 = LENGTHS[0]
    plot = _method(robots[l1, l2], "plot", report)
    if plot is None:
        return
    for theta in CONFIGURATIONS[:2]:
        where = f"plot({_theta(theta)}) with {_lengths(l1, l2)}"
        with _new_figures() as before:
            ok, value = _call(plot, list(theta))
            points = _drawn_points(value, before) if ok else None
        if not ok:
            report.add("plot", FAILED, f"{where} {value}")
            return
        if points is None:
            report.add("plot", FAILED, f"{where} drew nothing: no matplotlib figure and no axes returned")
            return
        p = TwoDofPlanarRobot(l1, l2).joint_positions(list(theta))
        for name, point in (("elbow (joint 2)", p[1, :2]), ("end effector", p[2, :2])):
            if not len(points) or np.min(np.linalg.norm(points - point, axis=1)) > 1e-6:
                report.add("plot", FAILED, f"{where} drew no point at the {name} {_vector(point)}")
                return
    report.add("plot", PASSED, "draws the base, the elbow and the end effector where fkm puts them")


@contextlib.contextmanager
def _new_figures():
    """Collect the matplotlib figures a call opens (closed afterwards, so the check shows none).

    Yields the numbers of the figures open before. Uses pyplot only if it is already loaded:
    this module never imports matplotlib itself (drawing.py is the only module that does).
    ``plt.show()`` is silenced during the call so that the figure stays to be inspected.
    """
    plt = sys.modules.get("matplotlib.pyplot")
    before = set(plt.get_fignums()) if plt else set()
    show = plt.show if plt else None
    if plt:
        plt.show = lambda *args, **kwargs: None
    try:
        yield before
    finally:
        if plt:
            plt.show = show
        plt = sys.modules.get("matplotlib.pyplot")
        if plt:
            for number in sorted(set(plt.get_fignums()) - before):
                plt.close(number)


def _drawn_points(returned, before):
    """xy points of every line and scatter in the returned axes or the new figures, (k, 2)."""
    plt = sys.modules.get("matplotlib.pyplot")
    axes = []
    if hasattr(returned, "get_lines"):
        axes.append(returned)
    if plt:
        for number in sorted(set(plt.get_fignums()) - before):
            axes.extend(plt.figure(number).axes)
    if not axes:
        return None
    points = [np.zeros((0, 2))]
    for ax in axes:
        for line in ax.get_lines():
            points.append(np.asarray(line.get_xydata(), dtype=float).reshape(-1, 2))
        for collection in ax.collections:
            points.append(np.asarray(collection.get_offsets(), dtype=float).reshape(-1, 2))
    return np.concatenate(points)


def two_dof_planar_robot_report(cls) -> CheckReport:
    """Check a student's 2-DoF planar robot class against dqlesson's; returns the report.

    Rows: ``constructor``, ``fkm``, ``translation_jacobian``, ``plot``. ``cls`` is the class
    (an instance is accepted too and its class used).
    """
    report = CheckReport(f"Checking {_name(cls)}")
    if not isinstance(cls, type):
        cls = type(cls)
    robots = _construct(cls, report)
    parts = ("fkm", "translation_jacobian", "plot")
    if robots is None:
        for part in parts:
            report.add(part, NOT_TESTED, "needs a constructor that runs")
        return report
    _check_fkm(robots, report)
    _check_jacobian(robots, report)
    _check_plot(robots, report)
    return report


def check_two_dof_planar_robot(cls) -> bool:
    """Show the report of :func:`two_dof_planar_robot_report` and return whether all passed."""
    report = two_dof_planar_robot_report(cls)
    _show(report)
    return report.passed


# ---------------------------------------------------------------------- part 2: the controller
def _lengths_of(robot, l1, l2):
    if l1 is not None or l2 is not None:
        return (l1 if l1 is not None else 1.0), (l2 if l2 is not None else 1.0), None
    if isinstance(robot, type) or robot is None:
        return 1.0, 1.0, None          # the homework's robot
    lengths = getattr(robot, "lengths", None)
    if lengths is not None and len(lengths) == 2:
        return float(lengths[0]), float(lengths[1]), None
    try:
        return float(robot.l1), float(robot.l2), None
    except (AttributeError, TypeError, ValueError):
        return None, None, (f"cannot tell the link lengths of {type(robot).__name__}: it has no numeric l1 and l2; "
                            f"pass them, e.g. check_position_control(robot, theta_history, l1=1, l2=1)")


def _history(result):
    """``(history (N, 2) or None, final (2,), trajectory or None, problem or None)``."""
    if hasattr(result, "theta") and hasattr(result, "final_theta"):
        theta = np.asarray(result.theta, dtype=float)
        if theta.ndim != 2 or theta.shape[1] != 2:
            return None, None, None, f"the trajectory is of a {theta.shape[-1]}-joint robot; expected 2 joints"
        history = np.vstack([theta, np.asarray(result.final_theta, dtype=float)])
        return history, history[-1], result, None
    try:
        history = np.asarray(result, dtype=float)
    except (TypeError, ValueError):
        return None, None, None, (f"expected a Trajectory or the θ history (an array of shape (N, 2), θ(0) "
                                  f"first), got {type(result).__name__}")
    if history.shape == (2,):
        return None, history, None, None
    if history.ndim == 2 and history.shape[0] == 2 and history.shape[1] != 2:
        return None, None, None, f"got shape {history.shape}: transposed? expected (N, 2), one row per step"
    if history.ndim != 2 or history.shape[1] != 2 or len(history) == 0:
        return None, None, None, f"got shape {history.shape}; expected the θ history of shape (N, 2), θ(0) first"
    return history, history[-1], None, None


def _target(td):
    if isinstance(td, DQ):
        return np.asarray(td.vec3(), dtype=float)
    td = np.asarray(td, dtype=float).ravel()
    return np.append(td, 0.0) if td.size == 2 else td


def _angle_gap(a, b):
    """Largest joint difference, modulo 2π (θ and θ + 2π are the same posture)."""
    d = (np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi
    return float(np.max(np.abs(d)))


def position_control_report(robot, result, td=2 * j_, theta0=(0.0, math.pi / 2), *, tolerance=1e-3,
                            l1=None, l2=None) -> CheckReport:
    r"""Check a position-control run of the 2-DoF robot; returns the report.

    Parameters
    ----------
    robot : the student's class or robot, or a dqlesson robot — only its lengths are used
        (``l1``/``l2`` attributes, or ``lengths``; a class means the homework's l1 = l2 = 1).
        ``l1=``, ``l2=`` override them. The judge is dqlesson's FKM, never the student's.
    result : a dqlesson :class:`~dqlesson.control.Trajectory`, or the joint values the
        student's loop visited, shape (N, 2) with θ(0) first and the final θ last (a list of
        pairs works), or just the final θ (2,) — then the start cannot be checked.
    td : the task's target, a pure quaternion or 3 (or 2) numbers [m]; the homework's 2ĵ.
    theta0 : the task's start [rad]; the homework's (0, π/2).
    tolerance : how close [m] the end effector must end to t_d (or, for a target out of
        reach, to the nearest point the arm can reach).

    Rows: ``run`` (what was given), ``start``, ``target`` (wrong target, or out of reach),
    ``finite`` (did not diverge), ``reached`` (within ``tolerance``; else stalled, still
    moving, or no steps), and ``converged`` for a Trajectory (its stopping rule was met).
    """
    report = CheckReport("Checking the position-control run")
    l1, l2, problem = _lengths_of(robot, l1, l2)
    history, final, trajectory, shape_problem = _history(result)
    td = _target(td)
    if problem or shape_problem:
        report.add("run", FAILED, problem or shape_problem)
        return report
    reference = TwoDofPlanarRobot(l1, l2)
    steps = (f"{len(history) - 1} step(s)" if history is not None else "only the final θ given")
    report.add("run", NOTE, f"{steps}; judged with dqlesson's TwoDofPlanarRobot({_num(l1)}, {_num(l2)})")

    # start
    theta0 = np.asarray(theta0, dtype=float)
    if history is None:
        report.add("start", NOTE, "not checked: pass the whole θ history (θ(0) first) to check the start")
    elif not np.all(np.isfinite(history[0])) or _angle_gap(history[0], theta0) > 1e-6:
        report.add("start", FAILED, f"started at θ = {_theta(history[0])}, expected θ(0) = {_theta(theta0)}")
    else:
        report.add("start", PASSED, f"θ(0) = {_theta(history[0])}")

    # target
    nearest = reference.nearest_reachable_point(td)
    gap = float(np.linalg.norm(td - nearest))
    aimed = getattr(trajectory, "td", None) if trajectory is not None else None
    if aimed is not None and not np.allclose(aimed, td, rtol=0, atol=1e-9):
        report.add("target", FAILED, f"the run aimed at td = {_vector(aimed)}, but the task's target is t_d = {_vector(td)}")
    elif gap > tolerance:
        rho = math.hypot(td[0], td[1])
        why = (f"|t_d| = {_num(rho)} m > l1 + l2 = {_num(l1 + l2)} m" if rho > l1 + l2 else
               f"|t_d| = {_num(rho)} m < |l1 - l2| = {_num(abs(l1 - l2))} m" if rho < abs(l1 - l2) else
               f"t_z = {_num(td[2])} m: the arm moves in the plane z = 0")
        report.add("target", NOTE, f"t_d = {_vector(td)} is out of reach ({why}); the best a controller can do "
                                   f"is the nearest point {_vector(nearest)}, {_num(gap)} m away")
    else:
        report.add("target", PASSED, f"t_d = {_vector(td)} is reachable")

    # divergence
    values = history if history is not None else final[None, :]
    bad = np.nonzero(~np.all(np.isfinite(values), axis=1))[0]
    if bad.size:
        report.add("finite", FAILED, f"θ is not finite from step {bad[0]} on ({_theta(values[bad[0]])}): the run diverged")
        report.add("reached", NOT_TESTED, "needs finite joint values")
        return report
    t_final = reference.kinematics.fkm(final)
    distance = float(np.linalg.norm(t_final - td))
    if history is not None:
        start_distance = float(np.linalg.norm(reference.kinematics.fkm(history[0]) - td))
        if distance > start_distance + tolerance:
            report.add("finite", FAILED, f"diverged: ended {_num(distance)} m from t_d, farther than at the start "
                                         f"({_num(start_distance)} m)")
        else:
            report.add("finite", PASSED, "θ stays finite and the error does not grow")
    else:
        report.add("finite", PASSED, "the final θ is finite")

    # reached
    where = f"ended at t = {_vector(t_final)}, {_num(distance)} m from t_d"
    if distance <= gap + tolerance:
        report.add("reached", PASSED, f"{where} (tolerance {_num(tolerance)} m)")
    elif history is not None and len(history) == 1:
        report.add("reached", FAILED, f"the loop made no steps: the history holds only θ(0), so the end effector "
                                      f"stays at {_vector(t_final)}, {_num(distance)} m from t_d")
    elif history is not None:
        last_move = float(np.linalg.norm(t_final - reference.kinematics.fkm(history[-2])))
        if last_move < 1e-3 * tolerance:
            report.add("reached", FAILED, f"{where}: the run stalled there (the last step moved it "
                                          f"{_num(last_move)} m) — converged to a wrong point? Check the target "
                                          f"and the sign of the error")
        else:
            report.add("reached", FAILED, f"{where}: never converged — still moving {_num(last_move)} m per step "
                                          f"when the run ended after {len(history) - 1} steps")
    else:
        report.add("reached", FAILED, f"{where} (tolerance {_num(tolerance)} m)")

    if trajectory is not None:
        if getattr(trajectory, "converged", True):
            report.add("converged", PASSED, f"the stopping rule was met after {trajectory.iterations} iterations")
        else:
            report.add("converged", FAILED, f"the stopping rule was never met: the run gave up after "
                                            f"{trajectory.iterations} iterations (converged=False)")
    return report


def check_position_control(robot, result, td=2 * j_, theta0=(0.0, math.pi / 2), *, tolerance=1e-3,
                           l1=None, l2=None) -> bool:
    """Show the report of :func:`position_control_report` and return whether all passed."""
    report = position_control_report(robot, result, td, theta0, tolerance=tolerance, l1=l1, l2=l2)
    _show(report)
    return report.passed
