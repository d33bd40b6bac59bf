r"""Part 1 of the homework: the student's 2-DoF planar robot class, method by method.

:func:`class_report` builds the student's robot with each pair of
:data:`LENGTH_PAIRS` (from a class, a function that returns a robot, or an instance's class),
checks that the robot keeps its lengths (as attributes, or as its own fkm tells them), compares
``fkm`` and ``translation_jacobian`` with dqlesson's :class:`~dqlesson.planar.TwoDofPlanarRobot`
on every joint value of :func:`inputs`, and looks in what ``plot`` draws for the two links —
base → elbow → end effector — inside axes that hold the whole reach. Answers are compared as
values (any container, shape or number type; see :mod:`~dqlesson.homework.values`) within
:data:`FKM_TOLERANCE` and :data:`JACOBIAN_TOLERANCE`. A wrong method is reported with the first
input that exposed it and, when one usual mistake of :mod:`~dqlesson.homework.part1.mistakes`
explains all its answers, that mistake and its fix. dqlesson's own robot class (or methods
inherited from it), and a subclass of it, are refused: the check judges the student's work.

Every question the check asks is in :func:`inputs` (``seed=None``: the fixed inputs a
notebook shows; an integer: the random joint values drawn from it), so a grader can ask the
same questions elsewhere and judge the recorded answers: the report is a function of the seed
and of the answers alone.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ...lessons import part1 as lesson
from ..fault import fault_row
from ..series import problem_status
from ..report import FAILED, NOT_TESTED, PASSED, CheckReport, lengths_text, number_text, theta_text, vector_text
from ..values import (LENGTH_POSTURES, jacobian_of, lengths_from_translations, number_of, read_translation,
                      stored_lengths)
from . import mistakes

__all__ = ["REFERENCES", "LENGTH_PAIRS", "CONFIGURATIONS", "TARGET_POSTURE", "PLOTS", "FKM_TOLERANCE", "JACOBIAN_TOLERANCE",
           "Inputs", "inputs", "class_report"]

#: The modules whose results are refused as the student's answer, by origin (homework.origin):
#: dqlesson's robots (fkm, Jacobian, plot of the 2-DoF robot), its kinematics (the compiled FKM),
#: its controllers and their runs, the batched runs and the maps. The algebra (``dqlesson.dq``),
#: ``symbolic``, ``lessons`` and the checks are the student's to use. A class derived from one of
#: their classes is refused too: its methods may call dqlesson's (``super()``).
REFERENCES = ("dqlesson.planar", "dqlesson.kinematics", "dqlesson.control", "dqlesson.control_batch",
              "dqlesson.control_core", "dqlesson.explorations", "dqlesson.robotics", "dqlesson.bench",
              "dqlesson.homework.references")

#: Link lengths the class is tried with: (l1, l2) in metres. The first pair is the one the
#: messages name first, so it is the most telling (l1 != l2); the second has l2 > l1.
LENGTH_PAIRS = ((1.0, 0.5), (0.7, 1.3), (1.0, 1.0))

#: The posture that reaches the homework's target 2ĵ: at full stretch (l1 + l2 = 2), so straight
#: (θ2 = 0), pointing along ĵ.
TARGET_POSTURE = (math.atan2(lesson.HOMEWORK_TD[1], lesson.HOMEWORK_TD[0]), 0.0)
#: The joint values the check always asks (rad): the lesson's example, the homework's start, its
#: target posture and the two straight postures that, with the start, tell the lengths
#: (:data:`~dqlesson.homework.values.LENGTH_POSTURES`).
FIXED_CONFIGURATIONS = ((0.3, -1.2), lesson.HOMEWORK_THETA0, TARGET_POSTURE, *LENGTH_POSTURES[1:])
#: How many random joint values are asked besides the fixed ones; ``seed=None`` draws them from this seed.
RANDOM_CONFIGURATIONS, DEFAULT_SEED = 4, 2024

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
#: How near a stored length must be to the given one (relative): as near as fkm's answers, so that
#: lengths kept as float32 pass.
LENGTH_MATCH = FKM_TOLERANCE

#: The methods the class must have.
METHODS = ("fkm", "translation_jacobian", "plot")


def _configurations(seed):
    rng = np.random.default_rng(DEFAULT_SEED if seed is None else seed)
    drawn = rng.uniform(-math.pi, math.pi, size=(RANDOM_CONFIGURATIONS, 2))
    return (*FIXED_CONFIGURATIONS[:2], *(tuple(round(float(v), 4) for v in row) for row in drawn),
            *FIXED_CONFIGURATIONS[2:])


#: The joint values of ``seed=None`` (rad): the lesson's example and the homework's start first,
#: then the random ones, then the target posture and the straight postures.
CONFIGURATIONS = _configurations(None)
#: Where ``plot`` is tried: ((l1, l2), θ) — the lesson's example, then the homework's start and its
#: target posture with l2 > l1, so that limits taken from l1 alone cut the arm off.
PLOTS = ((LENGTH_PAIRS[0], CONFIGURATIONS[0]), (LENGTH_PAIRS[1], lesson.HOMEWORK_THETA0),
         (LENGTH_PAIRS[1], TARGET_POSTURE))


@dataclasses.dataclass(frozen=True)
class Inputs:
    """Every question the check asks the student's robot.

    Besides these calls the check reads each robot's attributes ``l1``, ``l2`` (or ``lengths``),
    else the numbers it keeps; the plot is read as its lines, markers and axes limits
    (``tests/test_homework_robot_class.py`` replays a class from such a record and gets the
    same report).

    Attributes
    ----------
    lengths : tuple of (l1, l2)
        The robot is built as ``cls(l1, l2)`` with each pair.
    configurations : tuple of (θ1, θ2)
        ``fkm`` and ``translation_jacobian`` are asked at each, for every pair of lengths.
    plots : tuple of ((l1, l2), (θ1, θ2))
        ``plot(θ)`` is asked of the robot with these lengths.
    """

    lengths: tuple
    configurations: tuple
    plots: tuple


def _check_seed(seed):
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0):
        raise ValueError(f"seed must be None (the fixed inputs) or an integer >= 0, got {seed!r}")


def inputs(seed=None) -> Inputs:
    """The questions :func:`class_report` asks for ``seed``.

    Parameters
    ----------
    seed : int >= 0 or None
        None: the fixed inputs (:data:`CONFIGURATIONS`). An integer: the random joint values are
        drawn from ``numpy.random.default_rng(seed)``; the fixed postures stay.

    Returns
    -------
    Inputs

    >>> inputs().configurations == CONFIGURATIONS, inputs(7).configurations[:2] == CONFIGURATIONS[:2]
    (True, True)
    >>> inputs(7) == inputs(7), inputs(7) == inputs(8)
    (True, False)
    """
    _check_seed(seed)
    return Inputs(LENGTH_PAIRS, _configurations(seed), PLOTS)


# ---------------------------------------------------------------------- calling the robot
class _Answers:
    """Each method's recorded answer at each input, read once (``(answer, problem)``)."""

    def __init__(self, robots):
        self.robots, self._memo = robots, {}

    def get(self, spec, lengths, theta):
        key = (spec.name, lengths, theta)
        if key not in self._memo:
            ok, value = self.robots[lengths].answer(spec.name, theta)
            expected = spec.reference(*lengths, *theta)
            answer, problem = spec.read(value, spec.tolerance * sum(lengths), expected) if ok else (None, value)
            self._memo[key] = (None if answer is None else np.array(answer, dtype=float), problem)   # a copy: a
        return self._memo[key]                                          # method may fill one array each call


