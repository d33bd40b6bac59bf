r"""Task-space controllers of the lesson, as pure functions returning a :class:`Trajectory`.

The control law is written once, :func:`task_velocity` and

.. math::
    \dot{\boldsymbol\theta} = J_t^{+}(\boldsymbol\theta)\,\boldsymbol v, \qquad
    \boldsymbol v = \dot{\boldsymbol t}_d - \eta(\boldsymbol t - \boldsymbol t_d),

with :math:`J_t^{+}` the (damped) pseudo-inverse of :func:`dqlesson.kinematics.pseudo_inverse`:
the open loop is η = 0, the closed loop :math:`\dot{\boldsymbol t}_d = 0`. Both controllers
follow the lesson's loops exactly (same discretisation, same stopping rule, same sample
layout) and never print, plot or sleep. Sample ``k`` of a trajectory holds the time
:math:`k\tau`, the joint values *used* in step k and the velocities of step k; the joint
values after the last step are :attr:`Trajectory.final_theta`.

Where the FKM and the Jacobian come from:

- dqlesson's own robot classes (exactly :class:`~dqlesson.robots.PlanarRobot`,
  :class:`~dqlesson.robots.OneDofPlanarRobot`, :class:`~dqlesson.robots.TwoDofPlanarRobot`)
  run the fast path: the law above with sympy's closed-form :math:`J^{+}` compiled once per
  number of joints (near a singularity, where the closed form loses digits, the SVD);
- any other robot — a subclass, or any object with ``fkm(theta)``,
  ``translation_jacobian(theta)`` and a number of joints — is run through its own methods.
  ``kinematics="methods"`` forces that path for dqlesson's robots too (the lesson's DQ
  products each step); it gives the same trajectory, only slower.

Many runs at once: :mod:`dqlesson.control_batch` (re-exported here).
"""
from __future__ import annotations

import array
import dataclasses
import functools
import math
import warnings

import numpy as np
import sympy

from . import argcheck, symbolic
from .dq import DQ, DQ_threshold
from .kinematics import SINGULAR, derive, pseudo_inverse, stack
from .robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

__all__ = ["Trajectory", "RunSettings", "RunOutcome", "StabilityWarning", "RobotMethodError", "task_velocity",
           "open_loop_velocity_control", "closed_loop_position_control", "closed_loop_outcome", "approach_rate",
           "speed_blow_up", "SPEED_GROWTH", "MAX_SAMPLES", "MEMORY_LIMIT", "run_bytes", "check_memory",
           "BatchTrajectory", "closed_loop_position_control_batch", "open_loop_velocity_control_batch"]

#: Longest run a controller accepts, so that no input can make it loop for minutes.
MAX_SAMPLES = 1_000_000
#: The most memory [bytes] a controller may use to record its runs; a run (or a batch of runs)
#: that could need more is refused with a ValueError before it starts (or, for a batch whose
#: runs stop at different steps, as soon as what it recorded would pass the limit).
MEMORY_LIMIT = 512 * 2 ** 20

#: Damping λ [m] above which the closed form's λ⁴ may overflow: larger λ always take the SVD.
_LARGEST_CLOSED_FORM_DAMPING = 1e60

#: A joint that changed by at most this much [rad] during a run did not move (rounding can
#: leave a pseudo-inverse of an exactly singular Jacobian at 1e-17 instead of 0).
STILL = 1e-9

#: Joint speeds more than this many times those of the first step count as blowing up: the one
#: criterion of :func:`speed_blow_up`, for the homework check and the closed-loop panel alike.
SPEED_GROWTH = 10.0

#: The classes whose kinematics the compiled fast path reproduces exactly.
_OWN_ROBOTS = (PlanarRobot, OneDofPlanarRobot, TwoDofPlanarRobot)


class StabilityWarning(UserWarning):
    """The gain and the sampling time are beyond the stability limit of the linearised discrete loop."""


