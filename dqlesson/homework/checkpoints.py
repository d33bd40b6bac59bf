r"""Checks of the lesson's short exercises (notebook 01), one call each, like the homework's.

Each ``check_*`` takes the student's answer, shows a one-row report (HTML in a notebook) and
returns ``True`` or ``False``. Answers are compared as values, never as representations: a
Python or numpy float, a sympy number or expression without free symbols, a list, a row or a
column all count as what they are worth.

Every exercise uses the same rule: an answer within :data:`RELATIVE_TOLERANCE` (0.5 %) of the
right value passes, so a value rounded to three digits does; one within :data:`CLOSE` (5 %) is
told that it is close and asked for more digits or the expression itself; a wrong answer gets
the known mistake that explains it, when one does (an angle in degrees is recognised for every
solution and either sign). An unanswered exercise (``None``) is neither right nor wrong: its
report says "not answered yet", in a neutral colour.

>>> import math
>>> check_other_ikm_branch(-math.acos(0.5), show_report=False)
True
>>> print(checkpoint_report("ikm", "the other branch", None, _other_branch_judge(0.5, 1.0)))
Checkpoint: the other branch: not answered yet (replace None by your answer and run the cell)
"""
from __future__ import annotations

import math
from typing import Callable, NamedTuple

import numpy as np

from ..lessons import part1 as lesson
from .exercise import CLOSE, RELATIVE_TOLERANCE, CheckpointReport, checkpoint_report, in_degrees, judge_value
from .report import matrix_text, number_text, show

__all__ = ["check_other_ikm_branch", "check_pinv_by_hand", "check_stable_range", "check_gain_limit",
           "check_final_error", "checkpoint_report", "CheckpointReport", "RELATIVE_TOLERANCE", "CLOSE",
           "EXERCISE_TX", "EXERCISE_TD", "Exercise", "check_number_exercise", "number_exercise_checker"]

#: The coordinate of Exercise 3.1 [m] (not the lesson's 0.02 m, whose other branch the IKM panel prints).
EXERCISE_TX = 0.5
#: The target of Exercise 7.1 [m] (outside the closed-loop panel's sliders, so it cannot be read off a run).
EXERCISE_TD = (2.4, -1.8, 0.0)

def _finish(report, show_report):
    if show_report:
        show(report)
    return report.passed


# ---------------------------------------------------------------------- section 3: the other IKM branch
def _other_branch_judge(tx, l1):
    principal = math.acos(tx / l1)
    other = -principal
    mirror = math.pi - principal                  # the mirror across the y axis: t_x flips
    radians = [(other, "the right joint value"), (principal, "the branch robot.ikm_tx already gives"),
               (mirror, "the mirror across the y axis"), (-mirror, "the mirror across the y axis")]

    def judge(value):
        if value.size != 1:
            return False, f"expected one joint value θ1 [rad], got {value.size} numbers"
        theta = float(value.ravel()[0])
        text = f"θ1 = {number_text(theta)} rad"
        mistakes = [(principal, "that is the branch robot.ikm_tx already gives (in [0, π]); the other one "
                                "is its mirror image across the x axis"),
                    (mirror, "that is the mirror across the y axis: it keeps t_y and flips t_x"),
                    (-mirror, "that is the mirror across the y axis, turned: it flips t_x (and t_y)")]
        ok, hint = judge_value(theta, other, f"{text}: l1 cos θ1 = {number_text(l1 * math.cos(theta))} m, "
                                             f"the other branch", mistakes, angle=True, degrees=False,
                               expression="the expression (e.g. with math.acos)")
        if ok or hint is not None:
            return ok, hint if ok else f"{text}: {hint}"
        degrees = next((name for angle, name in radians if in_degrees(theta, angle)), None)
        if degrees is not None:
            return False, (f"θ1 = {number_text(theta)}: read in degrees, that is {degrees}; the robot "
                           f"works in radians (math.radians converts)")
        return False, f"{text}: with it the tip is at t_x = l1 cos θ1 = {number_text(l1 * math.cos(theta))} m, " \
                      f"not {number_text(tx)} m"

    return judge


