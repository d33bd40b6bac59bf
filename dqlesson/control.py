r"""Task-space controllers of the lesson, as pure functions returning a :class:`Trajectory`.

Both controllers follow the lesson's loops exactly (same discretisation, same stopping rule,
same sample layout) and never print, plot or sleep. Sample ``k`` of a trajectory holds the
time :math:`k\tau`, the joint values *used* in step k, and the velocities of step k; the
joint values after the last step are :attr:`Trajectory.final_theta`.

Each step needs the FKM, the translation Jacobian and its pseudo-inverse. By default they
come from the robot's compiled fast path (derived once by sympy); ``kinematics="dq"``
computes them each step as the lesson does — DQ products, the Jacobian method and numpy's
SVD ``pinv`` — which gives the same trajectory, only slower.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import numbers
import warnings

import numpy as np

from .dq import DQ, is_pure, vec3
from .robots import check_finite_vector

__all__ = ["Trajectory", "open_loop_velocity_control", "closed_loop_position_control",
           "StabilityWarning", "BatchTrajectory", "closed_loop_position_control_batch",
           "open_loop_velocity_control_batch"]

#: Longest run a controller accepts, so that no input can make it loop for minutes.
MAX_SAMPLES = 1_000_000


class StabilityWarning(UserWarning):
    """The gain and sampling time are beyond the discrete closed loop's stability limit."""


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """A recorded controller run: numpy arrays with one row per sample (step).

    Attributes
    ----------
    time : (N,) sample times k·tau [s]
    theta : (N, n) joint values used in step k [rad]
    theta_dot : (N, n) joint velocities commanded in step k [rad/s]
    t : (N, 3) end-effector translation at theta[k] [m]
    t_dot : (N, 3) achieved task velocity J(theta[k]) theta_dot[k] [m/s]
    td_dot : (N, 3) desired task velocity (open loop), else None
    td : (3,) desired translation (closed loop), else None
    error : (N, 3) t[k] - td (closed loop), else None
    converged : the stopping rule was met (closed loop; always True for the open loop)
    iterations : number of steps N
    tau, eta, threshold : the parameters of the run (eta, threshold None for the open loop)
    damping : the damping λ of the pseudo-inverse (0 = Moore–Penrose) [m]
    """

    time: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    t: np.ndarray
    t_dot: np.ndarray
    td_dot: np.ndarray | None = None
    td: np.ndarray | None = None
    error: np.ndarray | None = None
    converged: bool = True
    iterations: int = 0
    tau: float = 0.001
    eta: float | None = None
    threshold: float | None = None
    damping: float = 0.0

    @property
    def final_theta(self) -> np.ndarray:
        """Joint values after the last step, theta[-1] + tau·theta_dot[-1]."""
        return self.theta[-1] + self.tau * self.theta_dot[-1]

    @property
    def error_norm(self) -> np.ndarray:
        """‖t[k] − td‖ per sample (closed loop)."""
        return np.linalg.norm(self.error, axis=1)


# ---------------------------------------------------------------------- input checks
def _positive(value, name, meaning):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} ({meaning}) must be a positive, finite number (0 < {name} < inf), got {value!r}")
    return float(value)


def _sample_count(t_final, tau):
    """Samples k tau in [0, t_final] (the lesson's 0:tau:t_final), bounded by MAX_SAMPLES."""
    if isinstance(t_final, bool) or not isinstance(t_final, numbers.Real) or not math.isfinite(t_final) or t_final < 0:
        raise ValueError(f"t_final must be a finite time of at least 0 s, got {t_final!r}")
    n = math.floor(t_final / tau + 1e-9) + 1
    if n > MAX_SAMPLES:
        raise ValueError(f"t_final / tau = {t_final / tau:.6g} steps; at most {MAX_SAMPLES} are allowed")
    return n


def _max_iterations(value):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 1 <= value <= MAX_SAMPLES:
        raise ValueError(f"max_iterations must be a whole number in [1, {MAX_SAMPLES}], got {value!r}")
    return int(value)