class RobotMethodError(ValueError):
    """A robot's own ``fkm`` or ``translation_jacobian`` raised or gave an unusable answer during a run."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class RunSettings:
    """What a run was asked to do; shared by :class:`Trajectory` (numbers) and
    :class:`~dqlesson.control_batch.BatchTrajectory` (one entry per run).

    Attributes
    ----------
    tau : sampling time [s]
    damping : the damping λ of the pseudo-inverse (0 = Moore–Penrose) [m]
    td : desired translation (3,) [m] (closed loop), else None
    td_dot : desired task velocity [m/s] (open loop), else None
    eta : gain [1/s] (closed loop), else None
    threshold : the stopping rule's bound [m/s] (closed loop), else None
    """

    tau: float = 0.001
    damping: float = 0.0
    td: np.ndarray | None = None
    td_dot: np.ndarray | None = None
    eta: float | None = None
    threshold: float | None = None


@dataclasses.dataclass(frozen=True, kw_only=True)
class Trajectory(RunSettings):
    """A recorded controller run: numpy arrays with one row per sample (step), and its :class:`RunSettings`.

    Attributes
    ----------
    time : (N,) sample times k·tau [s]
    theta : (N, n) joint values used in step k [rad]
    theta_dot : (N, n) joint velocities commanded in step k [rad/s]
    t : (N, 3) end-effector translation at theta[k] [m]
    t_dot : (N, 3) achieved task velocity J(theta[k]) theta_dot[k] [m/s]
    error : (N, 3) t[k] - td (closed loop), else None
    converged : the stopping rule was met (closed loop; always True for the open loop)
    iterations : number of steps N
    td_dot : (N, 3) here, the desired task velocity per sample (open loop)
    """

    time: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    t: np.ndarray
    t_dot: np.ndarray
    error: np.ndarray | None = None
    converged: bool = True
    iterations: int = 0

    @property
    def final_theta(self) -> np.ndarray:
        """Joint values after the last step, theta[-1] + tau·theta_dot[-1]: (n,) [rad]."""
        return self.theta[-1] + self.tau * self.theta_dot[-1]

    @property
    def error_norm(self) -> np.ndarray:
        """‖t[k] − td‖ per sample (closed loop): (N,) [m]."""
        if self.error is None:
            raise ValueError("error_norm is defined for closed-loop runs (an open-loop run has no target)")
        return np.linalg.norm(self.error, axis=1)

    @property
    def velocity_gap(self) -> np.ndarray:
        """‖td_dot[k] − t_dot[k]‖ per sample (open loop): what the robot could not follow, (N,) [m/s]."""
        if self.td_dot is None:
            raise ValueError("velocity_gap is defined for open-loop runs (a closed-loop run has no desired velocity)")
        return np.linalg.norm(self.td_dot - self.t_dot, axis=1)


# ---------------------------------------------------------------------- the law, once
def task_velocity(t, td, td_dot, eta):
    r"""The task velocity the controller asks for, :math:`\dot{\boldsymbol t}_d - \eta(\boldsymbol t - \boldsymbol t_d)`.

    Works on sympy matrices (the compiled path is derived from it) and on numpy arrays
    (shape (..., 3); ``eta`` a number or (..., 1)) alike.

    >>> task_velocity(np.array([1.0, 0.0, 0.5]), np.array([0.0, 1.0, 0.0]), np.zeros(3), 2.0)
    array([-2.,  2., -1.])
    """
    return td_dot - eta * (t - td)


def _law(t, J, td, td_dot, eta, damping):
    """One step for B runs from their FKM t (B, 3) and Jacobians J (B, 3, n): rows (B, 9 + n).

    Each row is ``[t, t - td, theta_dot, J theta_dot]``, with the one pseudo-inverse.
    """
    v = task_velocity(t, td, td_dot, eta[:, None])
    theta_dot = (pseudo_inverse(J, damping) @ v[:, :, None])[:, :, 0]
    return np.concatenate([t, t - td, theta_dot, (J @ theta_dot[:, :, None])[:, :, 0]], axis=1)


@functools.lru_cache(maxsize=None)
def _compiled_step(dof: int, module: str, damped: bool):
    """The law with the closed-form pseudo-inverse, compiled: ``[t, t - td, theta_dot, J theta_dot, det]``.

    ``damped=False`` is the same expression with λ = 0 substituted before compiling (fewer
    operations per step for the common undamped run); its λ argument is then unused.
    """
    d = derive(dof)
    td = sympy.Matrix(sympy.symbols("td_x td_y td_z", real=True))
    td_dot = sympy.Matrix(sympy.symbols("td_dot_x td_dot_y td_dot_z", real=True))
    eta = sympy.Symbol("eta", nonnegative=True)
    J_pinv, gram_det = (d.J_pinv, d.gram_det) if damped else (d.J_pinv.subs(d.damping, 0), d.gram_det.subs(d.damping, 0))
    theta_dot = J_pinv * task_velocity(d.t, td, td_dot, eta)
    arguments = [*d.theta, *d.lengths, *td, *td_dot, eta, d.damping]
    return symbolic.lambdify(arguments, [*d.t, *(d.t - td), *theta_dot, *(d.J * theta_dot), gram_det], module)


def _error_speed(row, previous, tau, sqrt):
    r"""The stopping rule's quantity :math:`\|(\tilde{\boldsymbol t}_k - \tilde{\boldsymbol t}_{k-1})/\tau\|`.

    ``row`` and ``previous`` are step rows ``[t, t - td, ...]``: lists of floats, or, for B runs,
    arrays indexed by column first (``rows.T``); the error is entries 3 to 5. One order of
    operations for single and batched runs, so that both stop at the same step.
    """
    dx, dy, dz = (row[3] - previous[3]) / tau, (row[4] - previous[4]) / tau, (row[5] - previous[5]) / tau
    return sqrt(dx * dx + dy * dy + dz * dz)


# ---------------------------------------------------------------------- where the kinematics come from
class _FastPath:
    """The compiled law for one of dqlesson's own robots; SVD fallback near singularities."""

    def __init__(self, robot):
        self.chain = robot.chain
        self.dof = robot.dof
        self.singular = SINGULAR * sum(l * l for l in self.chain.lengths) ** 2

    def stepper(self, td, td_dot, eta, damping):
        """``(theta, k) -> row``, a list ``[t, t - td, theta_dot, t_dot, det]`` (10 + n numbers) for one run."""
        step, args = _compiled_step(self.dof, "math", damping > 0), (*self.chain.lengths, *td, *td_dot, eta, damping)
        inputs = [np.array([td]), np.array([td_dot]), np.array([eta]), np.array([damping])]
        singular, fallback = self.singular, self.fallback
        if damping >= _LARGEST_CLOSED_FORM_DAMPING:  # λ⁴ in the closed form would overflow: the SVD, always
            return lambda theta, k: [*fallback(np.array([theta]), *inputs)[0], math.nan]

        def evaluate(theta, k):
            try:
                out = step(*theta, *args)
                if abs(out[-1]) > singular:
                    return out
            except ZeroDivisionError:  # exactly singular: the closed form divides by the Gram determinant
                pass
            return [*fallback(np.array([theta]), *inputs)[0], math.nan]

        return evaluate

    def fallback(self, theta, td, td_dot, eta, damping):
        """The law with the SVD pseudo-inverse for B runs: rows (B, 9 + n)."""
        return _law(*self.chain.fkm_jacobian(theta), td, td_dot, eta, damping)

    def batch_step(self, theta, td, td_dot, eta, damping, k=0):
        """Step ``k`` of B runs (arrays (B, ...)): rows (B, 9 + n), as the single path computes them."""
        out = np.empty((len(theta), 10 + self.dof))
        for damped in (False, True):  # each run with the expression its single run uses
            runs = damping > 0 if damped else damping == 0
            if runs.any():
                with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                    step = _compiled_step(self.dof, "numpy", damped)
                    out[runs] = stack(step(*theta[runs].T, *self.chain.lengths, *td[runs].T, *td_dot[runs].T,
                                           eta[runs], damping[runs]), np.count_nonzero(runs))
        # NaN determinants (0/0 at an exact singularity) and huge damping take the SVD
        exact = ~((np.abs(out[:, -1]) > self.singular) & (damping < _LARGEST_CLOSED_FORM_DAMPING))
        rows = out[:, :-1]
        if exact.any():
            rows[exact] = self.fallback(theta[exact], td[exact], td_dot[exact], eta[exact], damping[exact])
        return rows


