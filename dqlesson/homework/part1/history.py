r"""A position-control run, read from the joint values a student's loop visited, and the law its steps follow.

:func:`read_history` turns what the student passes — a θ history (N, 2) in any container,
rows or columns, or only the final θ — into numbers, by the kernel's reader; :func:`unused_rows` and
:func:`repeated_rows` find rows the loop never filled or appended twice. :class:`JudgedRun`
recomputes, with dqlesson's robot of the student's lengths, where the end effector was at every
row, the error, the step the lesson's law gives at every row,

.. math::
    \Delta\boldsymbol\theta_k = \boldsymbol\theta_{k+1} - \boldsymbol\theta_k
    = -\eta\tau\, J_t^{+}(\boldsymbol\theta_k)\,(\boldsymbol t_k - \boldsymbol t_d),

and the lesson's stopping rule. :func:`law_cause` finds out which other law the steps follow when
they do not follow this one, by the kernel's catalogue walk
(:func:`~dqlesson.homework.law.diagnose`): written as :math:`\Delta\boldsymbol\theta_k = -g\,M_k(\boldsymbol t_k - \boldsymbol t_d')`
the unknowns :math:`g` and :math:`g\boldsymbol t_d'` enter linearly, so one least-squares fit over
the first steps gives the gain per step :math:`g` (ητ in the lesson), the target
:math:`\boldsymbol t_d'` the loop aims at and the residual, for each candidate :math:`M_k`: J⁺ at
θ_k, Jᵀ, J⁺ of θ(0) reused, J⁺ of a usual Jacobian mistake, J⁺ with the error of a usual fkm
mistake; the damped pseudo-inverse gets its λ from the same steps. The walk takes the candidates
that change fewest things from the lesson's loop first; :func:`describe_law` says in words what
differs.
"""
from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from ...control_core import error_speed
from ...kinematics import pseudo_inverse
from ..fault import call
from ..law import FIT_RESIDUAL, LAW_RTOL, Candidate, damped_fit, diagnose, law_gaps, name_factor
from ..report import number_text, vector_text
from ..series import Series, as_array, float_type, read_rows
from .mistakes import FKM_MISTAKES, JACOBIAN_MISTAKES, reference

__all__ = ["read_history", "unused_rows", "repeated_rows", "JudgedRun", "LawFit", "law_cause", "describe_law",
           "HISTORY_NAME", "LAW_RTOL", "LAW_ATOL"]

#: The name the homework gives the θ history.
HISTORY_NAME = "theta_history"
#: Absolute slack on a step [rad]: the rounding of θ itself.
LAW_ATOL = 1e-12
#: Steps fitted by :func:`law_cause` (the first ones, where the law shows most clearly).
FIT_STEPS = 100
#: Steps fitted with the laws of the usual mistakes of part 1 (each costs an fkm or a Jacobian per step).
CATALOGUE_STEPS = 20
#: Relative slack on the stopping rule's threshold (the student's fkm rounds differently).
RULE_SLACK = 1e-6


def read_history(result):
    """The joint values of a run, by the kernel's reader: ``(series, final θ (2,) or None)``.

    Parameters
    ----------
    result : object
        A θ history with θ(0) first, as :func:`~dqlesson.homework.series.read_rows` reads it (a
        list of pairs, an array (N, 2) or (2, N), rows that are columns (N, 2, 1)); an object with
        ``theta`` (N, 2) and ``final_theta`` (2,), as a trajectory class of the student's own may
        have (its final θ appended); or only the final θ, (2,) or (2, 1).

    Returns
    -------
    (Series, numpy.ndarray or None)
        The rows read (``series.rows`` None and ``series.problem`` set when they could not be),
        and the final θ when ``result`` was only that (``series.rows`` is then None, with no problem).
    """
    if not hasattr(result, "theta"):
        final, problem = as_array(result)
        if problem is None and final.shape in ((2,), (2, 1)):
            return Series(None, float_type(result)), final.reshape(2)
    series = read_rows(result, 2, name=HISTORY_NAME, attribute="theta")
    if series.rows is not None and hasattr(result, "final_theta"):
        ok, final = call(lambda: np.asarray(result.final_theta, dtype=float).reshape(2))
        if not ok:
            return dataclasses.replace(series, rows=None, problem=f"{HISTORY_NAME}.final_theta is not 2 numbers: "
                                                                  f"{final}"), None
        series.rows = np.vstack([series.rows, final])
    return series, None