def _vector3(value, name, unit):
    """Three finite floats from a pure quaternion DQ or three numbers."""
    if isinstance(value, DQ):
        if value.is_symbolic:
            raise TypeError(f"{name} must be numeric, got the symbolic {value!r}")
        if not (is_pure(value) and value.D() == 0):
            raise ValueError(f"{name} must be a pure quaternion (x i + y j + z k), got {value!r}")
        value = vec3(value)
    return check_finite_vector(value, 3, name, unit)


def _stepper(robot, kinematics, td, td_dot, eta):
    """``theta -> [t, t - td, theta_dot, t_dot, ...]`` for v = td_dot - eta (t - td)."""
    if kinematics == "compiled":
        return robot.kinematics.stepper(td, td_dot, eta)
    if kinematics == "dq":
        td, td_dot = DQ(list(td)), DQ(list(td_dot))

        def evaluate(theta):
            t = robot.fkm(list(theta))
            J = np.asarray(robot.translation_jacobian(list(theta)), dtype=float)
            error = t - td
            theta_dot = np.linalg.pinv(J) @ vec3(td_dot - eta * error)
            return [*vec3(t), *vec3(error), *theta_dot, *(J @ theta_dot)]

        return evaluate
    raise ValueError(f"kinematics must be 'compiled' or 'dq', got {kinematics!r}")


def _damping(value):
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value < 0:
        raise ValueError(f"damping (λ of the damped pseudo-inverse, in m) must be a finite number >= 0, got {value!r}")
    return float(value)


def _damped_stepper(robot, kinematics, td, td_dot, eta, damping):
    r"""Like :func:`_stepper`, with the damped pseudo-inverse :math:`J^T(JJ^T + \lambda^2 I)^{-1}`.

    A planar Jacobian has a zero z row, so :math:`JJ^T + \lambda^2 I` is block diagonal and only
    its 2×2 xy block needs inverting (closed form, plain floats); z contributes nothing.
    """
    n, lam2 = robot.dof, damping * damping
    if kinematics == "compiled":
        fkm_jacobian = robot.kinematics._fkm_jacobian
        lengths = robot.kinematics.lengths

        def kinematics_at(theta):
            out = fkm_jacobian(*theta, *lengths)
            return out[:3], out[3:3 + n], out[3 + n:3 + 2 * n]
    elif kinematics == "dq":
        def kinematics_at(theta):
            t = vec3(robot.fkm(list(theta)))
            J = np.asarray(robot.translation_jacobian(list(theta)), dtype=float)
            return list(t), list(J[0]), list(J[1])
    else:
        raise ValueError(f"kinematics must be 'compiled' or 'dq', got {kinematics!r}")

    def evaluate(theta):
        t, jx, jy = kinematics_at(theta)
        error = [t[0] - td[0], t[1] - td[1], t[2] - td[2]]
        vx, vy = td_dot[0] - eta * error[0], td_dot[1] - eta * error[1]
        a = sum(x * x for x in jx) + lam2          # M = A Aᵀ + λ² I (2×2, symmetric)
        b = sum(x * y for x, y in zip(jx, jy))
        d = sum(y * y for y in jy) + lam2
        det = a * d - b * b
        wx, wy = (d * vx - b * vy) / det, (a * vy - b * vx) / det   # M⁻¹ v
        theta_dot = [x * wx + y * wy for x, y in zip(jx, jy)]       # Aᵀ M⁻¹ v
        t_dot = [sum(x * q for x, q in zip(jx, theta_dot)), sum(y * q for y, q in zip(jy, theta_dot)), 0.0]
        return [*t, *error, *theta_dot, *t_dot]

    return evaluate


def _run(evaluate, theta, tau, n_steps, dof, stop=None):
    """Iterate theta += tau * theta_dot; returns the rows and whether ``stop`` ended the run."""
    rows, thetas = [], []
    for k in range(n_steps):
        out = evaluate(theta)
        rows.append(out)
        thetas.append(theta)
        theta = [a + tau * b for a, b in zip(theta, out[6:6 + dof])]
        if stop is not None and k and stop(out, rows[-2]):
            return rows, thetas, True
        if not all(map(math.isfinite, theta)):
            break
    return rows, thetas, False


