r"""Checks of the lesson's short exercises (notebook 01), one call each, like the homework's.

Each ``check_*`` takes the student's answer, shows a one-row report (HTML in a notebook) and
returns ``True`` or ``False``. Answers are compared as values, never as representations: a
Python or numpy float, a sympy number or expression without free symbols, a list, a row or a
column all count as what they are worth. An unanswered exercise (``None``) says what to do;
a wrong answer gets the known mistake that explains it, when one does.

>>> import math
>>> check_other_ikm_branch(-math.acos(0.02), show_report=False)
True
>>> print(checkpoint_report("ikm", "the other branch", None, _other_branch_judge(0.02, 1.0)))
Checkpoint: the other branch: some checks failed
  ikm  NOT TESTED  not answered yet: replace None by your answer
"""
from __future__ import annotations

import math

import numpy as np

from .. import lesson
from ..kinematics import wrap_angle
from .report import FAILED, NOT_TESTED, PASSED, CheckReport, matrix_text, number_text, show
from .values import float_array

__all__ = ["check_other_ikm_branch", "check_pinv_by_hand", "check_stable_range", "check_final_error",
           "checkpoint_report"]

#: How close a numeric answer must be [rad, m, or no unit]: loose enough for an answer
#: typed with six digits, far tighter than any of the mistakes the checks name.
TOLERANCE = 1e-5


def checkpoint_report(part, title, answer, judge) -> CheckReport:
    """The report of one exercise: ``judge(value) -> (ok, message)`` decides on the answer's value."""
    report = CheckReport(f"Checkpoint: {title}")
    if answer is None:
        report.add(part, NOT_TESTED, "not answered yet: replace None by your answer")
        return report
    value, problem = (None, f"is the text {answer!r}") if isinstance(answer, (str, bytes)) else float_array(answer)
    if value is not None and not np.all(np.isfinite(value)):
        value, problem = None, "is not finite"
    if value is None:
        report.add(part, FAILED, f"your answer {problem}: give a number (or numbers) to check")
        return report
    ok, message = judge(value)
    report.add(part, PASSED if ok else FAILED, message)
    return report


def _close(a, b):
    return bool(np.shape(a) == np.shape(b) and np.allclose(a, b, rtol=0, atol=TOLERANCE))


def _first(mistakes, value):
    """The message of the first known mistake whose wrong answer equals ``value``, else None."""
    return next((message for wrong, message in mistakes if _close(value, wrong)), None)


def _finish(report, show_report):
    if show_report:
        show(report)
    return report.passed


# ---------------------------------------------------------------------- section 3: the other IKM branch
def _other_branch_judge(tx, l1):
    principal = math.acos(tx / l1)
    other = -principal

    def judge(value):
        if value.size != 1:
            return False, f"expected one joint value θ1 [rad], got {value.size} numbers"
        theta = float(value.ravel()[0])
        if abs(wrap_angle(theta - other)) <= TOLERANCE:
            return True, f"θ1 = {number_text(theta)} rad: l1 cos θ1 = {number_text(l1 * math.cos(theta))} m, the other branch"
        mistakes = [(principal, "that is the branch robot.ikm_tx already gives (in [0, π]); the other one "
                                "is its mirror image across the x axis"),
                    (math.pi - principal, "that is the mirror across the y axis: it keeps t_y and flips t_x"),
                    (math.degrees(other), "that is the right angle in degrees: the robot works in radians")]
        hint = next((m for wrong, m in mistakes if abs(wrap_angle(theta - wrong)) <= TOLERANCE), None)
        if hint is None:
            hint = f"with it the tip is at t_x = l1 cos θ1 = {number_text(l1 * math.cos(theta))} m, not {number_text(tx)} m"
        return False, f"θ1 = {number_text(theta)} rad: {hint}"

    return judge


def check_other_ikm_branch(theta1, tx=lesson.IKM_TX.value, l1=lesson.L1, *, show_report=True) -> bool:
    r"""The joint value other than ``robot.ikm_tx(tx)`` that puts the tip at :math:`t_x` = ``tx`` [m].

    Any angle of the same pose counts (θ and θ + 2πk are one posture)."""
    report = checkpoint_report("ikm", f"the other joint value with t_x = {number_text(tx)} m", theta1,
                               _other_branch_judge(tx, l1))
    return _finish(report, show_report)