def unused_rows(history):
    """Where the trailing rows that a preallocated array kept start, and what they hold: ``(m, "0" or "NaN")`` or None.

    Rows ``m`` to the end are all exactly zero, or all NaN, after a row that is neither (a loop
    that stops on its rule fills only the first rows of ``np.zeros((max_iterations + 1, 2))``).
    """
    for kind, unused in (("0", np.all(history == 0, axis=1)), ("NaN", np.all(np.isnan(history), axis=1))):
        used = np.nonzero(~unused)[0]
        if used.size and used[-1] < len(history) - 1 and np.all(np.isfinite(history[used[-1]])):
            return int(used[-1]) + 1, kind
    return None


def repeated_rows(history, law_steps):
    """Rows ``k`` that repeat row ``k − 1`` exactly where the law moves θ (``law_steps`` (N − 1, 2)): an array of k."""
    same = np.all(history[1:] == history[:-1], axis=1)
    moving = np.linalg.norm(law_steps, axis=1) > LAW_ATOL
    return np.nonzero(same & moving)[0] + 1


@dataclasses.dataclass
class JudgedRun:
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
    dtype: object = np.float64
    kinematics: tuple = None

    def __post_init__(self):
        """``kinematics``: ``(t (N, 3), J (N, 3, 2))`` of the student's own robot at the rows, when the
        run is judged with it; dqlesson's robot of lengths ``l1``, ``l2`` otherwise."""
        self.t, self.J = (reference(self.l1, self.l2).chain.fkm_jacobian(self.theta) if self.kinematics is None
                          else self.kinematics)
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
        return error_speed(self.error[1:].T, self.error[:-1].T, self.tau)

    def law_steps(self, eta, damping=0.0):
        """The steps −ητ J⁺_λ(θ_k) t̃_k the law gives at rows 0 … N − 2, (N − 1, 2) [rad]."""
        return law_step(self.J[:-1], self.error[:-1], eta * self.tau, damping)

    def law_gaps(self, eta, damping=0.0):
        """Per step, how far the step is from the law's, relative to the law's step size (N − 1,); the
        kernel's :func:`~dqlesson.homework.law.law_gaps` (slack from the rounding of the run's float type)."""
        return law_gaps(self.theta, self.law_steps(eta, damping), self.dtype, LAW_RTOL) * LAW_RTOL

    def rule_met(self, threshold):
        """The first k at which the stopping rule holds, as ``(earliest, latest)`` within :data:`RULE_SLACK`, or None."""
        rates = self.error_rates
        loose = np.nonzero(rates <= threshold * (1 + RULE_SLACK))[0]
        if not loose.size:
            return None
        strict = np.nonzero(rates <= threshold * (1 - RULE_SLACK))[0]
        return int(loose[0]) + 1, int(strict[0]) + 1 if strict.size else int(loose[0]) + 1

    def rule_after_end(self, eta, threshold, limit, damping=0.0):
        """The step at which the stopping rule would first hold had the law run on from the last row, or None.

        At most ``limit`` steps in all (the loop's bound on the steps).
        """
        chain = reference(self.l1, self.l2).chain
        theta, previous = self.theta[-1], self.error[-1]
        for k in range(self.steps + 1, limit + 1):
            t, J = chain.fkm_jacobian(theta)
            theta = theta + law_step(J, t - self.td, eta * self.tau, damping)
            error = chain.fkm_jacobian(theta)[0] - self.td
            if error_speed(error, previous, self.tau, math.sqrt) <= threshold:
                return k
            previous = error
        return None