class _RobotMethods:
    """The law with the robot's own ``fkm`` and ``translation_jacobian``, answers checked each step."""

    def __init__(self, robot, dof):
        self.robot, self.dof = robot, dof
        self.shapes = {"fkm": (3,), "translation_jacobian": (3, dof)}
        self.squeezed = {name: np.zeros(shape).squeeze().shape for name, shape in self.shapes.items()}

    def _call(self, name, theta, k):
        theta = [float(v) for v in theta]
        try:
            value = getattr(self.robot, name)(theta if self.dof > 1 else theta[0])
        except Exception as exc:  # noqa: BLE001 - re-raised with the method, the step and the input named
            raise RobotMethodError(f"{self._where(name, theta, k)} raised {type(exc).__name__}: {exc}") from exc
        shape = self.shapes[name]
        if isinstance(value, DQ) and name == "fkm":
            xyz = None if value.is_symbolic else _pure_xyz(value)
            if xyz is None:
                raise RobotMethodError(f"{self._where(name, theta, k)} returned {value!r}: expected a pure "
                                       f"quaternion x î + y ĵ + z k̂")
            value = xyz
        try:
            array = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise RobotMethodError(f"{self._where(name, theta, k)} returned {value!r}: expected numbers of "
                                   f"shape {shape}") from None
        if array.shape != shape and (array.size != math.prod(shape) or array.squeeze().shape != self.squeezed[name]):
            raise RobotMethodError(f"{self._where(name, theta, k)} returned shape {array.shape}: expected {shape}")
        if not np.isfinite(array).all():
            raise RobotMethodError(f"{self._where(name, theta, k)} returned {value!r}, which is not finite")
        return array.reshape(shape)

    def _where(self, name, theta, k):
        return f"{type(self.robot).__name__}.{name}(theta) at step {k} (theta = {theta!r})"

    def rows(self, theta, td, td_dot, eta, damping, k=0):
        """One step of B runs (arrays (B, ...)) through the methods, at step ``k``."""
        t = np.array([self._call("fkm", th, k) for th in theta])
        J = np.array([self._call("translation_jacobian", th, k) for th in theta])
        return _law(t, J, td, td_dot, eta, damping)

    def stepper(self, td, td_dot, eta, damping):
        inputs = [np.array([td]), np.array([td_dot]), np.array([eta]), np.array([damping])]
        return lambda theta, k: [*self.rows(np.array([theta]), *inputs, k)[0], math.nan]

    batch_step = rows