def check_other_ikm_branch(theta1, tx=EXERCISE_TX, l1=lesson.L1, *, show_report=True) -> bool:
    r"""The joint value other than ``robot.ikm_tx(tx)`` that puts the tip at :math:`t_x` = ``tx`` [m].

    Any angle of the same pose counts (θ and θ + 2πk are one posture).

    Parameters
    ----------
    theta1 : float or None
        The student's answer [rad]; ``None`` while not answered.
    tx, l1 : float
        The coordinate [m] and the link length [m].
    show_report : bool
        Show the report (HTML in a notebook).

    Returns
    -------
    bool
        True for a right answer.
    """
    report = checkpoint_report("ikm", f"the other joint value with t_x = {number_text(tx)} m", theta1,
                               _other_branch_judge(tx, l1))
    return _finish(report, show_report)


# ---------------------------------------------------------------------- section 5: J+ by hand
def check_pinv_by_hand(J_pinv, theta1=math.pi / 2, l1=2.0, *, show_report=True) -> bool:
    r"""The pseudo-inverse :math:`J_t^+ = J_t^T/(J_t^TJ_t) = J_t^T/l_1^2` of the 1-DoF robot at ``theta1``.

    A row (1×3), a flat list of three numbers or a column count alike (the values decide);
    the z entry must be there (0).

    Parameters
    ----------
    J_pinv : array-like or None
        The student's three entries; ``None`` while not answered.
    theta1, l1 : float
        The joint value [rad] and the link length [m] of the exercise.
    show_report : bool
        Show the report.

    Returns
    -------
    bool
        True for a right answer.
    """
    J = np.array([[-l1 * math.sin(theta1)], [l1 * math.cos(theta1)], [0.0]])
    expected = (J.T / l1 ** 2).ravel()

    def judge(value):
        flat = value.ravel()
        if flat.size != 3:
            return False, f"expected the three entries of J⁺ (a 1×3 row), got {flat.size} number(s)"
        mistakes = [(J.ravel(), "that is Jᵀ itself: divide it by JᵀJ = l1²"),
                    (J.ravel() / l1, "divided by l1 once: JᵀJ = l1², so divide by l1²"),
                    (-expected, "the sign is flipped: J⁺ = Jᵀ / l1², and Jᵀ = l1(−sin θ1, cos θ1, 0)")]
        ok, hint = judge_value(flat, expected, f"J⁺ = {matrix_text(expected[None, :])}: Jᵀ divided by JᵀJ = l1² = "
                                               f"{number_text(l1 ** 2)}", mistakes,
                               expression="the entries as fractions")
        if ok:
            return True, hint
        return False, f"gave {matrix_text(flat[None, :])}: {hint or 'J⁺ = Jᵀ/(JᵀJ): compute Jᵀ at this θ1 first'}"

    report = checkpoint_report("J_pinv", f"J⁺ by hand at θ1 = {number_text(theta1)} rad, l1 = {number_text(l1)} m",
                               J_pinv, judge)
    return _finish(report, show_report)