def law_step(J, error, step_gain, damping=0.0):
    """−step_gain · J⁺_λ · error for one Jacobian (3, 2) or a stack (…, 3, 2), errors (…, 3)."""
    with np.errstate(invalid="ignore"):
        return -step_gain * (pseudo_inverse(np.nan_to_num(J), damping) @ error[..., None])[..., 0]


@dataclasses.dataclass(frozen=True)
class LawFit:
    """Which law a run's steps follow.

    ``kind`` is "pseudo-inverse", "transpose" (Jᵀ for J⁺), "frozen" (J⁺ of θ(0) at every step),
    "damped", "same joints" (θ̇ one number, both joints alike), "jacobian" or "fkm" (the law with
    a usual mistake of part 1, named in ``detail``); ``step_gain`` is the gain per step (ητ in the
    lesson), ``target`` (3,) the target it aims at [m], ``residual`` how well it fits (relative),
    ``detail`` λ for "damped", the mistake's description for "jacobian" and "fkm".
    """

    kind: str
    step_gain: float
    target: np.ndarray
    residual: float
    detail: object = None


def _bases(M, t):
    """The bases of Δθ_k = −g M_k (t_k − t') in the plane, with the unknowns g, g t'_x, g t'_y: −M t, M x̂, M ŷ."""
    M = M[:, :, :2]                                              # the arm moves in the plane: z drops out
    return [-(M @ t[:, :2, None])[..., 0], M[:, :, 0], M[:, :, 1]]


def _damped_fit(J, error, delta, td):
    """The damped pseudo-inverse's LawFit, its gain and λ read from the steps (the kernel's
    :func:`~dqlesson.homework.law.damped_fit` in the plane, where the arm moves), or None."""
    fit = damped_fit(J[:, :2], error[:, :2], delta)
    if fit is None:
        return None
    step_gain, damping = fit
    residual = np.linalg.norm(delta - law_step(J, error, step_gain, damping)) / np.linalg.norm(delta)
    return LawFit("damped", step_gain, np.asarray(td, dtype=float), float(residual), damping)


class _NoFit(Exception):
    """A candidate law that cannot be fitted to these steps (the damped one without three usable directions)."""


def _padded(values, rows, count):
    """``values`` at ``rows`` of ``count`` steps, NaN at the others (steps a candidate does not judge)."""
    full = np.full((count, *values.shape[1:]), np.nan)
    full[rows] = values
    return full


def _linear(kind, detail, bases):
    """A candidate of the form Δθ_k = −g M_k (t_k − t'): ``(kind, bases, scaled, law)``, ``law(c)`` its LawFit."""
    return kind, functools.cache(bases), True, lambda c: LawFit(kind, float(c[0]), np.array([c[1] / c[0], c[2] / c[0],
                                                                                          0.0]), 0.0, detail)