def _dof(robot, theta0):
    """The number of joints of ``robot`` (its ``dof``, DQ Robotics' ``get_dim_configuration_space()``,
    or the length of ``theta0`` for a robot that states neither)."""
    for name in ("fkm", "translation_jacobian"):
        if not callable(getattr(robot, name, None)):
            raise TypeError(f"robot must have the methods fkm(theta) and translation_jacobian(theta); "
                            f"{robot!r} has no {name}")
    dof = getattr(robot, "dof", None)
    if dof is None and callable(getattr(robot, "get_dim_configuration_space", None)):
        dof = robot.get_dim_configuration_space()
    if dof is None:
        dof = np.size(theta0)
    return argcheck.check_count(dof, "the robot's number of joints", 1, 64)


def _source(robot, kinematics, dof):
    """The fast path for dqlesson's own robots, the robot's methods otherwise (or as asked)."""
    if isinstance(robot, PlanarRobot) and robot.is_symbolic:
        raise TypeError(f"{robot!r} has symbolic lengths; a controller needs numbers")
    if kinematics == "auto":
        return _FastPath(robot) if type(robot) in _OWN_ROBOTS else _RobotMethods(robot, dof)
    if kinematics == "compiled":
        if not isinstance(robot, PlanarRobot):
            raise ValueError(f"kinematics='compiled' needs a numeric dqlesson PlanarRobot, got {robot!r}")
        return _FastPath(robot)
    if kinematics == "methods":
        return _RobotMethods(robot, dof)
    raise ValueError(f"kinematics must be 'auto', 'compiled' or 'methods', got {kinematics!r}")


# ---------------------------------------------------------------------- input
def _pure_xyz(x):
    """The î, ĵ, k̂ coefficients (3,) of a numeric DQ that is a pure quaternion (zero real and dual
    parts within :data:`~dqlesson.dq.DQ_threshold`), else None."""
    q = x.vec8()
    return q[1:4] if abs(q[0]) < DQ_threshold and (np.abs(q[4:]) < DQ_threshold).all() else None


def _vector3(value, name, unit):
    """Three finite floats from a pure quaternion DQ or three numbers."""
    if isinstance(value, DQ):
        if value.is_symbolic:
            raise TypeError(f"{name} must be numeric, got the symbolic {value!r}")
        xyz = _pure_xyz(value)
        if xyz is None:
            raise ValueError(f"{name} must be a pure quaternion (x i + y j + z k), got {value!r}")
        value = xyz
    return argcheck.check_vector(value, 3, name, unit)


def _sample_count(t_final, tau):
    """Samples k tau in [0, t_final] (the lesson's 0:tau:t_final), bounded by MAX_SAMPLES."""
    t_final = argcheck.check_nonnegative(t_final, "t_final", "final time in s")
    steps = t_final / tau
    if not steps < MAX_SAMPLES:
        raise ValueError(f"t_final / tau = {steps:.6g} steps; at most {MAX_SAMPLES} are allowed "
                         f"(t_final <= {MAX_SAMPLES * tau:g} s for tau = {tau:g} s)")
    return math.floor(steps + 1e-9) + 1


