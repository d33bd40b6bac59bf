r"""A position-control run, read from the joint values a student's loop visited.

:func:`read_history` turns what the student passes — a θ history (N, 2) in any container,
rows or columns, or only the final θ — into numbers. :class:`Run` recomputes, with dqlesson's
robot of the student's lengths, where the end effector was at every row, the error, the step
sizes and the lesson's stopping rule. :func:`fit_law` finds out which law the steps follow:
written as

.. math::
    \Delta\boldsymbol\theta_k = -g\,M(\boldsymbol\theta_k)\,(\boldsymbol t_k - \boldsymbol t_d'),

with :math:`M = J_t^{+}` or :math:`M = J_t^T`, the unknowns :math:`g` and :math:`g\boldsymbol t_d'`
enter linearly, so one least-squares fit over the first steps gives the gain per step
:math:`g = \eta\tau`, the target :math:`\boldsymbol t_d'` the loop aims at, and whether the law
fits at all. :func:`describe_law` says in words what differs from the lesson's loop.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..kinematics import pseudo_inverse
from .mistakes import reference
from .report import number_text, vector_text
from .sandbox import call
from .values import float_array

__all__ = ["read_history", "Run", "LawFit", "fit_law", "describe_law", "MAX_ROWS"]

#: The longest history judged (the controllers' own bound, MAX_SAMPLES, is 1e6).
MAX_ROWS = 2_000_000
#: Steps fitted by :func:`fit_law` (the first ones, where the law shows most clearly).
FIT_STEPS = 200
#: A law fits when it explains the steps to this fraction of their size.
FIT_RESIDUAL = 1e-6
#: Relative slack on the stopping rule's threshold (the student's fkm rounds differently).
RULE_SLACK = 1e-6


def read_history(result):
    """The joint values of a run: ``(history (N, 2) or None, final θ (2,), None)`` or ``(None, None, problem)``.

    Parameters
    ----------
    result : object
        A θ history with θ(0) first — a list of pairs, an array (N, 2), rows that are columns
        (N, 2, 1) — or only the final θ, (2,) or (2, 1); or an object with ``theta`` (N, 2)
        and ``final_theta`` (2,), as a trajectory class of the student's own may have.
    """
    if hasattr(result, "theta") and hasattr(result, "final_theta"):
        ok, pieces = call(lambda: (float_array(result.theta), float_array(result.final_theta)))
        if not ok:
            return None, None, f"could not read its theta and final_theta: {pieces}"
        (theta, problem), (final, problem_final) = pieces
        if problem or problem_final or theta.ndim != 2 or theta.shape[1] != 2 or final.shape != (2,):
            return None, None, "its theta must have shape (N, 2) and its final_theta (2,), for 2 joints"
        history = np.vstack([theta, final])
        return history, history[-1], None
    array, problem = _as_rows(result)
    if problem:
        return None, None, problem
    if array.shape in ((2,), (2, 1)):
        return None, array.reshape(2), None
    if array.ndim == 3 and array.shape[1:] in ((2, 1), (1, 2)):
        array = array.reshape(len(array), 2)
    if array.ndim == 2 and array.shape[0] == 2 and array.shape[1] != 2:
        return None, None, f"got shape {array.shape}: transposed? expected (N, 2), one row per step"
    if array.ndim != 2 or array.shape[1] != 2 or len(array) == 0:
        return None, None, f"got shape {array.shape}; expected the θ history of shape (N, 2), θ(0) first"
    if len(array) > MAX_ROWS:
        return None, None, f"got {len(array)} rows, more than the {MAX_ROWS} a run of the homework can need"
    return array, array[-1], None


def _as_rows(result):
    """``result`` as a float array (no squeezing of the rows), or ``(None, problem)``."""
    ok, array = call(np.asarray, result, dtype=float)
    if ok:
        return array, None
    if isinstance(result, (list, tuple)) and result:       # rows of mixed kinds: [array (2,), array (2, 1), …]
        rows = [float_array(row) for row in result]
        if all(problem is None and row.size == 2 for row, problem in rows):
            return np.array([row.reshape(2) for row, _ in rows]), None
    problem = float_array(result)[1]
    return None, (f"expected the θ history (an array of shape (N, 2), θ(0) first) or the final θ; the value "
                  f"given {problem}")


@dataclasses.dataclass
class Run:
    """A θ history judged with dqlesson's robot of lengths ``l1``, ``l2``.

    Attributes
    ----------
    theta : (N, 2) joint values [rad]; t : (N, 3) end-effector translations [m]; J : (N, 3, 2)
    td : (3,) the task's target [m]; tau : sampling time [s]
    """

    theta: np.ndarray
    td: np.ndarray
    tau: float
    l1: float
    l2: float

    def __post_init__(self):
        self.t, self.J = reference(self.l1, self.l2).chain.fkm_jacobian(self.theta)
        self.error = self.t - self.td

    @property
    def steps(self):
        """Number of steps N − 1."""
        return len(self.theta) - 1

    @property
    def distance(self):
        """‖t_k − t_d‖ per row [m]."""
        return np.linalg.norm(self.error, axis=1)

    @property
    def speeds(self):
        """Joint speeds ‖θ_{k+1} − θ_k‖/τ per step [rad/s], (N − 1,)."""
        return np.linalg.norm(np.diff(self.theta, axis=0), axis=1) / self.tau

    @property
    def error_rates(self):
        """The stopping rule's quantity ‖(t̃_k − t̃_{k−1})/τ‖ for k = 1 … N − 1 [m/s]."""
        return np.linalg.norm(np.diff(self.error, axis=0), axis=1) / self.tau

    def rule_met(self, threshold):
        """The first k at which the stopping rule holds, as ``(earliest, latest)`` within :data:`RULE_SLACK`, or None."""
        rates = self.error_rates
        loose = np.nonzero(rates <= threshold * (1 + RULE_SLACK))[0]
        if not loose.size:
            return None
        strict = np.nonzero(rates <= threshold * (1 - RULE_SLACK))[0]
        return int(loose[0]) + 1, int(strict[0]) + 1 if strict.size else int(loose[0]) + 1