# ---------------------------------------------------------------------- section 8: the stable range of ητ
def check_stable_range(low, high, *, show_report=True) -> bool:
    r"""The open interval of :math:`\eta\tau` for which :math:`\tilde t_{k+1} = (1 - \eta\tau)\tilde t_k` converges.

    Parameters
    ----------
    low, high : float or None
        The student's interval ``(low, high)``; ``None`` while not answered.
    show_report : bool
        Show the report.

    Returns
    -------
    bool
        True for ``(0, 2)``.
    """
    def judge(value):
        if value.size != 2:
            return False, f"expected two numbers (low, high), got {value.size}"
        lo, hi = (float(v) for v in value.ravel())
        mistakes = [((0.0, 1.0), "(0, 1) is where the error shrinks without changing sign; for 1 < ητ < 2 it "
                                 "still shrinks, alternating its sign: |1 − ητ| < 1 is the condition")]
        ok, hint = judge_value([lo, hi], [0.0, 2.0], "0 < ητ < 2: then |1 − ητ| < 1 and the error shrinks every step",
                               mistakes, expression="the bounds exactly")
        if ok or hint is not None:
            return ok, hint
        if lo < 0:
            return False, f"ητ = {number_text(lo)} cannot be: η > 0 and τ > 0, and ητ ≤ 0 never shrinks the error"
        return False, f"({number_text(lo)}, {number_text(hi)}): the error shrinks exactly when |1 − ητ| < 1"

    answer = None if low is None or high is None else [low, high]
    infinite = ("a larger gain is not always better: once ητ > 2 the factor 1 − ητ is below −1, so each step "
                "overshoots the target by more than the error it corrects and the error grows, changing its "
                "sign every step. Find the ητ where |1 − ητ| < 1 stops holding")
    return _finish(checkpoint_report("eta_tau", "the stable range of ητ", answer, judge, infinite=infinite),
                   show_report)


def check_gain_limit(eta_tau, td=lesson.CLOSED_LOOP_TD, l1=lesson.L1, *, show_report=True) -> bool:
    r"""The largest :math:`\eta\tau` for which the one-link robot's run towards ``td`` still converges:
    its angle error shrinks by :math:`1 - \eta\tau\lVert t_d\rVert/l_1` per step, so the limit is
    :math:`2 l_1/\lVert t_d\rVert`.

    Parameters
    ----------
    eta_tau : float or None
        The student's limit of ητ (no unit); ``None`` while not answered.
    td : sequence of 3 floats
        The target [m] (the lesson's by default).
    l1 : float
        The link length [m].
    show_report : bool
        Show the report.

    Returns
    -------
    bool
        True for a right answer.
    """
    rho = math.hypot(td[0], td[1])
    expected = 2 * l1 / rho

    def judge(value):
        if value.size != 1:
            return False, f"expected one number, the largest ητ, got {value.size} numbers"
        x = float(value.ravel()[0])
        mistakes = [(2.0, "2 is the limit when J J⁺ = I; this robot's angle error shrinks by "
                          "1 − ητ‖t_d‖/l1 per step, not by 1 − ητ"),
                    (2 * rho / l1, "the ratio is upside down: the factor is 1 − ητ‖t_d‖/l1"),
                    (l1 / rho, "that is where the factor 1 − ητ‖t_d‖/l1 is 0 (the fastest run); it still "
                               "converges up to where the factor reaches −1")]
        ok, hint = judge_value(x, expected, f"ητ < 2 l1/‖t_d‖ = {number_text(expected)}: with τ = 1 ms, η up to "
                                            f"{number_text(expected / lesson.TAU)} 1/s", mistakes,
                               expression="the expression (e.g. 2 * l1 / math.hypot(tx, ty))")
        return ok, hint if ok else f"ητ = {number_text(x)}: {hint or 'where is |1 − ητ‖t_d‖/l1| < 1?'}"

    report = checkpoint_report("eta_tau", f"the largest ητ for t_d = ({', '.join(number_text(v) for v in td)}) m",
                               eta_tau, judge, infinite="the one-link robot has a limit too: its angle error "
                               "shrinks by 1 − ητ‖t_d‖/l1 per step, and that factor must stay above −1")
    return _finish(report, show_report)