# ---------------------------------------------------------------------- the constructor
def _numbers_in(robot):
    """The real numbers a recorded robot keeps anywhere a user would put them (its ``__dict__``, slots
    and lengths, one level into containers)."""
    values = list(vars(robot.attributes).values())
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


def _build(recorded, report):
    """``{(l1, l2): robot}`` for every pair of :data:`LENGTH_PAIRS`, or None after a failed row ``constructor``."""
    robots, name, instance = {}, recorded.name, recorded.instance
    for l1, l2 in LENGTH_PAIRS:
        robot, problem = recorded.built((l1, l2))
        made = f"{name}({number_text(l1)}, {number_text(l2)})"
        if problem:
            hint = (": pass the class (or the function) that builds your robot, e.g. "
                    "check_two_dof_planar_robot(TwoDofPlanarRobot)") if instance else ""
            report.add("constructor", FAILED, f"{'your robot is a ' + name + ' and ' if instance else ''}"
                                              f"{made} {problem}{hint}")
            return None
        robots[l1, l2] = robot
    return robots


def _lengths_of(robot, lengths, answers):
    """``(a, b, how)``: the lengths a robot keeps as attributes, or that its own fkm tells; or None."""
    stored = stored_lengths(robot.attributes)
    if stored is not None:
        return stored
    told = [answers.get(FKM, lengths, theta)[0] for theta in LENGTH_POSTURES]
    if any(t is None for t in told):
        return None
    found = lengths_from_translations(*told, tolerance=FKM_TOLERANCE)
    return None if found is None else (*found, "(as your fkm tells)")