def _max_iterations(value):
    return argcheck.check_count(value, "max_iterations", 1, MAX_SAMPLES)


def _damping(value):
    return argcheck.check_nonnegative(value, "damping", "λ of the damped pseudo-inverse, in m")


def _warn_if_unstable(eta_tau, count=None, total=None):
    """A StabilityWarning for ητ ≥ 2 (one number, or ``count`` of ``total`` runs)."""
    which = f"eta * tau = {eta_tau:g} >= 2" if count is None else f"{count} of {total} runs have eta * tau >= 2"
    warnings.warn(f"{which}: the discrete closed loop may be unstable. The limit eta*tau < 2 holds where "
                  f"J J+ = I; the 1-DoF robot turning towards a target at |t_d| sees eta |t_d| / l1 "
                  f"instead of eta, so its limit is eta*tau < 2 l1 / |t_d|", StabilityWarning, stacklevel=3)


# ---------------------------------------------------------------------- the loops
def run_bytes(steps, dof, runs=1):
    """Memory [bytes] that recording ``runs`` runs of ``steps`` steps of an n-joint robot needs at most.

    A step records 10 + 2n numbers (t, t̃, θ̇, ṫ, one spare, θ) of 8 bytes; while the record
    grows, the old and the new buffer exist at once, hence twice that.

    >>> run_bytes(10_000, 1)
    1920000
    """
    return 2 * 8 * (10 + 2 * dof) * steps * runs