def _columns(rows, thetas, dof):
    data = np.array([r[:9 + dof] for r in rows], dtype=float)
    return dict(theta=np.array(thetas, dtype=float), t=data[:, 0:3], error=data[:, 3:6],
                theta_dot=data[:, 6:6 + dof], t_dot=data[:, 6 + dof:9 + dof])


# ---------------------------------------------------------------------- controllers
def open_loop_velocity_control(robot, theta0, td_dot, tau=0.001, t_final=0.25, *, kinematics="compiled",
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
    (251, 251, 1)
    """
    theta = list(robot._theta(theta0))
    td_dot = _vector3(td_dot, "td_dot", " in m/s")
    tau = _positive(tau, "tau", "sampling time in s")
    n = _sample_count(t_final, tau)
    damping = _damping(damping)
    evaluate = (_damped_stepper(robot, kinematics, (0.0, 0.0, 0.0), td_dot, 0.0, damping) if damping
                else _stepper(robot, kinematics, (0.0, 0.0, 0.0), td_dot, 0.0))
    rows, thetas, _ = _run(evaluate, theta, tau, n, robot.dof)
    cols = _columns(rows, thetas, robot.dof)
    del cols["error"]
    return Trajectory(time=np.arange(len(rows)) * tau, **cols, td_dot=np.tile(td_dot, (len(rows), 1)),
                      iterations=len(rows), tau=tau, damping=damping)


def closed_loop_position_control(robot, theta0, td, eta=200.0, tau=0.001, threshold=0.01,
                                 max_iterations=10_000, *, kinematics="compiled", damping=0.0):
    r"""Closed-loop task-space position control, discretised as in the lesson.

    .. math::
        \tilde{\boldsymbol t}_k = \boldsymbol t(\boldsymbol\theta_k) - \boldsymbol t_d,\qquad
        \dot{\boldsymbol\theta}_k = -\eta J_t^{+}(\boldsymbol\theta_k)\operatorname{vec}_3\tilde{\boldsymbol t}_k,\qquad
        \boldsymbol\theta_{k+1} = \boldsymbol\theta_k + \tau\dot{\boldsymbol\theta}_k.

    The run stops after the first step k ≥ 1 in which the finite-difference error derivative
    :math:`\|(\tilde{\boldsymbol t}_k - \tilde{\boldsymbol t}_{k-1})/\tau\|` is at most
    ``threshold`` [m/s] (``converged=True``), or after ``max_iterations`` steps
    (``converged=False``). ``td`` is a pure quaternion or three numbers [m].

    The linearised error obeys :math:`\tilde{\boldsymbol t}_{k+1} = (1-\eta\tau)\tilde{\boldsymbol t}_k`
    in the directions the robot can move, so the loop converges only for
    :math:`0 < \eta\tau < 2`; beyond that a :class:`StabilityWarning` is issued. (For the
    1-DoF robot the joint sees the effective gain :math:`\eta\|\boldsymbol t_d\|/l_1`, so a
    target inside the circle tolerates a little more and one outside a little less.)

    ``damping`` λ ≥ 0 [m] replaces :math:`J_t^{+}` by the damped pseudo-inverse
    :math:`J_t^T(J_tJ_t^T + \lambda^2 I)^{-1}`: λ = 0 is the Moore–Penrose path above, exactly;
    λ > 0 keeps the joint speeds bounded (by :math:`\eta\|\tilde{\boldsymbol t}\|/(2\lambda)`) where
    :math:`J_t` loses rank, at the price of a slower, slightly biased approach near it.
    """
    theta = list(robot._theta(theta0))
    td = _vector3(td, "td", " in m")
    eta = _positive(eta, "eta", "control gain in 1/s")
    tau = _positive(tau, "tau", "sampling time in s")
    threshold = _positive(threshold, "threshold", "stopping threshold in m/s")
    max_iterations = _max_iterations(max_iterations)
    if eta * tau >= 2:
        warnings.warn(f"eta * tau = {eta * tau:g} >= 2: the discrete closed loop is unstable "
                      f"(it converges only for 0 < eta*tau < 2); expect converged=False",
                      StabilityWarning, stacklevel=2)
    damping = _damping(damping)
    evaluate = (_damped_stepper(robot, kinematics, td, (0.0, 0.0, 0.0), eta, damping) if damping
                else _stepper(robot, kinematics, td, (0.0, 0.0, 0.0), eta))

    def settled(out, previous):
        # the lesson's rule: norm of the finite-difference error derivative
        speed = math.sqrt(((out[3] - previous[3]) / tau) ** 2 + ((out[4] - previous[4]) / tau) ** 2
                          + ((out[5] - previous[5]) / tau) ** 2)
        return speed <= threshold

    rows, thetas, converged = _run(evaluate, theta, tau, max_iterations, robot.dof, settled)
    cols = _columns(rows, thetas, robot.dof)
    n = len(rows)
    return Trajectory(time=np.arange(n) * tau, **cols, td=np.array(td), converged=converged,
                      iterations=n, tau=tau, eta=eta, threshold=threshold, damping=damping)


# ---------------------------------------------------------------------- batched runs
@dataclasses.dataclass(frozen=True, eq=False)
class BatchTrajectory:
    """B controller runs stepped together; run b is what the one-at-a-time controller returns.

    Per run (shape (B, ...)): ``iterations``, ``converged``, ``final_theta`` (B, n), the
    inputs ``td`` (B, 3) (closed loop) or ``td_dot`` (B, 3) (open loop), ``tau``, ``eta``,
    ``damping`` (B,). The histories ``time`` (K, B), ``theta`` (K, B, n), ``theta_dot``,
    ``t``, ``t_dot``, ``error`` (K, B, 3) have K = max(iterations) samples and are built on
    first use; after a run stops its rows repeat its last sample (the run is frozen).
    :meth:`run` gives one run as a :class:`Trajectory`.
    """

    iterations: np.ndarray
    converged: np.ndarray
    final_theta: np.ndarray
    tau: np.ndarray
    damping: np.ndarray
    td: np.ndarray | None = None
    td_dot: np.ndarray | None = None
    eta: np.ndarray | None = None
    threshold: float | None = None
    #: per step: (indices of the runs still going, their theta (b, n), their rows (b, 9 + n))
    steps: tuple = dataclasses.field(default=(), repr=False)

    @property
    def size(self) -> int:
        """The number of runs B."""
        return len(self.iterations)

    def run(self, b) -> Trajectory:
        """Run ``b`` as the :class:`Trajectory` the one-at-a-time controller gives."""
        b = int(b) if isinstance(b, numbers.Integral) and not isinstance(b, bool) else b
        if not isinstance(b, int) or not -self.size <= b < self.size:
            raise ValueError(f"run index must be a whole number in [0, {self.size}), got {b!r}")
        b %= self.size
        n = int(self.iterations[b])
        thetas, rows = [], []
        for index, theta, out in self.steps[:n]:
            j = np.searchsorted(index, b)
            thetas.append(theta[j])
            rows.append(out[j])
        cols = _columns(rows, thetas, self.final_theta.shape[1])
        tau = float(self.tau[b])
        if self.td is None:
            del cols["error"]
            return Trajectory(time=np.arange(n) * tau, **cols, td_dot=np.tile(self.td_dot[b], (n, 1)),
                              iterations=n, tau=tau)
        return Trajectory(time=np.arange(n) * tau, **cols, td=self.td[b].copy(), converged=bool(self.converged[b]),
                          iterations=n, tau=tau, eta=float(self.eta[b]), threshold=self.threshold,
                          damping=float(self.damping[b]))

    def _history(self, columns):
        K, B = int(self.iterations.max()), self.size
        width = columns.stop - columns.start if isinstance(columns, slice) else self.final_theta.shape[1]
        out = np.empty((K, B, width))
        for k, (index, theta, rows) in enumerate(self.steps):
            out[k, index] = theta if columns is None else rows[:, columns]
        # frozen runs: sample k of run b is sample min(k, iterations[b] - 1)
        last = np.minimum(np.arange(K)[:, None], self.iterations[None, :] - 1)
        return out[last, np.arange(B)[None, :]]

    @functools.cached_property
    def time(self) -> np.ndarray:
        """(K, B) sample times k·tau [s] (frozen after each run stops)."""
        k = np.minimum(np.arange(int(self.iterations.max()))[:, None], self.iterations[None, :] - 1)
        return k * self.tau[None, :]

    @functools.cached_property
    def theta(self) -> np.ndarray:
        """(K, B, n) joint values used in step k [rad]."""
        return self._history(None)

    @functools.cached_property
    def t(self) -> np.ndarray:
        """(K, B, 3) end-effector translation [m]."""
        return self._history(slice(0, 3))

    @functools.cached_property
    def error(self) -> np.ndarray:
        """(K, B, 3) t − td [m] (closed loop)."""
        return self._history(slice(3, 6)) if self.td is not None else None

    @functools.cached_property
    def theta_dot(self) -> np.ndarray:
        """(K, B, n) commanded joint velocities [rad/s]."""
        n = self.final_theta.shape[1]
        return self._history(slice(6, 6 + n))

    @functools.cached_property
    def t_dot(self) -> np.ndarray:
        """(K, B, 3) achieved task velocities J theta_dot [m/s]."""
        n = self.final_theta.shape[1]
        return self._history(slice(6 + n, 9 + n))

    @property
    def error_norm(self) -> np.ndarray:
        """(K, B) ‖t − td‖ [m] (closed loop)."""
        return np.linalg.norm(self.error, axis=-1)


def _batch(value, width, name, unit, batch_axis=True):
    """``value`` as a float array (B, width) (or (B,) for width None), B = 1 for one value."""
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be real number(s){unit}, got {value!r}") from None
    if width is None:
        if array.ndim > 1:
            raise ValueError(f"{name} must be one number or one per run (shape (B,)){unit}, got shape {array.shape}")
        array = array.reshape(-1)
    else:
        if width == 1 and array.ndim <= 1:
            array = array.reshape(-1, 1)
        if array.ndim == 1:
            array = array[None, :]
        if array.ndim != 2 or array.shape[1] != width:
            raise ValueError(f"{name} must have shape ({width},) or (B, {width}){unit}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or infinity), got {value!r}")
    return array


def _broadcast_runs(**arrays):
    """Broadcast the leading (batch) axis of every array to a common B; copies."""
    sizes = {len(a) for a in arrays.values()} - {1}
    if len(sizes) > 1:
        raise ValueError("the batched inputs must have 1 or the same number B of runs, got "
                         + ", ".join(f"{k}: {len(a)}" for k, a in arrays.items()))
    B = sizes.pop() if sizes else 1
    return B, {k: np.array(np.broadcast_to(a, (B, *a.shape[1:]))) for k, a in arrays.items()}


def _positive_runs(value, name, meaning, allow_zero=False):
    array = _batch(value, None, name, "")
    if np.any(array < 0) or (not allow_zero and np.any(array == 0)):
        bound = "0 <=" if allow_zero else "0 <"
        raise ValueError(f"{name} ({meaning}) must be positive and finite ({bound} {name} < inf), got {value!r}")
    return array


def _run_batch(robot, theta, td, td_dot, eta, tau, damping, n_steps, threshold=None):
    """All runs of ``_run`` at once; each run stops by its own rule. Returns the BatchTrajectory fields."""
    kin, n = robot.batch_kinematics, robot.dof
    B = len(theta)
    active = np.arange(B)
    iterations, converged = np.full(B, n_steps), np.zeros(B, dtype=bool)
    final_theta = np.empty_like(theta)
    steps, previous = [], None
    for k in range(n_steps):
        rows = kin.step(theta, td, td_dot, eta, damping)
        steps.append((active, theta, rows))
        following = theta + tau[:, None] * rows[:, 6:6 + n]
        stop = np.zeros(len(active), dtype=bool)
        if threshold is not None and k:
            # the single run's rule, with its order of operations
            d = (rows[:, 3:6] - previous) / tau[:, None]
            stop = np.sqrt(d[:, 0] ** 2 + d[:, 1] ** 2 + d[:, 2] ** 2) <= threshold
            converged[active[stop]] = True
        stop |= ~np.isfinite(following).all(axis=1)
        previous = rows[:, 3:6]
        if stop.any():
            iterations[active[stop]] = k + 1
            final_theta[active[stop]] = following[stop]
            keep = ~stop
            active, following, previous = active[keep], following[keep], previous[keep]
            td, td_dot, eta, tau, damping = td[keep], td_dot[keep], eta[keep], tau[keep], damping[keep]
        theta = following
        if not active.size:
            break
    final_theta[active] = theta
    return dict(iterations=iterations, converged=converged, final_theta=final_theta, steps=tuple(steps))


def closed_loop_position_control_batch(robot, theta0, td, eta=200.0, tau=0.001, threshold=0.01,
                                       max_iterations=10_000, *, damping=0.0) -> BatchTrajectory:
    r"""Many runs of :func:`closed_loop_position_control` at once, over a batch axis.

    ``theta0`` (B, n) or (n,) [rad] (a 1-DoF robot also takes (B,)), ``td`` (B, 3) or (3,) [m],
    ``eta`` [1/s], ``tau`` [s] and ``damping`` [m] one number or (B,): inputs of one run are
    shared by all. Each run follows the one-at-a-time loop and its stopping rule exactly, and
    stops on its own; ``.run(b)`` equals the single run with run b's inputs. With
    ``damping`` λ > 0 the run uses the damped pseudo-inverse
    :math:`J^T(JJ^T + \lambda^2 I)^{-1}` instead of :math:`J^+`.
    One :class:`StabilityWarning` names the runs with ητ ≥ 2.
    """
    theta = _batch(theta0, robot.dof, "theta0", " in radians")
    td = _batch(td, 3, "td", " in m")
    eta = _positive_runs(eta, "eta", "control gain in 1/s")
    tau = _positive_runs(tau, "tau", "sampling time in s")
    damping = _positive_runs(damping, "damping", "damping of the pseudo-inverse in m", allow_zero=True)
    threshold = _positive(threshold, "threshold", "stopping threshold in m/s")
    max_iterations = _max_iterations(max_iterations)
    B, a = _broadcast_runs(theta=theta, td=td, eta=eta, tau=tau, damping=damping)
    unstable = np.count_nonzero(a["eta"] * a["tau"] >= 2)
    if unstable:
        warnings.warn(f"{unstable} of {B} runs have eta * tau >= 2: the discrete closed loop is unstable "
                      f"(it converges only for 0 < eta*tau < 2); expect converged=False",
                      StabilityWarning, stacklevel=2)
    fields = _run_batch(robot, a["theta"], a["td"], np.zeros((B, 3)), a["eta"], a["tau"], a["damping"],
                        max_iterations, threshold)
    return BatchTrajectory(**fields, tau=a["tau"], damping=a["damping"], td=a["td"], eta=a["eta"],
                           threshold=threshold)


def open_loop_velocity_control_batch(robot, theta0, td_dot, tau=0.001, t_final=0.25) -> BatchTrajectory:
    """Many runs of :func:`open_loop_velocity_control` at once: ``theta0`` (B, n) or (n,) [rad],
    ``td_dot`` (B, 3) or (3,) [m/s]; ``tau`` and ``t_final`` are shared. ``.run(b)`` equals
    the single run (``converged`` is True for every run that stayed finite)."""
    theta = _batch(theta0, robot.dof, "theta0", " in radians")
    td_dot = _batch(td_dot, 3, "td_dot", " in m/s")
    tau = _positive(tau, "tau", "sampling time in s")
    n = _sample_count(t_final, tau)
    B, a = _broadcast_runs(theta=theta, td_dot=td_dot)
    fields = _run_batch(robot, a["theta"], np.zeros((B, 3)), a["td_dot"], np.zeros(B), np.full(B, tau),
                        np.zeros(B), n)
    fields["converged"] = fields["iterations"] == n
    return BatchTrajectory(**fields, tau=np.full(B, tau), damping=np.zeros(B), td_dot=a["td_dot"])