def _candidates(run, rows, J, t, delta, damping):
    """Part 1's catalogue of laws, the likeliest first: J⁺ with its own gain and target, Jᵀ, J⁺ of θ(0) reused,
    the damped J⁺ (its gain and λ fitted), then J⁺ of each usual Jacobian mistake and J⁺ with each usual fkm
    mistake's error (those on the first :data:`CATALOGUE_STEPS` steps only). Each is ``(kind, steps, scaled,
    law)``: ``steps`` computes (once) the steps or bases, ``law(c)`` the LawFit for the fitted coefficients."""
    found = [_linear("pseudo-inverse", None, lambda: _bases(pseudo_inverse(J, damping), t)),
             _linear("transpose", None, lambda: _bases(np.swapaxes(J, 1, 2), t)),
             _linear("frozen", None, lambda: _bases(np.broadcast_to(pseudo_inverse(run.J[0], damping),
                                                                    (len(J), 2, 3)), t))]
    damped_fit = functools.cache(lambda: _damped_fit(J, t - run.td, delta, run.td))

    def damped():
        fit = damped_fit()
        if fit is None:
            raise _NoFit
        return law_step(J, t - run.td, fit.step_gain, fit.detail)

    found.append(("damped", damped, False, lambda c: damped_fit()))
    few = np.arange(min(CATALOGUE_STEPS, len(rows)))
    for kind, mistakes in (("jacobian", JACOBIAN_MISTAKES), ("fkm", FKM_MISTAKES)):
        for name, model in mistakes:
            def bases(model=model, kind=kind):
                try:
                    wrong = np.array([model(run.l1, run.l2, a, b) for a, b in run.theta[rows[few]]], dtype=float)
                except Exception as error:  # noqa: BLE001 — a model that cannot say is no candidate
                    raise _NoFit from error
                M, error = (pseudo_inverse(wrong, damping), t[few]) if kind == "jacobian" else \
                    (pseudo_inverse(J[few], damping), wrong)
                return [_padded(b, few, len(rows)) for b in _bases(M, error)]
            found.append(_linear(kind, name.split(":")[0], bases))
    return found


def _explains(delta):
    """The catalogue's test: steps explain ``delta`` when they fit it to :data:`FIT_RESIDUAL` on the steps they
    judge (their finite rows)."""
    def fits(steps):
        judged = np.all(np.isfinite(steps), axis=1)
        return bool(np.linalg.norm(delta[judged] - steps[judged]) <= FIT_RESIDUAL * np.linalg.norm(delta[judged]))
    return fits


def law_cause(run, eta, tolerance, damping=0.0):
    """What in the loop's first steps differs from the lesson's law ``eta``, ``damping`` (and the run's τ and
    target, within ``tolerance`` [m]), in words, or None (no candidate explains the steps, or nothing differs).

    The kernel's catalogue walk (:func:`~dqlesson.homework.law.diagnose`) over :func:`_candidates`: a
    candidate explains the steps when it fits them to :data:`FIT_RESIDUAL`; the walk takes the candidates that
    change one thing from the lesson's loop (the kind of law, the gain or the target) first, then two, then three
    (a usual mistake of part 1 is one change: its kind). Steps with a non-finite value or a near-singular
    Jacobian are left out; at least three steps must remain (a shorter run is fitted by its gain alone).
    """
    count = min(run.steps, FIT_STEPS)
    if count < 3:
        return _short_run_cause(run, eta, damping, tolerance)
    delta = np.diff(run.theta[:count + 1], axis=0)
    J, t = run.J[:count], run.t[:count]
    usable = np.all(np.isfinite(delta), axis=1) & np.all(np.isfinite(J), axis=(1, 2))
    if usable.sum() >= 3:
        s = np.linalg.svd(J[usable], compute_uv=False)
        usable[usable] = s[:, -1] > 1e-6 * s[:, 0]
    if usable.sum() < 3 or not np.linalg.norm(delta[usable]) > 0:
        return None
    rows = np.nonzero(usable)[0]
    J, t, delta = J[rows], t[rows], delta[rows]
    if np.allclose(delta[:, 0], delta[:, 1], rtol=1e-9, atol=LAW_ATOL):
        return describe_law(LawFit("same joints", math.nan, run.td, 0.0), run.td, eta, run.tau, tolerance)
    candidates = _candidates(run, rows, J, t, delta, damping)

    def catalogue(changes):
        for kind, steps, scaled, law in candidates:
            def words(c, law=law):
                fit = law(c)
                if _differences(fit, run.td, eta, run.tau, tolerance) != changes:
                    return None
                return describe_law(fit, run.td, eta, run.tau, tolerance) or ""
            yield Candidate(kind, steps, words, scaled=scaled)

    for changes in range(4):
        found = diagnose(delta, catalogue(changes), _explains(delta), errors=(_NoFit,))
        if found is not None:
            return found.message or None
    return None