def check_memory(steps, dof, runs=1, what="max_iterations"):
    """A ValueError naming ``what`` if :func:`run_bytes` exceeds :data:`MEMORY_LIMIT` (nothing is allocated)."""
    needed = run_bytes(steps, dof, runs)
    if needed > MEMORY_LIMIT:
        most = max(1, MEMORY_LIMIT // run_bytes(1, dof, runs))
        runs_text = f" for each of {runs} runs" if runs > 1 else ""
        raise ValueError(f"{what} = {steps} steps{runs_text} of a {dof}-joint robot could need {needed / 2 ** 20:.0f} MB "
                         f"to record, more than dqlesson.control.MEMORY_LIMIT = {MEMORY_LIMIT / 2 ** 20:.0f} MB: "
                         f"use at most {most} steps" + (" or fewer runs at once" if runs > 1 else ""))


def _run(evaluate, theta, tau, n_steps, dof, threshold=None):
    """Iterate theta += tau * theta_dot; returns the rows and the thetas (flat ``array('d')``, rows
    of 10 + n and n numbers: 8 bytes per number, where lists of floats take 32) and whether the
    rule stopped it."""
    rows, thetas = array.array("d"), array.array("d")
    previous, sqrt, isfinite = None, math.sqrt, math.isfinite
    for k in range(n_steps):
        out = evaluate(theta, k)
        rows.extend(out)
        thetas.extend(theta)
        theta = [a + tau * b for a, b in zip(theta, out[6:6 + dof])]
        if threshold is not None and previous is not None and _error_speed(out, previous, tau, sqrt) <= threshold:
            return rows, thetas, True
        previous = out
        if not all(map(isfinite, theta)):
            break
    return rows, thetas, False


def _columns(rows, thetas, dof):
    """The Trajectory arrays from rows (K, ≥ 9 + n) and thetas (K, n), or their flat buffers."""
    data = np.asarray(rows, dtype=float)
    theta = np.asarray(thetas, dtype=float)
    if data.ndim == 1:  # the flat records of _run
        data, theta = data.reshape(-1, 10 + dof), theta.reshape(-1, dof)
    return dict(theta=theta, t=data[:, 0:3], error=data[:, 3:6],
                theta_dot=data[:, 6:6 + dof], t_dot=data[:, 6 + dof:9 + dof])


# ---------------------------------------------------------------------- controllers
def open_loop_velocity_control(robot, theta0, td_dot, tau=0.001, t_final=0.25, *, kinematics="auto",
                               damping=0.0):
    r"""Open-loop task-space velocity control, discretised as in the lesson.

    .. math::
        \dot{\boldsymbol\theta}_k = J_t^{+}(\boldsymbol\theta_k)\operatorname{vec}_3\dot{\boldsymbol t}_d,
        \qquad \boldsymbol\theta_{k+1} = \boldsymbol\theta_k + \tau\dot{\boldsymbol\theta}_k,

    for the samples :math:`k\tau \in [0, t_{final}]` (251 samples for the lesson's 0.25 s and
    τ = 1 ms). ``td_dot`` is a pure quaternion or three numbers [m/s]. ``damping`` λ ≥ 0 [m]
    replaces :math:`J_t^{+}` by the damped pseudo-inverse (see :func:`closed_loop_position_control`).

    >>> from dqlesson.robots import OneDofPlanarRobot
    >>> run = open_loop_velocity_control(OneDofPlanarRobot(1), -3.58, [3.29, 3.7, 3.5])
    >>> run.iterations, run.theta.shape
    (251, (251, 1))
    """
    dof = _dof(robot, theta0)
    theta = list(argcheck.check_vector(theta0, dof, "theta0", " in radians"))
    td_dot = _vector3(td_dot, "td_dot", " in m/s")
    tau = argcheck.check_positive(tau, "tau", "sampling time in s")
    n = _sample_count(t_final, tau)
    check_memory(n, dof, what="t_final / tau")
    damping = _damping(damping)
    evaluate = _source(robot, kinematics, dof).stepper((0.0, 0.0, 0.0), td_dot, 0.0, damping)
    rows, thetas, _ = _run(evaluate, theta, tau, n, dof)
    cols = _columns(rows, thetas, dof)
    del cols["error"]
    n = len(cols["theta"])
    return Trajectory(time=np.arange(n) * tau, **cols, td_dot=np.tile(td_dot, (n, 1)),
                      iterations=n, tau=tau, damping=damping)


def closed_loop_position_control(robot, theta0, td, eta=200.0, tau=0.001, threshold=0.01,
                                 max_iterations=10_000, *, kinematics="auto", damping=0.0):
    r"""Closed-loop task-space position control, discretised as in the lesson.

    .. math::
        \tilde{\boldsymbol t}_k = \boldsymbol t(\boldsymbol\theta_k) - \boldsymbol t_d,\qquad
        \dot{\boldsymbol\theta}_k = -\eta J_t^{+}(\boldsymbol\theta_k)\operatorname{vec}_3\tilde{\boldsymbol t}_k,\qquad
        \boldsymbol\theta_{k+1} = \boldsymbol\theta_k + \tau\dot{\boldsymbol\theta}_k.

    The run stops after the first step k ≥ 1 in which the finite-difference error derivative
    :math:`\|(\tilde{\boldsymbol t}_k - \tilde{\boldsymbol t}_{k-1})/\tau\|` is at most
    ``threshold`` [m/s] (``converged=True``: the error has stopped changing, which is not
    always arrival), or after ``max_iterations`` steps (``converged=False``). ``td`` is a
    pure quaternion or three numbers [m].

    In the directions the robot can move the error obeys, to first order,
    :math:`\tilde{\boldsymbol t}_{k+1} \approx (1-\eta\tau)\tilde{\boldsymbol t}_k`, so the
    loop may be unstable for :math:`\eta\tau \ge 2`; a :class:`StabilityWarning` says so.
    (The 1-DoF robot sees the effective gain :math:`\eta\|\boldsymbol t_d\|/l_1`.)

    ``damping`` λ ≥ 0 [m] replaces :math:`J_t^{+}` by the damped pseudo-inverse
    :math:`J_t^T(J_tJ_t^T + \lambda^2 I)^{-1}`: λ = 0 is the Moore–Penrose path above, and
    small λ tends to it; λ > 0 keeps the joint speeds bounded (by
    :math:`\eta\|\tilde{\boldsymbol t}\|/(2\lambda)`) where :math:`J_t` loses rank, at the price
    of a slower, slightly biased approach near it.

    >>> from dqlesson.robots import OneDofPlanarRobot
    >>> run = closed_loop_position_control(OneDofPlanarRobot(1), 1.38841, [0.16, -0.78, 0])
    >>> run.converged, run.iterations, round(float(run.error_norm[-1]), 4)
    (True, 73, 0.2038)
    """
    dof = _dof(robot, theta0)
    theta = list(argcheck.check_vector(theta0, dof, "theta0", " in radians"))
    td = _vector3(td, "td", " in m")
    eta = argcheck.check_positive(eta, "eta", "control gain in 1/s")
    tau = argcheck.check_positive(tau, "tau", "sampling time in s")
    threshold = argcheck.check_positive(threshold, "threshold", "stopping threshold in m/s")
    max_iterations = _max_iterations(max_iterations)
    check_memory(max_iterations, dof)
    damping = _damping(damping)
    if eta * tau >= 2:
        _warn_if_unstable(eta * tau)
    evaluate = _source(robot, kinematics, dof).stepper(td, (0.0, 0.0, 0.0), eta, damping)
    rows, thetas, converged = _run(evaluate, theta, tau, max_iterations, dof, threshold)
    n = len(thetas) // dof
    return Trajectory(time=np.arange(n) * tau, **_columns(rows, thetas, dof), td=np.array(td), converged=converged,
                      iterations=n, tau=tau, eta=eta, threshold=threshold, damping=damping)


@dataclasses.dataclass(frozen=True)
class RunOutcome:
    """How a closed-loop run ended, in numbers (the panels turn it into sentences).

    ``converged`` and ``iterations`` as in the run; ``duration`` = iterations·τ [s] (the run's
    steps) and ``last_time`` the time of its last sample, (iterations − 1)·τ [s];
    ``final_t`` (3,) the last end-effector translation [m]; ``distance`` = ‖final_t − td‖ [m];
    ``nearest`` (3,) the reachable point nearest to td and ``gap`` its distance from td [m]
    (for the centre of a circular workspace every point of the circle is nearest: ``nearest``
    is then the one the end effector is at, and ``equidistant`` is True);
    ``out_of_reach``: the gap exceeds the tolerance; ``at_nearest``: converged at the nearest point
    without the joint speeds blowing up;
    ``started_on_target``: the first sample was already within the tolerance of td;
    ``moved``: some joint value changed by more than :data:`STILL` during the run;
    ``equilibrium``: the run stopped (converged) away from the nearest point because the
    commanded motion vanished there, :math:`J^+\tilde t = 0` — an equilibrium of the loop that
    is not the target (the error is perpendicular to every direction the end effector can move);
    ``peak_speed`` the largest joint speed ‖θ̇_k‖ [rad/s]; ``blew_up``: the joint speeds blew up
    (:func:`speed_blow_up`) — after that a run is chaotic, where it ends and whether the stopping
    rule ever holds depend on rounding, so it is neither ``at_nearest`` nor an ``equilibrium``.
    """

    converged: bool
    iterations: int
    duration: float
    final_t: np.ndarray
    distance: float
    nearest: np.ndarray
    gap: float
    out_of_reach: bool
    at_nearest: bool
    last_time: float = 0.0
    equidistant: bool = False
    started_on_target: bool = False
    moved: bool = True
    equilibrium: bool = False
    peak_speed: float = 0.0
    blew_up: bool = False


def closed_loop_outcome(robot, run, tolerance=1e-3) -> RunOutcome:
    """How a closed-loop run of ``robot`` ended.

    Parameters
    ----------
    robot : the robot of the run (its ``reach`` and ``nearest_reachable_point``).
    run : a closed-loop :class:`Trajectory` (one with a target ``td``).
    tolerance : how near [m] counts as at a point, relative to the reach for robots longer than 1 m.

    Returns
    -------
    RunOutcome
        Its joint speeds count as blown up by :func:`speed_blow_up` with the floor
        η‖t̃_0‖/reach (the speed the first command would need with the whole reach as lever).
    """
    if run.td is None:
        raise ValueError("closed_loop_outcome needs a closed-loop run (a Trajectory with a target td)")
    td, t = np.asarray(run.td, dtype=float), run.t[-1]
    tolerance = tolerance * max(1.0, float(robot.reach))
    nearest = robot.nearest_reachable_point(td)
    gap = float(np.linalg.norm(nearest - td))
    equidistant = bool(gap > tolerance and np.hypot(*td[:2]) == 0.0)
    if equidistant:  # the centre of a circle: every point of it is as near as any other
        radius = float(np.hypot(*nearest[:2]))
        direction = t[:2] / np.hypot(*t[:2]) if np.hypot(*t[:2]) > 0 else np.array([1.0, 0.0])
        nearest = np.array([*(radius * direction), 0.0])
    distance = float(np.linalg.norm(t - td))
    speeds = np.linalg.norm(run.theta_dot, axis=1)
    # a slow first step (a start near an equilibrium) is no yardstick: at least the joint speed
    # the first command η‖t̃_0‖ would need with the whole reach as its lever
    blew_up = speed_blow_up(speeds, floor=run.eta * float(np.linalg.norm(run.error[0])) / float(robot.reach)) \
        is not None
    settled = bool(run.converged and not blew_up)
    at_nearest = settled and abs(distance - gap) <= tolerance
    start = np.asarray(run.theta[0], dtype=float)
    moved = bool(max(np.abs(run.theta - start).max(), np.abs(run.final_theta - start).max()) > STILL)
    return RunOutcome(bool(run.converged), int(run.iterations), run.iterations * run.tau, t.copy(), distance,
                      nearest, gap, gap > tolerance, at_nearest, last_time=float(run.time[-1]),
                      equidistant=equidistant,
                      started_on_target=bool(np.linalg.norm(run.t[0] - td) <= tolerance), moved=moved,
                      equilibrium=settled and not at_nearest, peak_speed=float(np.max(speeds)), blew_up=blew_up)


def speed_blow_up(speeds, floor=0.0):
    r"""Where a run's joint speeds blew up: the step of the fastest, if it is more than
    :data:`SPEED_GROWTH` times the first step's speed (or ``floor``, if that is larger); the
    first step with a speed that is not finite; else None.

    The criterion of the homework check and of :func:`closed_loop_outcome`. Near a stretched
    or folded arm the pseudo-inverse divides by a vanishing singular value; a run whose speeds
    blew up is chaotic from there on (its later steps depend on the last bits of the arithmetic).

    Parameters
    ----------
    speeds : the joint-speed norms ‖θ̇_k‖ of the run's steps, the first step first, (N,) [rad/s]
        (N ≥ 1; NaN and infinity mean that the run diverged).
    floor : the least speed [rad/s] to compare with, ≥ 0: a run that starts slowly (near an
        equilibrium) and then speeds up has not blown up. 0 compares with the first step alone.

    Returns
    -------
    int or None
        The index of the step, or None (also when the first speed and ``floor`` are both 0).

    >>> speed_blow_up([200.0, 150.0, 2500.0, 40.0])
    2
    >>> speed_blow_up([200.0, 1900.0]) is None, speed_blow_up([10.0, 1900.0], floor=200.0) is None
    (True, True)
    """
    floor = argcheck.check_nonnegative(floor, "floor", "least reference speed in rad/s")
    try:
        speeds = np.asarray(speeds, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"speeds must be numbers (joint-speed norms in rad/s), got {speeds!r}") from None
    if speeds.ndim != 1 or speeds.size == 0 or np.any(speeds < 0):
        raise ValueError(f"speeds must be one non-negative joint-speed norm [rad/s] per step, shape (N,) with N >= 1; "
                         f"got shape {speeds.shape}" + (" with negative values" if np.any(speeds < 0) else ""))
    diverged = ~np.isfinite(speeds)
    if diverged.any():
        return int(np.argmax(diverged))
    reference = max(float(speeds[0]), floor)
    fastest = int(np.argmax(speeds))
    return fastest if reference > 0 and speeds[fastest] > SPEED_GROWTH * reference else None


def approach_rate(robot, td, eta):
    r"""The first-order rate [1/s] at which a closed-loop run approaches the reachable point
    nearest to ``td``, and the radius [m] of the workspace boundary it settles on (None inside).

    Inside the workspace :math:`J J^+ = I` in the plane and the error obeys
    :math:`\dot{\tilde t} = -\eta\tilde t`: the rate is η. On a circular boundary of radius r
    (the 1-DoF robot's circle r = l1, a stretched or folded chain) the arm turns as one link
    of length r, :math:`\dot\theta = (\eta\|t_d\|/r)\sin(\varphi_d - \theta)`, so near the end
    the rate is :math:`\eta\|t_d\|/r` (``robot`` needs ``nearest_reachable_point``; for
    any other robot the rate is η, which assumes :math:`JJ^+ = I`).

    >>> from dqlesson.robots import OneDofPlanarRobot
    >>> approach_rate(OneDofPlanarRobot(1.0), (0.6, 0.8, 0.0), 200.0)
    (200.0, 1.0)
    >>> approach_rate(OneDofPlanarRobot(2.0), (0.0, 1.0, 0.0), 200.0)
    (100.0, 2.0)
    """
    eta = argcheck.check_positive(eta, "eta", "control gain in 1/s")
    if not callable(getattr(robot, "nearest_reachable_point", None)):
        return eta, None
    td = _vector3(td, "td", " in m")
    nearest = robot.nearest_reachable_point(td)
    distance, radius = float(np.hypot(*td[:2])), float(np.hypot(*nearest[:2]))
    if getattr(robot, "dof", None) != 1 and float(np.linalg.norm(nearest - np.asarray(td))) == 0.0:
        return eta, None
    return eta * distance / radius, radius


from .control_batch import (BatchTrajectory, closed_loop_position_control_batch,  # noqa: E402  (re-export)
                            open_loop_velocity_control_batch)