def _construct(recorded, report):
    """The robots built and the lengths they keep (the row ``constructor``)."""
    name = recorded.name
    robots = _build(recorded, report)
    if robots is None:
        return None, None
    answers = _Answers(robots)
    pending, sources = None, set()
    for (l1, l2), robot in robots.items():
        made = f"{name}({number_text(l1)}, {number_text(l2)})"
        kept = _lengths_of(robot, (l1, l2), answers)
        if kept is not None:
            a, b, how = kept
            if how.startswith("("):                 # told by fkm: proof when right, the fkm row's fault when not
                if _same(a, l1) and _same(b, l2):
                    sources.add("fkm")
                    continue
            elif _same(a, l2) and _same(b, l1) and l1 != l2:
                report.add("constructor", FAILED, f"{made} keeps {how} = {number_text(a)}, {number_text(b)}: "
                                                  f"swapped — store self.l1 = l1, self.l2 = l2")
                return _Built(robots, None), answers
            elif not (_same(a, l1) and _same(b, l2)):
                report.add("constructor", FAILED, f"{made} keeps {how} = {number_text(a)}, {number_text(b)}; "
                                                  f"expected {number_text(l1)}, {number_text(l2)}")
                return _Built(robots, None), answers
            else:
                sources.add("attributes")
                continue
        sources.add("attributes")
        values = _numbers_in(robot)
        for label, value in (("l1", l1), ("l2", l2)):
            if pending is None and not any(_same(v, value) for v in values):
                pending = (f"{made} keeps no attribute equal to {label} = {number_text(value)}: store the lengths, "
                           f"e.g. self.{label} = {label}")
    how = "as your fkm tells" if sources == {"fkm"} else "as its attributes"
    report.add("constructor", PASSED, f"{name}(l1, l2) keeps the lengths ({how}) for {len(LENGTH_PAIRS)} pairs (l1, l2)")
    return _Built(robots, pending), answers


def _settle_constructor(report, built):
    """A constructor whose lengths nothing shows fails, unless fkm and the Jacobian prove them kept."""
    if built.pending is None:
        return
    methods_right = report.status("fkm") == PASSED and report.status("translation_jacobian") == PASSED
    index = next(i for i, row in enumerate(report.rows) if row[0] == "constructor")
    if not methods_right:
        report.rows[index] = ("constructor", FAILED, built.pending)


# ---------------------------------------------------------------------- fkm and the Jacobian
def _method(robot, name, report):
    """Whether the robot has a method ``name`` of the student's; else False after a failed row ``name``
    (missing, or dqlesson's own)."""
    if name not in robot.methods:
        report.add(name, FAILED, f"the class has no method {name}(theta)")
        return False
    origin = robot.methods[name]
    if origin:
        report.add(name, FAILED, f"{name} is dqlesson's own (from {origin}), not written by you: "
                                 f"write {name} in your class")
        return False
    return True


def _worst_entry(answer, expected):
    gap = np.abs(np.asarray(answer) - np.asarray(expected))
    index = np.unravel_index(int(np.argmax(gap)), gap.shape)
    where = f"J[{index[0]}, {index[1]}]" if gap.ndim == 2 else "xyz"[index[0]]
    return float(gap[index]), where, index