def _short_run_cause(run, eta, damping, tolerance):
    """For a run too short to fit a law: the gain's cause, if every step is the law's step scaled by one factor."""
    delta, law = np.diff(run.theta, axis=0), run.law_steps(eta, damping)
    if not np.all(np.isfinite(delta)):
        return None
    found = diagnose(delta, [Candidate("gain", law, lambda c: describe_law(
        LawFit("pseudo-inverse", c * eta * run.tau, run.td, 0.0), run.td, eta, run.tau, tolerance) or "", scaled=True)],
        _explains(delta))
    return found.message or None if found else None


def _differences(fit, td, eta, tau, tolerance):
    """How many things a fitted law changes from the lesson's (the kind, the gain, the target): the fewest explain best."""
    gain_off = fit.kind != "transpose" and not math.isclose(fit.step_gain, eta * tau, rel_tol=1e-2)
    target_off = np.linalg.norm(fit.target[:2] - np.asarray(td, dtype=float)[:2]) > tolerance
    return (fit.kind != "pseudo-inverse") + gain_off + target_off


def _rounded(x):
    """``x`` to 3 significant digits, as a message writes it."""
    return number_text(float(f"{x:.3g}"))


def _gain_text(step_gain, eta, tau):
    """What a gain per step other than ητ means, or None if it is ητ (within 1 %)."""
    lesson = eta * tau
    named = ((eta * tau, ""), (eta, "τ is missing: θ_(k+1) = θ_k + τ θ̇_k"),
             (eta * tau * tau, "τ is applied twice"), (tau, "η is missing: θ̇ = −η J⁺ t̃"),
             (tau * tau, "τ stands where η belongs: θ̇ = −η J⁺ t̃ (η and τ swapped?)"),
             (eta * eta * tau, "η is applied twice"))
    found = name_factor(step_gain, named, negative="the steps go along +J⁺ t̃, away from t_d: a sign is flipped "
                                              "(θ̇ = −η J⁺ t̃)")
    if found is not None:
        return found or None                  # "": the lesson's own gain
    text = (f"your steps use η ≈ {_rounded(step_gain / tau)} 1/s (ητ ≈ {_rounded(step_gain)}); the task asks "
            f"η = {number_text(eta)} (ητ = {number_text(lesson)})")
    return text + ": from ητ ≈ 2 on the loop cannot settle" if step_gain > 1.9 else text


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
    if fit.kind == "same joints":
        return ("both joints move by the same amount at every step: θ̇ is one number (the 1-DoF loop's [0]?) — "
                "θ̇ = −η J⁺ t̃ has one entry per joint")
    said = {"transpose": lambda: "the steps follow Jᵀ t̃, not J⁺ t̃: use np.linalg.pinv(J)",
            "frozen": lambda: "J⁺ of θ(0) is used at every step: compute J and J⁺ inside the loop, at the current θ",
            "damped": lambda: (f"the steps follow the damped pseudo-inverse with λ ≈ {fit.detail:.2g}: the task asks "
                               f"J⁺ (np.linalg.pinv); pass damping={fit.detail:.2g} if yours asks for it"),
            "jacobian": lambda: f"the steps follow J⁺ of a wrong Jacobian ({fit.detail}): fix translation_jacobian",
            "fkm": lambda: f"the error uses a wrong fkm ({fit.detail}): fix fkm"}
    said = [said[fit.kind]()] if fit.kind in said else []
    if fit.kind != "transpose":
        gain_words = _gain_text(fit.step_gain, eta, tau)
        said += [gain_words] if gain_words else []
    if fit.kind != "damped" and np.linalg.norm(fit.target[:2] - np.asarray(td, dtype=float)[:2]) > tolerance:
        said.append(f"the loop aims at t_d = {vector_text(fit.target)}, not {vector_text(td)}")
    return "; ".join(said) or None