# ---------------------------------------------------------------------- section 5: J+ by hand
def check_pinv_by_hand(J_pinv, theta1=math.pi / 2, l1=2.0, *, show_report=True) -> bool:
    r"""The pseudo-inverse :math:`J_t^+ = J_t^T/(J_t^TJ_t) = J_t^T/l_1^2` of the 1-DoF robot at ``theta1``.

    A row (1×3), a flat list of three numbers or a column count alike (the values decide);
    the z entry must be there (0)."""
    J = np.array([[-l1 * math.sin(theta1)], [l1 * math.cos(theta1)], [0.0]])
    expected = (J.T / l1 ** 2).ravel()

    def judge(value):
        flat = value.ravel()
        if flat.size != 3:
            return False, f"expected the three entries of J⁺ (a 1×3 row), got {flat.size} number(s)"
        if _close(flat, expected):
            return True, f"J⁺ = {matrix_text(expected[None, :])}: Jᵀ divided by JᵀJ = l1² = {number_text(l1 ** 2)}"
        mistakes = [(J.ravel(), "that is Jᵀ itself: divide it by JᵀJ = l1²"),
                    (J.ravel() / l1, "divided by l1 once: JᵀJ = l1², so divide by l1²"),
                    (-expected, "the sign is flipped: J⁺ = Jᵀ / l1², and Jᵀ = l1(−sin θ1, cos θ1, 0)")]
        hint = _first(mistakes, flat) or f"expected {matrix_text(expected[None, :])}"
        return False, f"gave {matrix_text(flat[None, :])}: {hint}"

    report = checkpoint_report("J_pinv", f"J⁺ by hand at θ1 = {number_text(theta1)} rad, l1 = {number_text(l1)} m",
                               J_pinv, judge)
    return _finish(report, show_report)


# ---------------------------------------------------------------------- section 8: the stable range of ητ
def check_stable_range(low, high, *, show_report=True) -> bool:
    r"""The open interval of :math:`\eta\tau` for which :math:`\tilde t_{k+1} = (1 - \eta\tau)\tilde t_k` converges."""
    def judge(value):
        lo, hi = (float(v) for v in value.ravel())
        if _close(np.array([lo, hi]), np.array([0.0, 2.0])):
            return True, "0 < ητ < 2: then |1 − ητ| < 1 and the error shrinks every step"
        if _close(np.array([lo, hi]), np.array([0.0, 1.0])):
            return False, ("(0, 1) is where the error shrinks without changing sign; for 1 < ητ < 2 it "
                           "still shrinks, alternating its sign: |1 − ητ| < 1 is the condition")
        if lo < 0:
            return False, f"ητ = {number_text(lo)} cannot be: η > 0 and τ > 0, and ητ ≤ 0 never shrinks the error"
        return False, f"({number_text(lo)}, {number_text(hi)}): the error shrinks exactly when |1 − ητ| < 1"

    answer = None if low is None or high is None else [low, high]
    return _finish(checkpoint_report("eta_tau", "the stable range of ητ", answer, judge), show_report)


# ---------------------------------------------------------------------- section 7: the final error off the circle
def check_final_error(distance, td=(1.5, 1.5, 0.0), l1=lesson.L1, *, show_report=True) -> bool:
    r"""The error ‖t̃‖ [m] the closed loop ends with for a target off the 1-DoF robot's circle:
    the distance from ``td`` to the nearest point of the circle, :math:`|\,\lVert t_d\rVert - l_1|`."""
    rho = math.hypot(td[0], td[1])
    expected = math.hypot(rho - l1, td[2])

    def judge(value):
        if value.size != 1:
            return False, f"expected one distance in m, got {value.size} numbers"
        d = float(value.ravel()[0])
        if abs(d - expected) <= TOLERANCE * max(1.0, expected) or abs(d - expected) <= 1e-3:
            return True, f"‖t̃‖ = {number_text(expected)} m: the tip stops at the point of its circle nearest to t_d"
        mistakes = [(rho, "that is the target's distance from the base; the tip is on the circle of radius l1"),
                    (rho + l1, "that is the farthest point of the circle; the loop settles at the nearest"),
                    (0.0, "the target is off the circle, so the error cannot reach 0")]
        hint = next((m for wrong, m in mistakes if abs(d - wrong) <= 1e-3), None) or \
            f"expected the distance from t_d to the circle of radius l1 = {number_text(l1)} m"
        return False, f"{number_text(d)} m: {hint}"

    return _finish(checkpoint_report("error", f"the final error for t_d = ({', '.join(number_text(v) for v in td)}) m",
                                     distance, judge), show_report)
