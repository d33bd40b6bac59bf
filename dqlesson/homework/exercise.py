r"""The one exercise checker: Part 1's rules for every notebook's short exercises.

An answer is compared as a value (a Python, numpy or sympy number, a list, a row or a column):

- within :data:`RELATIVE_TOLERANCE` (0.5 %) of the right value it passes (three digits are
  enough); within :data:`CLOSE` (5 %) it is told "close: give more digits";
- an angle (``angle=True``) is compared modulo 2π (φ + 2π is the same orientation), and one that
  is right **in degrees** is told so;
- a ``percent=True`` quantity (a fraction such as 0.006) written as a percent (0.6 for 0.6 %) is
  told so;
- a wrong answer gets the first known mistake it matches, else the caller's hint;
- ``None`` is "not answered yet" (neutral, never a pass).

>>> judge_value(0.0911, 0.0911)[0], judge_value(0.09, 0.0911)[1][:5]
(True, 'close')
>>> judge_value(math.degrees(0.5), 0.5, angle=True)[1]
'28.6479 is right in degrees; the answer is in radians (math.radians converts)'
>>> judge_value(0.5 + 2 * math.pi, 0.5, angle=True)[0]
True
>>> judge_value(0.6, 0.006, percent=True)[1]
'0.6 is the answer as a percent; give the fraction (0.6 % is 0.006)'
>>> print(checkpoint_report("x", "a number", None, lambda v: judge_value(v, 1.0)))
Checkpoint: a number: not answered yet (replace None by your answer and run the cell)
"""
from __future__ import annotations

import html
import math

import numpy as np

from .report import FAILED, NOT_TESTED, PASSED, CheckReport, number_text
from .values import float_array

__all__ = ["RELATIVE_TOLERANCE", "CLOSE", "CheckpointReport", "checkpoint_report", "relative_off", "in_degrees",
           "judge_value"]

#: An answer passes within this fraction of the right value's size (0.5 %).
RELATIVE_TOLERANCE = 0.005
#: Within this fraction (and outside :data:`RELATIVE_TOLERANCE`) an answer is "close".
CLOSE = 0.05

UNANSWERED = "not answered yet (replace None by your answer and run the cell)"


class CheckpointReport(CheckReport):
    """The report of one exercise; unanswered, it reads "not answered yet" in gray, not as a failure."""

    @property
    def answered(self) -> bool:
        """False while the exercise's answer is still ``None`` (its row is "not tested")."""
        return not any(status == NOT_TESTED for _, status, _ in self.rows)

    def __str__(self):
        return super().__str__() if self.answered else f"{self.title}: {UNANSWERED}"

    __repr__ = __str__

    def _repr_html_(self):
        if self.answered:
            return super()._repr_html_()
        return (f"<div><b>{html.escape(self.title)}</b>: "
                f"<span style='color:#57606a'>{html.escape(UNANSWERED)}</span></div>")


def checkpoint_report(part, title, answer, judge, *, infinite=None) -> CheckpointReport:
    """The report of one exercise: ``judge(value) -> (ok, message)`` decides on the answer's value.

    Parameters
    ----------
    part, title : str
        The row's name and the report's title (after "Checkpoint: ").
    answer : object
        The student's answer: ``None`` (not answered yet), a number, numbers, or a sympy value.
    judge : callable
        ``judge(value)`` with ``value`` a float array; returns ``(ok, message)``.
    infinite : str, optional
        The message for an answer holding ±inf (by default: "is not finite").

    Returns
    -------
    CheckpointReport
    """
    report = CheckpointReport(f"Checkpoint: {title}")
    if answer is None:
        report.add(part, NOT_TESTED, "not answered yet: replace None by your answer")
        return report
    value, problem = (None, f"is the text {answer!r}") if isinstance(answer, (str, bytes)) else float_array(answer)
    if value is not None and np.any(np.isinf(value)) and infinite is not None:
        report.add(part, FAILED, infinite)
        return report
    if value is not None and not np.all(np.isfinite(value)):
        value, problem = None, "is not finite"
    if value is None:
        report.add(part, FAILED, f"your answer {problem}: give a number (or numbers) to check")
        return report
    ok, message = judge(value)
    report.add(part, PASSED if ok else FAILED, message)
    return report


def relative_off(value, expected, *, angle=False):
    """How far ``value`` is from ``expected``, as a fraction of the size of ``expected`` (its largest
    entry; 1 for zero). Angles are compared modulo 2π; ``inf`` for another shape."""
    value, expected = np.asarray(value, dtype=float), np.asarray(expected, dtype=float)
    if value.shape != expected.shape:
        return math.inf
    difference = value - expected
    if angle:                     # the nearest turn: kinematics (withheld in some graders' kernels) not needed
        difference = difference - 2 * np.pi * np.round(difference / (2 * np.pi))
    scale = float(np.max(np.abs(expected))) if np.any(expected) else 1.0
    return float(np.max(np.abs(difference))) / scale


def in_degrees(value, angle):
    """Whether ``value``, read in degrees, is ``angle`` [rad] (modulo 2π, within :data:`RELATIVE_TOLERANCE`).

    >>> in_degrees(-60.0, -math.pi / 3), in_degrees(-60.0, math.pi / 3), in_degrees(300.0, -math.pi / 3)
    (True, False, True)
    """
    return relative_off(np.radians(np.asarray(value, dtype=float)), angle, angle=True) <= RELATIVE_TOLERANCE


def judge_value(value, expected, right="right", mistakes=(), *, angle=False, percent=False,
                expression="the expression", degrees=True):
    """``(ok, message)`` by the rule every exercise uses; ``message`` None for a wrong answer no rule names.

    Parameters
    ----------
    value, expected : float or array
        The student's value and the right one.
    right : str
        The message of a right answer.
    mistakes : sequence of (value, str)
        Known wrong values and their causes.
    angle : bool
        The quantity is an angle [rad]: modulo 2π, and degrees are recognised.
    percent : bool
        The quantity is a fraction: the same number written as a percent is recognised.
    expression : str
        What to type instead of a coarsely rounded number.
    degrees : bool
        For an angle: name an answer that is right in degrees (False: the caller names which
        answer a value in degrees is, with :func:`in_degrees`).
    """
    off = relative_off(value, expected, angle=angle)
    if off <= RELATIVE_TOLERANCE:
        return True, right
    if off <= CLOSE:
        return False, (f"close ({100 * off:.2g} % off): give more digits, or type {expression} "
                       f"and let Python compute it")
    hint = next((message for wrong, message in mistakes
                 if relative_off(value, wrong, angle=angle) <= RELATIVE_TOLERANCE), None)
    if hint is not None:
        return False, hint
    shown = ", ".join(number_text(v) for v in np.ravel(value))
    if angle and degrees and in_degrees(value, expected):
        return False, f"{shown} is right in degrees; the answer is in radians (math.radians converts)"
    if percent and relative_off(np.asarray(value, dtype=float) / 100, expected) <= RELATIVE_TOLERANCE:
        return False, (f"{shown} is the answer as a percent; give the fraction "
                       f"({shown} % is {number_text(float(np.ravel(value)[0]) / 100)})")
    return False, None