@dataclasses.dataclass(frozen=True)
class _MethodSpec:
    name: str
    reference: object       # (l1, l2, θ1, θ2) -> the right answer
    read: object            # (value, tolerance, expected) -> (array, None) or (None, problem)
    mistakes: tuple
    tolerance: float        # relative to the reach
    nearly: str             # the hint for answers that are nearly right
    more_causes: object = None


def _gave(answer, expected, gap, entry, index, reach):
    """``gave …, expected …``: the vector for fkm, the worst entry for a Jacobian."""
    if np.ndim(answer) == 2:
        given, wanted = number_text(answer[index]), number_text(expected[index])
        text = f"gave {entry} = {given}, expected {wanted}"
    else:
        given, wanted = vector_text(answer), vector_text(expected)
        text = f"gave {given}, expected {wanted}"
    if given == wanted:
        text += f" (they differ by {number_text(gap)}{'' if np.ndim(answer) == 2 else ' in ' + entry})"
    return text


def _check_method(built, answers, report, spec, configurations):
    """Compare ``robot.<name>(theta)`` with the reference on every input (the row ``spec.name``)."""
    seen, first, worst = [], None, 0.0
    for (l1, l2), robot in built.robots.items():
        if not _method(robot, spec.name, report):
            return
        for theta in configurations:
            where = f"{spec.name}({theta_text(theta)}) with {lengths_text(l1, l2)}"
            answer, problem = answers.get(spec, (l1, l2), theta)
            if problem:                         # a skeleton's NotImplementedError: not answered yet
                report.add(spec.name, problem_status(problem), f"{where} {problem}")
                return
            expected = spec.reference(l1, l2, *theta)
            seen.append(((l1, l2, *theta), answer))
            gap, entry, index = _worst_entry(answer, expected)
            worst = max(worst, gap / (l1 + l2))
            if first is None and gap > spec.tolerance * (l1 + l2):
                first = f"{where} {_gave(answer, expected, gap, entry, index, l1 + l2)}"
    if first is None:
        report.add(spec.name, PASSED, f"right for {len(seen)} inputs ({len(LENGTH_PAIRS)} length pairs × "
                                      f"{len(configurations)} joint values)")
        return

    def within(l1, l2):
        return 10 * spec.tolerance * (l1 + l2)

    cause = mistakes.diagnose(spec.mistakes, seen, within) or (spec.more_causes(seen, within)
                                                                if spec.more_causes else None)
    if cause:
        first += f" — {cause}"
    elif worst <= NEARLY:
        first += f" — nearly right: {spec.nearly}"
    report.add(spec.name, FAILED, first)


FKM = _MethodSpec("fkm", mistakes.right_fkm, lambda value, tolerance, expected: read_translation(value),
                  mistakes.FKM_MISTAKES, FKM_TOLERANCE, "π as 3.14? rounded lengths?")
JACOBIAN = _MethodSpec("translation_jacobian", mistakes.right_jacobian,
                       lambda value, tolerance, expected: jacobian_of(value, expected),
                       mistakes.JACOBIAN_MISTAKES, JACOBIAN_TOLERANCE,
                       "a numerical derivative? take h = 1e-6 rad or central differences",
                       mistakes.sign_slip)


# ---------------------------------------------------------------------- plot
def _plot_problem(drawing, base, elbow, tip, reach, tolerance):
    """What is wrong with a drawing of the robot (base, elbow, tip as xy), or None."""
    if drawing.empty and drawing.hidden:
        return ("closed its figure without showing it (saved to a file and closed, the notebook shows nothing): "
                "call plt.show() before plt.close(), or leave the figure open")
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
            return f"drew link 2 from the base: it starts at the elbow {vector_text(elbow)}, the end of link 1"
        return f"drew no line from the elbow {vector_text(elbow)} to the end effector {vector_text(tip)} (link 2)"
    advice = "set both axes to the reach plus a margin, e.g. plt.xlim(-1.2*(l1+l2), 1.2*(l1+l2))"
    for name, point in (("elbow", elbow), ("end effector", tip)):
        if not drawing.visible(point, tolerance):
            return f"cuts the {name} {vector_text(point)} off: {advice}"
    if not drawing.covers(reach, tolerance):
        (x0, x1), (y0, y1) = drawing.views[0]
        return (f"shows x {x0:.3g}…{x1:.3g}, y {y0:.3g}…{y1:.3g}, not the whole reach l1 + l2 = "
                f"{number_text(reach)}: {advice}")
    return None


