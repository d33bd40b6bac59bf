r"""The one law check for every homework's runs: each step against the law the task states, and
the deviation named from a catalogue.

A homework states its law as a **step function**: given the rows :math:`q_0 … q_{N-2}` of the
student's history, the steps :math:`\Delta q_k = q_{k+1} - q_k` the law gives there (for Part 1
:math:`-\eta\tau J^+(\theta_k)\tilde t_k`; for Parts 2–3 the pseudo-inverse controller's τu).
The kernel then

- measures each step's gap to the law's, relative to the law's step, with a slack from the
  rounding of the student's arithmetic (:func:`step_slack`: float32 rows are judged with
  float32's rounding) — :func:`law_gaps`;
- fits the steps as a linear combination of *bases* (:func:`linear_fit`): one basis (the law's
  steps) gives the gain factor the loop really used, more give e.g. a target;
- tries a catalogue of :class:`Candidate` laws (another Jacobian, Jᵀ, a frozen J⁺, damping …)
  and names the one that explains the steps (:func:`diagnose`), its gain named by
  :func:`name_factor` (η missing, τ twice, the sign …);
- names what the container shows before any fit (:func:`structural_deviation`: every row the
  same array, q never integrated, rows repeated) and the stop (:func:`stop_deviation`: early,
  late).

Every message is built by the homework from its constants; the kernel only chooses.

>>> import numpy as np
>>> rows = np.cumsum(np.full((5, 2), 0.1), axis=0)          # steps of 0.1 per joint
>>> law = lambda q: np.full_like(q, 0.1)
>>> bool(np.all(law_gaps(rows, law(rows[:-1])) < 1e-9))
True
>>> factor, residual = fit_factor(np.diff(rows, axis=0), law(rows[:-1]) / 2)
>>> round(factor, 12), residual < 1e-12
(2.0, True)
>>> name_factor(-1.0, [(1.0, None)], negative="a sign is flipped")
'a sign is flipped'
"""
from __future__ import annotations

import dataclasses
import math
from typing import Callable

import numpy as np

from .series import rounding

__all__ = ["LAW_RTOL", "FIT_RESIDUAL", "Deviation", "Candidate", "step_slack", "law_gaps", "linear_fit",
           "fit_factor", "name_factor", "diagnose", "structural_deviation", "stop_deviation"]

#: A step follows the law when it differs from the law's step by at most this fraction of the
#: law's step (plus :func:`step_slack`). A Jacobian by forward differences with h = 1e-6 rad
#: is about 1e-6 off; the usual mistakes are percents off.
LAW_RTOL = 1e-3
#: A candidate law explains the steps when it fits them to this fraction of their size.
FIT_RESIDUAL = 1e-3
#: Rounding errors of one step's arithmetic, in units of the unit roundoff times |q| (the
#: difference of two stored rows and the few operations of one step).
ROUNDING_STEPS = 64


@dataclasses.dataclass(frozen=True)
class Deviation:
    """A named departure from the law.

    Attributes
    ----------
    name : str
        Its catalogue key (``"gain"``, ``"sign"``, ``"target"``, ``"transpose"``, ``"frozen"``,
        ``"damping"``, ``"aliased"``, ``"not integrated"``, ``"repeated"``, ``"early stop"``,
        ``"late stop"``, …).
    message : str
        The cause, from the student's point of view (≤ ~200 characters).
    factor : float
        The fitted gain factor (1 when none was fitted).
    residual : float
        How well the candidate fits (relative).
    """

    name: str
    message: str
    factor: float = 1.0
    residual: float = 0.0


@dataclasses.dataclass(frozen=True)
class Candidate:
    """A law a mistaken loop may follow.

    Attributes
    ----------
    name : str
        Its catalogue key.
    steps : callable ``(rows (M, n)) -> (M, n)``
        The steps this law gives at the rows (the same shapes as the task's step function).
    message : str or callable ``(factor) -> str``
        The cause; a callable gets the gain factor fitted with it.
    """

    name: str
    steps: Callable
    message: object


def step_slack(rows, dtype=float):
    """Absolute slack [units of q] a step gets from the rounding of ``dtype`` at the size of ``rows``.

    Parameters
    ----------
    rows : (N, n) array
        The history.
    dtype : numpy dtype
        The float type the student computed with.

    Returns
    -------
    float
    """
    scale = float(np.nanmax(np.abs(rows))) if np.size(rows) and np.any(np.isfinite(rows)) else 1.0
    return ROUNDING_STEPS * rounding(dtype) * max(scale, 1.0)


def law_gaps(rows, law_steps, dtype=float, rtol=LAW_RTOL, *, delta=None):
    """Per step, its distance to the law's step in units of the tolerance (≤ 1 follows the law).

    Parameters
    ----------
    rows : (N, n) array
        The history.
    law_steps : (N - 1, n) array
        The steps the law gives at rows 0 … N − 2.
    dtype : numpy dtype
        The student's float type (:func:`step_slack`).
    rtol : float
        The relative tolerance on a step.
    delta : (M, n) array, optional
        The student's steps, when only some are judged (then ``law_steps`` is (M, n) too, the law
        at the same rows); default: every step, ``np.diff(rows)``.

    Returns
    -------
    (N - 1,) or (M,) array
        ``‖Δq_k − law_k‖ / (rtol ‖law_k‖ + slack)``; NaN where a value is not finite.
    """
    delta = np.diff(rows, axis=0) if delta is None else np.asarray(delta, dtype=float)
    with np.errstate(invalid="ignore"):
        gap = np.linalg.norm(delta - law_steps, axis=1)
        return gap / (rtol * np.linalg.norm(law_steps, axis=1) + step_slack(rows, dtype))