# ---------------------------------------------------------------------- section 7: the final error off the circle
def check_final_error(distance, td=EXERCISE_TD, l1=lesson.L1, *, show_report=True) -> bool:
    r"""The error ‖t̃‖ [m] the closed loop ends with for a target off the 1-DoF robot's circle:
    the distance from ``td`` to the nearest point of the circle, :math:`|\,\lVert t_d\rVert - l_1|`.

    Parameters
    ----------
    distance : float or None
        The student's answer [m]; ``None`` while not answered.
    td : sequence of 3 floats
        The target [m].
    l1 : float
        The link length [m].
    show_report : bool
        Show the report.

    Returns
    -------
    bool
        True for a right answer.
    """
    rho = math.hypot(td[0], td[1])
    expected = math.hypot(rho - l1, td[2])

    def judge(value):
        if value.size != 1:
            return False, f"expected one distance in m, got {value.size} numbers"
        d = float(value.ravel()[0])
        mistakes = [(rho, "that is the target's distance from the base; the tip is on the circle of radius l1"),
                    (rho + l1, "that is the farthest point of the circle; the loop settles at the nearest"),
                    (0.0, "the target is off the circle, so the error cannot reach 0")]
        ok, hint = judge_value(d, expected, f"‖t̃‖ = {number_text(expected)} m: the tip stops at the point of its "
                                            f"circle nearest to t_d", mistakes,
                               expression="the expression (e.g. with math.hypot)")
        return ok, hint if ok else f"{number_text(d)} m: {hint or 'where on its circle does the tip stop?'}"

    return _finish(checkpoint_report("error", f"the final error for t_d = ({', '.join(number_text(v) for v in td)}) m",
                                     distance, judge), show_report)


class Exercise(NamedTuple):
    """One lesson exercise whose answer is one number: the row of a part's ``EXERCISES`` table.

    ``right()`` is dqlesson's answer and ``mistakes()`` the known wrong answers ``[(value, the
    mistake it shows)]``, both computed only when an answer is checked (some run the lesson's
    controllers); ``angle`` and ``percent`` are :func:`~dqlesson.homework.exercise.judge_value`'s
    flags (the same angle modulo 2π; 0.6 written for 0.006 as a percentage).
    """

    title: str
    right: Callable[[], float]
    mistakes: Callable[[], list]
    angle: bool = False
    percent: bool = False


def check_number_exercise(exercises, name, answer, *, show_report=True) -> bool:
    """Check a lesson exercise whose answer is one number, from a part's table of exercises; show a one-row report.

    Parameters
    ----------
    exercises : dict
        name -> :class:`Exercise`.
    name : str
        The exercise, a key of ``exercises``.
    answer : number or None
        The student's answer (None: not answered yet).
    show_report : bool, optional

    Returns
    -------
    bool
        True when the answer passes the kernel's rule (:func:`~dqlesson.homework.exercise.judge_value`:
        within 0.5 %; within 5 % it is told to give more digits).

    >>> table = {"two": Exercise("one plus one", lambda: 2.0, lambda: [(11.0, "that is the digits side by side")])}
    >>> check_number_exercise(table, "two", 2.004, show_report=False)
    True
    >>> print(checkpoint_report("two", "one plus one", 11, lambda v: (False, "")).title)
    Checkpoint: one plus one
    """
    if name not in exercises:
        raise ValueError(f"exercise {name!r}: it is one of {sorted(exercises)}")
    exercise = exercises[name]

    def verdict(value):
        value = np.ravel(value)
        if value.size != 1:
            return False, f"give one number, not {value.size}"
        x = float(value[0])
        ok, message = judge_value(x, exercise.right(), f"{number_text(x)}: right", exercise.mistakes(),
                                  angle=exercise.angle, percent=exercise.percent)
        return ok, message if message is not None else f"{number_text(x)} is not it: look again at the cells above"

    report = checkpoint_report(name, exercise.title, answer, verdict)
    if show_report:
        show(report)
    return report.passed


def number_exercise_checker(exercises, notebook):
    """A part's ``check_exercise(name, answer, *, show_report=True) -> bool`` on its table ``exercises``
    (see :func:`check_number_exercise`), for the lesson notebook ``notebook``."""
    def check_exercise(name, answer, *, show_report=True) -> bool:
        return check_number_exercise(exercises, name, answer, show_report=show_report)

    check_exercise.__doc__ = (f"Check one of notebook {notebook}'s exercises (a key of its EXERCISES) and show a "
                              f"one-row report; True when the answer is within {RELATIVE_TOLERANCE:.1%} of "
                              f"dqlesson's (None: not answered yet).")
    return check_exercise
