r"""Part 2 of the homework: a position-control run of the 2-DoF robot, judged by its joint values.

:func:`position_control_report` takes the run (a dqlesson
:class:`~dqlesson.control.Trajectory`, the θ history of the student's own loop, or only the
final θ) and judges it with dqlesson's :class:`~dqlesson.robots.TwoDofPlanarRobot` of the
student's link lengths: the start, the target, whether θ stays finite, whether the end
effector ends at t_d (or at the nearest point the arm can reach), and for a Trajectory whether
its stopping rule was met. The student's fkm is never used. The task's numbers are the
lesson's: :data:`~dqlesson.lesson.HOMEWORK_THETA0`, :data:`~dqlesson.lesson.HOMEWORK_TD`,
:data:`~dqlesson.lesson.HOMEWORK_LENGTHS`.
"""
from __future__ import annotations

import math

import numpy as np

from .. import lesson
from ..dq import DQ, vec3
from ..robots import TwoDofPlanarRobot
from .report import FAILED, NOT_TESTED, NOTE, PASSED, CheckReport, number_text, show, theta_text, vector_text

__all__ = ["position_control_report", "check_position_control"]

#: How close [m] the end effector must end to t_d, unless the caller says otherwise.
TOLERANCE = 1e-3
#: How far [rad] θ(0) may be from the task's start (modulo 2π).
START_TOLERANCE = 1e-6
#: How far [m] a Trajectory's own target may be from the task's.
TARGET_TOLERANCE = 1e-9
#: A run whose last step moved the end effector less than this fraction of the tolerance stalled.
STALL_FRACTION = 1e-3


def _lengths_of(robot, l1, l2):
    """The link lengths to judge with: ``(l1, l2, None)`` or ``(None, None, what is wrong)``.

    Parameters
    ----------
    robot : object
        The student's class or robot, or a dqlesson robot. A class (or None) means the
        homework's :data:`~dqlesson.lesson.HOMEWORK_LENGTHS`; a robot gives its ``lengths``
        (two of them) or its ``l1`` and ``l2``.
    l1, l2 : float or None
        Given lengths, which win over the robot's (one given: the other is the homework's).
    """
    homework_l1, homework_l2 = lesson.HOMEWORK_LENGTHS
    if l1 is not None or l2 is not None:
        return (l1 if l1 is not None else homework_l1), (l2 if l2 is not None else homework_l2), None
    if isinstance(robot, type) or robot is None:
        return homework_l1, homework_l2, None
    lengths = getattr(robot, "lengths", None)
    if lengths is not None and len(lengths) == 2:
        return float(lengths[0]), float(lengths[1]), None
    try:
        return float(robot.l1), float(robot.l2), None
    except (AttributeError, TypeError, ValueError):
        return None, None, (f"cannot tell the link lengths of {type(robot).__name__}: it has no numeric l1 and l2; "
                            f"pass them, e.g. check_position_control(robot, theta_history, l1=1, l2=1)")


def _history(result):
    """The joint values of a run.

    Parameters
    ----------
    result : object
        A Trajectory (anything with ``theta`` and ``final_theta``), a θ history (N, 2) or a
        final θ (2,).

    Returns
    -------
    tuple
        ``(history (N, 2) or None, final θ (2,), the Trajectory or None, None)``, or
        ``(None, None, None, what is wrong)``.
    """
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
    """The target as 3 floats [m], from a pure quaternion or 3 (or 2: z = 0) numbers."""
    if isinstance(td, DQ):
        return np.asarray(td.vec3(), dtype=float)
    td = np.asarray(td, dtype=float).ravel()
    return np.append(td, 0.0) if td.size == 2 else td


def _angle_gap(a, b):
    """Largest joint difference, modulo 2π (θ and θ + 2π are the same posture)."""
    d = (np.asarray(a) - np.asarray(b) + math.pi) % (2 * math.pi) - math.pi
    return float(np.max(np.abs(d)))