@dataclasses.dataclass(frozen=True)
class LawFit:
    """Which law a run's steps follow: ``kind`` ("pseudo-inverse" or "transpose"), the gain per step
    ``gain`` (ητ for the pseudo-inverse), the ``target`` (3,) it aims at [m] and the relative ``residual``."""

    kind: str
    gain: float
    target: np.ndarray
    residual: float


def fit_law(run):
    """The law of :mod:`this module <dqlesson.homework.history>` that explains the run's first steps, or None.

    Steps with a non-finite value or a near-singular Jacobian are left out; at least three
    steps must remain.
    """
    count = min(run.steps, FIT_STEPS)
    if count < 3:
        return None
    theta, J, t = run.theta[:count + 1], run.J[:count], run.t[:count]
    delta = np.diff(theta, axis=0)
    usable = np.all(np.isfinite(delta), axis=1) & np.all(np.isfinite(J), axis=(1, 2))
    if usable.sum() < 3:
        return None
    J, t, delta = J[usable], t[usable], delta[usable]
    s = np.linalg.svd(J, compute_uv=False)
    regular = s[:, -1] > 1e-6 * s[:, 0]
    if regular.sum() < 3 or not np.linalg.norm(delta[regular]) > 0:
        return None
    J, t, delta = J[regular], t[regular], delta[regular]
    for kind, M in (("pseudo-inverse", pseudo_inverse(J)), ("transpose", np.swapaxes(J, 1, 2))):
        M = M[:, :, :2]                                              # the arm moves in the plane: z drops out
        A = np.concatenate([-(M @ t[:, :2, None]), M], axis=2).reshape(-1, 3)
        b = delta.reshape(-1)
        x, _, rank, _ = np.linalg.lstsq(A, b, rcond=None)
        if rank < 3 or x[0] == 0:
            continue
        residual = float(np.linalg.norm(A @ x - b) / np.linalg.norm(b))
        if residual <= FIT_RESIDUAL:
            return LawFit(kind, float(x[0]), np.array([x[1] / x[0], x[2] / x[0], 0.0]), residual)
    return None


def describe_law(fit, td, eta, tau, tolerance):
    """What in a fitted law differs from the lesson's, in words; None if nothing does (or no fit).

    Parameters
    ----------
    fit : LawFit or None
    td : (3,) the task's target [m]
    eta, tau : the lesson's gain [1/s] and sampling time [s]
    tolerance : how far [m] the fitted target may be from ``td``
    """
    if fit is None:
        return None
    said = []
    if fit.kind == "transpose":
        said.append("the steps follow −ητ Jᵀ t̃ (the transpose of J), not the pseudo-inverse: use "
                    "np.linalg.pinv(J) for J⁺")
    if fit.gain < 0:
        said.append("the steps go along +J⁺ t̃, away from t_d: a sign is flipped — θ̇ = −η J⁺ (t − t_d)")
    gain, lesson = abs(fit.gain), eta * tau
    if fit.kind == "pseudo-inverse" and not math.isclose(gain, lesson, rel_tol=1e-2):
        if math.isclose(gain, eta, rel_tol=1e-2):
            said.append(f"each step moves θ by η J⁺ t̃ with η = {number_text(eta)}: the step misses its τ — "
                        f"θ_(k+1) = θ_k + τ θ̇_k")
        elif gain > 1.9:
            said.append(f"each step applies ητ ≈ {number_text(gain)}: the error is multiplied by about "
                        f"1 − ητ = {number_text(1 - gain)} per step, and from ητ near 2 on the discrete loop cannot settle "
                        f"(η = {number_text(eta)} 1/s and τ = {number_text(tau)} s give ητ = {number_text(lesson)})")
        else:
            said.append(f"each step applies ητ ≈ {number_text(gain)}, where η = {number_text(eta)} 1/s and "
                        f"τ = {number_text(tau)} s give {number_text(lesson)}: check η and τ")
    if np.linalg.norm(fit.target[:2] - np.asarray(td, dtype=float)[:2]) > tolerance:
        said.append(f"the loop aims at t_d = {vector_text(fit.target)} instead of {vector_text(td)}: check the target")
    return "; ".join(said) or None