def linear_fit(delta, bases):
    """Least squares ``delta ≈ Σ c_j bases[j]`` over the finite steps: ``(c, residual)`` or None.

    Parameters
    ----------
    delta : (M, n) array
        The student's steps.
    bases : sequence of (M, n) arrays
        What each unknown multiplies.

    Returns
    -------
    (numpy.ndarray, float) or None
        The coefficients and ``‖A c − b‖ / ‖b‖``; None if the fit is degenerate.
    """
    A = np.stack([np.asarray(b, dtype=float).reshape(-1) for b in bases], axis=1)
    b = np.asarray(delta, dtype=float).reshape(-1)
    keep = np.all(np.isfinite(A), axis=1) & np.isfinite(b)
    A, b = A[keep], b[keep]
    if len(b) < A.shape[1] or not np.linalg.norm(b) > 0:
        return None
    c, _, rank, _ = np.linalg.lstsq(A, b, rcond=None)
    if rank < A.shape[1]:
        return None
    return c, float(np.linalg.norm(A @ c - b) / np.linalg.norm(b))


def fit_factor(delta, law_steps):
    """The one factor ``c`` with ``delta ≈ c · law_steps``, and the residual: ``(nan, inf)`` if none."""
    fit = linear_fit(delta, [law_steps])
    return (float(fit[0][0]), fit[1]) if fit else (math.nan, math.inf)


def name_factor(factor, named, *, negative=None, rtol=1e-2):
    """The message a gain factor stands for: the first of ``named`` within ``rtol``, else None.

    Parameters
    ----------
    factor : float
        The fitted factor relative to the law's gain (1: the law's).
    named : sequence of (float, str or None)
        Factors and their causes (e.g. ``(1/τ, "τ is missing: …")``); ``(1.0, None)`` is the law.
    negative : str, optional
        The cause of any negative factor (the sign flipped).
    rtol : float
        How close a factor must be.
    """
    if negative is not None and factor < 0:
        return negative
    return next((text for value, text in named if math.isclose(factor, value, rel_tol=rtol)), None)


def diagnose(delta, candidates, *, residual=FIT_RESIDUAL):
    """The candidate that explains ``delta`` best (with a fitted factor), as a :class:`Deviation`, or None.

    Parameters
    ----------
    delta : (M, n) array
        The student's steps, at the rows the candidates' ``steps`` are given.
    candidates : iterable of (Candidate, (M, n) array)
        Each candidate with the steps it gives at those rows (a candidate that cannot say is left
        out by the caller).
    residual : float
        The largest relative residual that counts as explained.
    """
    best = None
    for candidate, steps in candidates:
        factor, off = fit_factor(delta, steps)
        if off <= residual and (best is None or off < best[2]):
            best = (candidate, factor, off)
    if best is None:
        return None
    candidate, factor, off = best
    message = candidate.message(factor) if callable(candidate.message) else candidate.message
    return Deviation(candidate.name, message, factor, off)


def structural_deviation(series, law_steps, messages):
    """What the container shows before any fit, or None.

    Parameters
    ----------
    series : Series
        The history read by :func:`~dqlesson.homework.series.read_rows`.
    law_steps : (N - 1, n) array
        The law's steps at the rows.
    messages : dict
        The homework's words for ``"aliased"`` (every row the same array), ``"not integrated"``
        (q never changes while the law moves it) and ``"repeated"`` (a row stored twice; the
        message may hold ``{k}``).
    """
    rows = series.rows
    moving = np.linalg.norm(law_steps, axis=1) > step_slack(rows, series.dtype)
    same = np.all(rows[1:] == rows[:-1], axis=1)
    if series.aliased and len(rows) > 1 and np.all(same):
        return Deviation("aliased", messages["aliased"])
    if len(rows) > 1 and np.all(same) and np.any(moving):
        return Deviation("not integrated", messages["not integrated"])
    repeated = np.nonzero(same & moving)[0]
    if repeated.size:
        return Deviation("repeated", messages["repeated"].format(k=int(repeated[0]) + 1))
    return None


def stop_deviation(steps, first, latest, messages):
    """The stop judged: ``steps`` taken, the rule first met at step ``first`` (None: never), ``latest``
    extra steps allowed after it (a loop that appends after its test). None when the stop is right.

    ``messages`` holds ``"early"`` and ``"late"`` (each may use ``{steps}`` and ``{first}``).
    """
    if first is not None and steps > first + latest:
        return Deviation("late stop", messages["late"].format(steps=steps, first=first))
    if first is None or steps < first:
        return Deviation("early stop", messages["early"].format(steps=steps, first=first))
    return None