def _check_plot(built, answers, report):
    """Look for link 1 (base → elbow) and link 2 (elbow → end effector), inside the reach, at :data:`PLOTS`."""
    for (l1, l2), theta in PLOTS:
        robot = built.robots[l1, l2]
        if not _method(robot, "plot", report):
            return
        where = f"plot({theta_text(theta)}) with {lengths_text(l1, l2)}"
        tolerance = PLOT_TOLERANCE * (l1 + l2)
        ok, value = robot.answer("plot", theta)
        base, elbow, tip = (p[:2] for p in mistakes.right_joint_positions(l1, l2, *theta))
        problem = _plot_problem(value, base, elbow, tip, l1 + l2, tolerance) if ok else value
        if problem is None:
            continue
        if report.status("fkm") != FAILED or problem_status(problem) == NOT_TESTED:
            report.add("plot", problem_status(problem), f"{where} {problem}")
        else:
            own, _ = answers.get(FKM, (l1, l2), theta)
            own = None if own is None else own[:2]
            if own is not None and ok and value.has_point(own, tolerance) and not value.has_point(tip, tolerance):
                report.add("plot", NOT_TESTED, f"{where} draws the end effector at {vector_text(own)}, where your "
                                               f"fkm puts it: fix fkm first")
            else:
                report.add("plot", NOT_TESTED, f"{where} is judged once fkm is right (plot may use it): fix fkm first")
        return
    report.add("plot", PASSED, f"draws link 1 from the base to the elbow and link 2 on to the end effector, "
                               f"with the whole reach in view, for {len(PLOTS)} postures")


# ---------------------------------------------------------------------- the check
def _refuse_dqlesson(recorded, report):
    name = recorded.name
    if recorded.base:
        module, base = recorded.base
        report.add("constructor", FAILED, f"{name} is a subclass of dqlesson's {base} (from {module}), so its "
                                          f"methods may be dqlesson's: write class {name}: with no base class "
                                          f"and methods of your own")
    else:
        report.add("constructor", FAILED, f"{name} here is dqlesson's own class (from {recorded.origin}), not the "
                                          f"one you wrote: define class {name} in a cell of your notebook (and do "
                                          f"not import it from dqlesson), then run the check again")
    for part in METHODS:
        report.add(part, NOT_TESTED, "needs your own class")


def _build_report(recorded, report, configurations):
    if recorded.origin or recorded.base:
        _refuse_dqlesson(recorded, report)
        return
    built, answers = _construct(recorded, report)
    if built is None:
        for part in METHODS:
            report.add(part, NOT_TESTED, "needs a constructor that runs")
        return
    _check_method(built, answers, report, FKM, configurations)
    _check_method(built, answers, report, JACOBIAN, configurations)
    _check_plot(built, answers, report)
    _settle_constructor(report, built)


def class_report(recorded, seed=None) -> CheckReport:
    """Check a student's 2-DoF planar robot class against dqlesson's, from what it answered in its kernel.

    Parameters
    ----------
    recorded : ~dqlesson.homework.part1.recorded.Recorded
        The student's class as the record keeps it (built as ``cls(l1, l2)``; a function that
        returns a robot, ``make_robot(l1, l2)``, is judged alike, and an instance stands for its class).
    seed : int >= 0 or None, optional
        None (the default): the fixed inputs. An integer: the random joint values are drawn
        from ``numpy.random.default_rng(seed)`` (see :func:`inputs`) — a grader's fresh draw.

    Returns
    -------
    CheckReport
        Rows ``constructor``, ``fkm``, ``translation_jacobian``, ``plot``; the methods are
        ``"not tested"`` if the constructor cannot be called. Never raises for the student's
        answers: a fault of the check itself becomes a row ``check``.

    Raises
    ------
    ValueError
        If ``seed`` is neither None nor an integer >= 0 (the caller's mistake, not the student's).
    """
    configurations = inputs(seed).configurations
    report = CheckReport(f"Checking {recorded.name}")
    with fault_row(report):
        _build_report(recorded, report, configurations)
    return report

