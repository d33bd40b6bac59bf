r"""The one law check for every homework's runs: each step against the law the task states, and
the deviation named from a catalogue.

A homework states its law as a **step function**: given the rows :math:`q_0 … q_{N-2}` of the
student's history, the steps :math:`\Delta q_k = q_{k+1} - q_k` the law gives there (for Part 1
:math:`-\eta\tau J^+(\theta_k)\tilde t_k`; for Parts 2–3 the pseudo-inverse controller's τu; for
Part 4 the QP controller's τu).
The kernel then

- measures each step's gap to the law's, relative to the law's step, with a slack from the
  rounding of the student's arithmetic (:func:`step_slack`: float32 rows are judged with
  float32's rounding) — :func:`law_gaps`;
- fits the steps as a linear combination of *bases* (:func:`linear_fit`): one basis (the law's
  steps) gives the gain factor the loop really used, more give e.g. a target; a damped
  pseudo-inverse's gain and λ are read from the steps the same way (:func:`damped_fit`);
- walks a catalogue of :class:`Candidate` laws (another target, Jacobian, Jᵀ, a frozen J⁺,
  damping, a gain …) in the homework's order and names the first that explains the steps by the
  homework's own tolerance (:func:`diagnose`), its gain named by
  :func:`name_factor` (η missing, τ twice, the sign …);
- names what the rows show before any fit (:func:`unchanging`: one array appended every step,
  or q never integrated).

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

import numpy as np

from .series import rounding

__all__ = ["LAW_RTOL", "FIT_RESIDUAL", "Deviation", "Candidate", "step_slack", "law_gaps", "linear_fit",
           "fit_factor", "damped_fit", "name_factor", "diagnose", "unchanging"]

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
    """A named departure from the law: its catalogue key (``"gain"``, ``"target"``, ``"damping"``,
    ``"frozen"``, ``"transpose"`` …), the cause from the student's point of view (≤ ~200 characters)
    and the gain factor fitted with it (1 when none was fitted; the array of coefficients for a fit of several
    bases)."""

    name: str
    message: str
    factor: float = 1.0


@dataclasses.dataclass(frozen=True)
class Candidate:
    """A law a mistaken loop may follow.

    Attributes
    ----------
    name : str
        Its catalogue key.
    steps : (M, n) array or callable ``() -> (M, n) array``
        The steps this law gives at the rows judged; a callable is called only when the catalogue
        reaches it (a QP per step is costly).
    message : str or callable ``(factor) -> str or None``
        The cause; a callable gets the gain factor (1 unless ``scaled``) and may return None to
        say the fit does not count (e.g. a negative factor).
    scaled : bool
        The steps may be ``c ×`` these, ``c`` fitted (:func:`fit_factor`): a gain mistake. When ``steps``
        gives a list of bases (each (M, n)), the steps are ``Σ c_j bases[j]`` with every ``c_j`` fitted
        (:func:`linear_fit`; e.g. a gain and a target) and ``message`` gets the array ``c``.
    """

    name: str
    steps: object
    message: object
    scaled: bool = False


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


def damped_fit(J, error, delta, rcond=1e-10):
    r"""The gain and damping of a damped pseudo-inverse law :math:`\Delta q_k = -g J^+_\lambda(q_k) e_k` that
    steps ``delta`` follow: ``(g, λ)``, or None when they follow none (λ = 0 included: no damping).

    Along each singular direction of :math:`J_k` the law scales the plain pseudo-inverse's
    component by :math:`g\sigma^2/(\sigma^2 + \lambda^2)`, so the ratio of the plain component to
    the step's is :math:`1/g + (\lambda^2/g)\,\sigma^{-2}`: a straight line in :math:`\sigma^{-2}`,
    fitted with :func:`linear_fit` over every step's usable directions.

    Parameters
    ----------
    J : (M, m, n) array
        The Jacobian at each row the steps start from.
    error : (M, m) array
        The task error :math:`e_k` at those rows.
    delta : (M, n) array
        The student's steps.
    rcond : float
        Directions with :math:`\sigma < ` rcond · σ_max carry no information and are left out.

    Returns
    -------
    (float, float) or None

    >>> from dqlesson.kinematics import pseudo_inverse
    >>> rng = np.random.default_rng(1)
    >>> J, e = rng.normal(size=(20, 2, 2)), rng.normal(size=(20, 2))
    >>> delta = -0.2 * np.einsum("kij,kj->ki", pseudo_inverse(J, 0.3), e)
    >>> [round(v, 9) for v in damped_fit(J, e, delta)]
    [0.2, 0.3]
    >>> damped_fit(J, e, -0.2 * np.einsum("kij,kj->ki", pseudo_inverse(J), e)) is None     # not damped
    True
    """
    U, s, Vt = np.linalg.svd(np.asarray(J, dtype=float), full_matrices=False)
    along = -np.einsum("kij,kj->ki", Vt, np.asarray(delta, dtype=float))           # V^T Δq, per direction
    kept = s > rcond * s.max(axis=-1, keepdims=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        plain = np.where(kept, np.einsum("kji,kj->ki", U, np.asarray(error, dtype=float)) / s, 0.0)  # V^T J⁺ e
        usable = kept & (np.abs(plain) > 1e-9 * np.abs(plain).max())
        y, x = plain[usable] / along[usable], 1 / s[usable] ** 2
    keep = np.isfinite(y)
    if keep.sum() < 3 or np.ptp(x[keep]) == 0:
        return None
    fit = linear_fit(y[keep], [np.ones(int(keep.sum())), x[keep]])
    if fit is None:
        return None
    intercept, slope = fit[0]
    if not (intercept > 0 and slope > 0):
        return None
    return float(1 / intercept), float(math.sqrt(slope / intercept))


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


def diagnose(delta, candidates, fits, *, errors=()):
    """The first candidate of the catalogue, in its order, whose steps ``fits`` accepts, or None.

    Parameters
    ----------
    delta : (M, n) array
        The student's steps, at the rows the candidates' ``steps`` are given (for ``scaled`` fits).
    candidates : iterable of Candidate
        The homework's catalogue, the likeliest cause first.
    fits : callable ``((M, n) array) -> bool``
        The homework's own test of law steps against ``delta`` (its tolerance and rounding slack,
        e.g. every :func:`law_gaps` ≤ 1).
    errors : tuple of exception types
        What a candidate's ``steps`` may raise (e.g. an infeasible QP): that candidate is skipped.

    Returns
    -------
    Deviation or None

    >>> delta = np.full((3, 2), 0.2)
    >>> fits = lambda steps: bool(np.allclose(delta, steps))
    >>> catalogue = [Candidate("sign", -delta, "the sign is flipped"),
    ...              Candidate("gain", lambda: delta / 4, lambda c: f"the gain is {c:g} times the law's", scaled=True)]
    >>> found = diagnose(delta, catalogue, fits)
    >>> found.name, found.message
    ('gain', "the gain is 4 times the law's")
    """
    for candidate in candidates:
        try:
            steps = candidate.steps() if callable(candidate.steps) else candidate.steps
        except errors:
            continue
        factor = 1.0
        if candidate.scaled:
            bases = steps if isinstance(steps, (list, tuple)) else [steps]
            fit = linear_fit(delta, bases)
            if fit is None or not np.all(np.isfinite(fit[0])) or fit[0][0] == 0:
                continue
            steps = sum(c * np.asarray(b, dtype=float) for c, b in zip(fit[0], bases))
            factor = fit[0] if len(bases) > 1 else float(fit[0][0])
        if not fits(steps):
            continue
        message = candidate.message(factor) if callable(candidate.message) else candidate.message
        if message is not None:
            return Deviation(candidate.name, message, factor)
    return None


def unchanging(rows, at_start, *, aliased=False):
    """Why every row of a history is the same q, or None when the rows move.

    Parameters
    ----------
    rows : (N, n) array
        The history.
    at_start : callable ``((n,) array) -> bool``
        Whether a row is the task's start (the homework's tolerance; angles modulo 2π in Part 1).
    aliased : bool
        The reader saw one array object in every row (:class:`~dqlesson.homework.series.Series`).

    Returns
    -------
    {"aliased", "not integrated"} or None
        ``"aliased"``: one array appended and changed in place (``q += τu``), so every row is the
        last q — the reader saw it (and rows 1 … N are alike; row 0 may be a copy of the start),
        or the rows are all one q that is not the start;
        ``"not integrated"``: every row is the start, the update never reaches q.

    >>> q = np.array([[0.1, 0.2]] * 3)
    >>> unchanging(q, lambda row: np.allclose(row, [0.1, 0.2])), unchanging(q, lambda row: False)
    ('not integrated', 'aliased')
    >>> unchanging(np.cumsum(q, axis=0), lambda row: True) is None
    True
    """
    rows = np.asarray(rows)
    same = np.all(rows[1:] == rows[:-1], axis=1) if len(rows) > 1 else np.zeros(0, bool)
    if aliased and len(rows) > 2 and np.all(same[1:]):
        return "aliased"                          # [q0.copy()] and then the one array: rows 1 … N alike
    if not (len(same) and np.all(same)):
        return None
    return "aliased" if aliased or not at_start(rows[0]) else "not integrated"