def position_control_report(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, *,
                            tolerance=TOLERANCE, l1=None, l2=None) -> CheckReport:
    r"""Check a position-control run of the 2-DoF robot.

    Parameters
    ----------
    robot : the student's class or robot, or a dqlesson robot — only its lengths are used
        (``l1``/``l2`` attributes, or ``lengths``; a class means the homework's
        :data:`~dqlesson.lesson.HOMEWORK_LENGTHS`, l1 = l2 = 1 m). ``l1=``, ``l2=`` override
        them. The judge is dqlesson's FKM, never the student's.
    result : a dqlesson :class:`~dqlesson.control.Trajectory`, or the joint values the
        student's loop visited, shape (N, 2) with θ(0) first and the final θ last (a list of
        pairs works), or just the final θ (2,) — then the start cannot be checked.
    td : the task's target, a pure quaternion or 3 (or 2) numbers [m]; the homework's
        :data:`~dqlesson.lesson.HOMEWORK_TD`, 2ĵ.
    theta0 : the task's start [rad]; the homework's :data:`~dqlesson.lesson.HOMEWORK_THETA0`,
        (0, π/2).
    tolerance : how close [m] the end effector must end to t_d (or, for a target out of
        reach, to the nearest point the arm can reach).

    Returns
    -------
    CheckReport
        Rows ``run`` (what was given), ``start``, ``target`` (wrong target, or out of reach),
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

    def position(theta):
        return vec3(reference.fkm(list(theta)))

    steps = (f"{len(history) - 1} step(s)" if history is not None else "only the final θ given")
    report.add("run", NOTE, f"{steps}; judged with dqlesson's TwoDofPlanarRobot({number_text(l1)}, {number_text(l2)})")

    # start
    theta0 = np.asarray(theta0, dtype=float)
    if history is None:
        report.add("start", NOTE, "not checked: pass the whole θ history (θ(0) first) to check the start")
    elif not np.all(np.isfinite(history[0])) or _angle_gap(history[0], theta0) > START_TOLERANCE:
        report.add("start", FAILED, f"started at θ = {theta_text(history[0])}, expected θ(0) = {theta_text(theta0)}")
    else:
        report.add("start", PASSED, f"θ(0) = {theta_text(history[0])}")

    # target
    nearest = reference.nearest_reachable_point(td)
    gap = float(np.linalg.norm(td - nearest))
    aimed = getattr(trajectory, "td", None)
    if aimed is not None and not np.allclose(aimed, td, rtol=0, atol=TARGET_TOLERANCE):
        report.add("target", FAILED, f"the run aimed at td = {vector_text(aimed)}, but the task's target is "
                                     f"t_d = {vector_text(td)}")
    elif gap > tolerance:
        rho = math.hypot(td[0], td[1])
        why = (f"|t_d| = {number_text(rho)} m > l1 + l2 = {number_text(l1 + l2)} m" if rho > l1 + l2 else
               f"|t_d| = {number_text(rho)} m < |l1 - l2| = {number_text(abs(l1 - l2))} m" if rho < abs(l1 - l2) else
               f"t_z = {number_text(td[2])} m: the arm moves in the plane z = 0")
        report.add("target", NOTE, f"t_d = {vector_text(td)} is out of reach ({why}); the best a controller can do "
                                   f"is the nearest point {vector_text(nearest)}, {number_text(gap)} m away")
    else:
        report.add("target", PASSED, f"t_d = {vector_text(td)} is reachable")

    # divergence
    values = history if history is not None else final[None, :]
    bad = np.nonzero(~np.all(np.isfinite(values), axis=1))[0]
    if bad.size:
        report.add("finite", FAILED, f"θ is not finite from step {bad[0]} on ({theta_text(values[bad[0]])}): "
                                     f"the run diverged")
        report.add("reached", NOT_TESTED, "needs finite joint values")
        return report
    t_final = position(final)
    distance = float(np.linalg.norm(t_final - td))
    if history is not None:
        start_distance = float(np.linalg.norm(position(history[0]) - td))
        if distance > start_distance + tolerance:
            report.add("finite", FAILED, f"diverged: ended {number_text(distance)} m from t_d, farther than at the "
                                         f"start ({number_text(start_distance)} m)")
        else:
            report.add("finite", PASSED, "θ stays finite and the error does not grow")
    else:
        report.add("finite", PASSED, "the final θ is finite")

    # reached
    where = f"ended at t = {vector_text(t_final)}, {number_text(distance)} m from t_d"
    if distance <= gap + tolerance:
        report.add("reached", PASSED, f"{where} (tolerance {number_text(tolerance)} m)")
    elif history is not None and len(history) == 1:
        report.add("reached", FAILED, f"the loop made no steps: the history holds only θ(0), so the end effector "
                                      f"stays at {vector_text(t_final)}, {number_text(distance)} m from t_d")
    elif history is not None:
        last_move = float(np.linalg.norm(t_final - position(history[-2])))
        if last_move < STALL_FRACTION * tolerance:
            report.add("reached", FAILED, f"{where}: the run stalled there (the last step moved it "
                                          f"{number_text(last_move)} m) — converged to a wrong point? Check the "
                                          f"target and the sign of the error")
        else:
            report.add("reached", FAILED, f"{where}: never converged — still moving {number_text(last_move)} m per "
                                          f"step when the run ended after {len(history) - 1} steps")
    else:
        report.add("reached", FAILED, f"{where} (tolerance {number_text(tolerance)} m)")

    if trajectory is not None:
        if getattr(trajectory, "converged", True):
            report.add("converged", PASSED, f"the stopping rule was met after {trajectory.iterations} iterations")
        else:
            report.add("converged", FAILED, f"the stopping rule was never met: the run gave up after "
                                            f"{trajectory.iterations} iterations (converged=False)")
    return report


def check_position_control(robot, result, td=lesson.HOMEWORK_TD, theta0=lesson.HOMEWORK_THETA0, *,
                           tolerance=TOLERANCE, l1=None, l2=None) -> bool:
    """Show the report of :func:`position_control_report` and return whether all passed.

    Parameters
    ----------
    robot, result, td, theta0, tolerance, l1, l2
        As for :func:`position_control_report`.

    Returns
    -------
    bool
        True when no row failed. The report is shown as a table in a notebook and printed
        elsewhere.
    """
    report = position_control_report(robot, result, td, theta0, tolerance=tolerance, l1=l1, l2=l2)
    show(report)
    return report.passed
