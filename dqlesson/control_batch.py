r"""Many controller runs at once, over a batch axis: run b is what the single controller returns.

The runs share the law, the pseudo-inverse and the stopping rule of the single controller of
:mod:`dqlesson.control` (the same functions of :mod:`dqlesson.control_core`, over arrays); each run
stops on its own. Inputs of one run are shared
by all; ``.run(b)`` of the result equals the one-at-a-time run with run b's inputs.

>>> from dqlesson.planar import OneDofPlanarRobot
>>> batch = closed_loop_position_control_batch(OneDofPlanarRobot(1), [1.38841, 0.3], [0.16, -0.78, 0])
>>> batch.iterations.tolist(), batch.converged.tolist()
([73, 63], [True, True])
"""
from __future__ import annotations

import dataclasses
import functools
import numbers

import numpy as np

from . import argcheck, control_core
from .control_core import (RunSettings, Trajectory, check_max_iterations, check_memory, error_speed, kinematics_source,
                    robot_dof, row_layout, run_bytes, run_samples, trajectory_columns, warn_if_unstable)
from .lessons import part1 as lesson

__all__ = ["BatchTrajectory", "closed_loop_position_control_batch", "open_loop_velocity_control_batch"]


@dataclasses.dataclass(frozen=True, eq=False, kw_only=True)
class BatchTrajectory(RunSettings):
    """B controller runs stepped together; run b is what the one-at-a-time controller returns.

    Per run (shape (B, ...)): ``iterations``, ``converged``, ``final_theta`` (B, n), and the
    :class:`~dqlesson.control.RunSettings` with one entry per run: ``td`` (B, 3) (closed loop)
    or ``td_dot`` (B, 3) (open loop), ``tau``, ``eta``, ``damping`` (B,); ``threshold`` is
    shared. The histories ``time`` (K, B), ``theta`` (K, B, n), ``theta_dot``, ``t``,
    ``t_dot``, ``error`` (K, B, 3) have K = max(iterations) samples and are built on first
    use; after a run stops its rows repeat its last sample (the run is frozen).
    :meth:`run` gives one run as a :class:`~dqlesson.control.Trajectory`. A batch run with
    ``history=False`` keeps only the per-run results (no ``steps``, no histories).
    """

    iterations: np.ndarray
    converged: np.ndarray
    final_theta: np.ndarray
    #: per step: (indices of the runs still going, their theta (b, n), their rows (b, 9 + n))
    steps: tuple = dataclasses.field(default=(), repr=False)
    #: False for a batch run with history=False (only the per-run results were kept)
    history: bool = True

    @property
    def size(self) -> int:
        """The number of runs B."""
        return len(self.iterations)

    @property
    def dof(self) -> int:
        """The number of joints n."""
        return self.final_theta.shape[1]

    def run(self, b) -> Trajectory:
        """Run ``b`` as the :class:`~dqlesson.control.Trajectory` the one-at-a-time controller gives."""
        if isinstance(b, bool) or not isinstance(b, numbers.Integral) or not -self.size <= b < self.size:
            raise ValueError(f"run index must be a whole number in [{-self.size}, {self.size}), got {b!r}")
        b = int(b) % self.size
        self._needs_history(f"run({b})")
        n = int(self.iterations[b])
        thetas, rows = [], []
        for index, theta, out in self.steps[:n]:
            j = np.searchsorted(index, b)
            thetas.append(theta[j])
            rows.append(out[j])
        cols = trajectory_columns(rows, thetas, self.dof)
        tau, damping = float(self.tau[b]), float(self.damping[b])
        if self.td is None:
            del cols["error"]
            return Trajectory(time=np.arange(n) * tau, **cols, td_dot=np.tile(self.td_dot[b], (n, 1)),
                              iterations=n, tau=tau, damping=damping)
        return Trajectory(time=np.arange(n) * tau, **cols, td=self.td[b].copy(), converged=bool(self.converged[b]),
                          iterations=n, tau=tau, eta=float(self.eta[b]), threshold=self.threshold, damping=damping)

    def _frozen(self):
        """Index arrays (K, B) that repeat each run's last sample after it stopped."""
        K = int(self.iterations.max())
        return np.minimum(np.arange(K)[:, None], self.iterations[None, :] - 1), np.arange(self.size)[None, :]

    def _needs_history(self, what):
        if not self.history:
            raise ValueError(f"{what} needs the runs' histories; this batch was run with history=False "
                             "(it keeps iterations, converged and final_theta only)")

    def _check_history(self, width, what):
        """A ValueError before building a history (K, B, width) without steps or beyond the memory limit."""
        self._needs_history(what)
        K = int(self.iterations.max())
        # the array and the index arrays that freeze it
        control_core.check_record(8 * K * self.size * (width + 2), f"{what} of {self.size} runs over {K} samples",
                           "take the runs you need with .run(b)")

    def _history(self, columns, what):
        """A history (K, B, width) of the rows' ``columns`` (a slice of
        :class:`~dqlesson.control_core.RowLayout`), or of θ for None."""
        width = self.dof if columns is None else columns.stop - columns.start
        self._check_history(width, what)
        K = int(self.iterations.max())
        out = np.empty((K, self.size, width))
        for k, (index, theta, rows) in enumerate(self.steps):
            out[k, index] = theta if columns is None else rows[:, columns]
        return out[self._frozen()]

    @functools.cached_property
    def time(self) -> np.ndarray:
        """(K, B) sample times k·tau [s] (frozen after each run stops)."""
        self._check_history(1, "time")
        return self._frozen()[0] * self.tau[None, :]

    @functools.cached_property
    def theta(self) -> np.ndarray:
        """(K, B, n) joint values used in step k [rad]."""
        return self._history(None, "theta")

    @functools.cached_property
    def t(self) -> np.ndarray:
        """(K, B, 3) end-effector translation [m]."""
        return self._history(row_layout(self.dof).t, "t")

    @functools.cached_property
    def error(self) -> np.ndarray:
        """(K, B, 3) t − td [m] (closed loop)."""
        return self._history(row_layout(self.dof).error, "error") if self.td is not None else None

    @functools.cached_property
    def theta_dot(self) -> np.ndarray:
        """(K, B, n) commanded joint velocities [rad/s]."""
        return self._history(row_layout(self.dof).theta_dot, "theta_dot")

    @functools.cached_property
    def t_dot(self) -> np.ndarray:
        """(K, B, 3) achieved task velocities J theta_dot [m/s]."""
        return self._history(row_layout(self.dof).t_dot, "t_dot")

    @property
    def error_norm(self) -> np.ndarray:
        """(K, B) ‖t − td‖ [m] (closed loop)."""
        return np.linalg.norm(self.error, axis=-1)


def _broadcast_runs(**arrays):
    """Broadcast the leading (batch) axis of every array to a common B; copies."""
    sizes = {len(a) for a in arrays.values()} - {1}
    if len(sizes) > 1:
        raise ValueError("the batched inputs must have 1 or the same number B of runs, got "
                         + ", ".join(f"{k}: {len(a)}" for k, a in arrays.items()))
    B = sizes.pop() if sizes else 1
    return B, {k: np.array(np.broadcast_to(a, (B, *a.shape[1:]))) for k, a in arrays.items()}


def _run_batch(*args, **kwargs):
    """:func:`_loop_batch` with numpy's floating-point warnings off: a diverging run overflows, and
    shows it in its speeds (:func:`dqlesson.control.speed_blow_up`), not as a RuntimeWarning."""
    with np.errstate(all="ignore"):
        return _loop_batch(*args, **kwargs)


def _loop_batch(source, theta, td, td_dot, eta, tau, damping, n_steps, threshold=None, history=True):
    """All runs of the single loop at once; each run stops by its own rule. Returns the BatchTrajectory fields.

    The recorded steps may not pass :data:`dqlesson.control_core.MEMORY_LIMIT`: a ValueError says
    so before the step that would pass it is kept.
    """
    n = theta.shape[1]
    layout = row_layout(n)
    B = len(theta)
    active = np.arange(B)
    iterations, converged = np.full(B, n_steps), np.zeros(B, dtype=bool)
    final_theta = np.empty_like(theta)
    record, previous, recorded = [], None, 0
    for k in range(n_steps):
        rows = source.batch_step(theta, td, td_dot, eta, damping, k)
        if history:
            recorded += run_bytes(1, n, len(active)) // 2
            if recorded > control_core.MEMORY_LIMIT:
                raise ValueError(
                    f"{B} runs have recorded {k} steps ({len(active)} still going) and the next would pass "
                    f"dqlesson.control_core.MEMORY_LIMIT = {control_core.MEMORY_LIMIT / 2 ** 20:.0f} MB: "
                    f"run fewer at once, lower max_iterations = {n_steps}, or pass history=False (keeps the "
                    f"per-run results only)")
            record.append((active, theta, rows))
        following = theta + tau[:, None] * rows[:, layout.theta_dot]
        stop = np.zeros(len(active), dtype=bool)
        if threshold is not None and k:
            stop = error_speed(rows.T, previous.T, tau, np.sqrt, layout.error.start) <= threshold
            converged[active[stop]] = True
        stop |= ~np.isfinite(following).all(axis=1)
        previous = rows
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
    return dict(iterations=iterations, converged=converged, final_theta=final_theta, steps=tuple(record),
                history=history)


def closed_loop_position_control_batch(robot, theta0, td, eta=lesson.ETA, tau=lesson.TAU, threshold=lesson.THRESHOLD,
                                       max_iterations=lesson.MAX_ITERATIONS, *, kinematics="auto", damping=0.0,
                                       history=True) -> BatchTrajectory:
    r"""Many runs of :func:`~dqlesson.control.closed_loop_position_control` at once, over a batch axis.

    ``theta0`` (B, n) or (n,) [rad] (a 1-DoF robot also takes (B,)), ``td`` (B, 3) or (3,) [m],
    ``eta`` [1/s], ``tau`` [s] and ``damping`` λ ≥ 0 [m] one number or (B,): inputs of one run
    are shared by all. Each run follows the one-at-a-time loop and its stopping rule exactly,
    and stops on its own; ``.run(b)`` equals the single run with run b's inputs.
    One :class:`~dqlesson.control.StabilityWarning` names the runs with ητ at or beyond
    :func:`~dqlesson.control_core.stability_limit` (its robot- and target-aware limit).

    Memory: the steps of the runs still going are recorded (``history=False``: only each run's
    iterations, convergence and final θ); one step of all runs must fit in
    :data:`dqlesson.control_core.MEMORY_LIMIT` (checked before anything runs), and the record stops
    with a ValueError before it would pass it.
    """
    dof = robot_dof(robot, np.atleast_2d(theta0)[0] if np.ndim(theta0) > 1 else theta0)
    theta = argcheck.check_batch(theta0, dof, "theta0", " in radians")
    td = argcheck.check_batch(td, 3, "td", " in m")
    eta = argcheck.check_batch(eta, None, "eta", " (control gain in 1/s)", low=0)
    tau = argcheck.check_batch(tau, None, "tau", " (sampling time in s)", low=0)
    damping = argcheck.check_batch(damping, None, "damping", " (λ of the damped pseudo-inverse, in m)", low=0,
                                   allow_equal=True)
    threshold = argcheck.check_positive(threshold, "threshold", "stopping threshold in m/s")
    max_iterations = check_max_iterations(max_iterations)
    B, a = _broadcast_runs(theta=theta, td=td, eta=eta, tau=tau, damping=damping)
    check_memory(1, dof, B, what="one step")
    source = kinematics_source(robot, kinematics, dof)
    warn_if_unstable(robot, a["td"], a["eta"], a["tau"])
    fields = _run_batch(source, a["theta"], a["td"], np.zeros((B, 3)), a["eta"], a["tau"],
                        a["damping"], max_iterations, threshold, history)
    return BatchTrajectory(**fields, tau=a["tau"], damping=a["damping"], td=a["td"], eta=a["eta"],
                           threshold=threshold)


def open_loop_velocity_control_batch(robot, theta0, td_dot, tau=lesson.TAU, t_final=lesson.T_FINAL, *, kinematics="auto",
                                     damping=0.0) -> BatchTrajectory:
    """Many runs of :func:`~dqlesson.control.open_loop_velocity_control` at once: ``theta0`` (B, n)
    or (n,) [rad], ``td_dot`` (B, 3) or (3,) [m/s], ``damping`` one number or (B,); ``tau`` and
    ``t_final`` are shared. ``.run(b)`` equals the single run (``converged`` is True for every
    run that stayed finite)."""
    dof = robot_dof(robot, np.atleast_2d(theta0)[0] if np.ndim(theta0) > 1 else theta0)
    theta = argcheck.check_batch(theta0, dof, "theta0", " in radians")
    td_dot = argcheck.check_batch(td_dot, 3, "td_dot", " in m/s")
    damping = argcheck.check_batch(damping, None, "damping", " (λ of the damped pseudo-inverse, in m)", low=0,
                                   allow_equal=True)
    tau = argcheck.check_positive(tau, "tau", "sampling time in s")
    n = run_samples(t_final, tau)
    B, a = _broadcast_runs(theta=theta, td_dot=td_dot, damping=damping)
    check_memory(1, dof, B, what="one step")
    fields = _run_batch(kinematics_source(robot, kinematics, dof), a["theta"], np.zeros((B, 3)), a["td_dot"], np.zeros(B),
                        np.full(B, tau), a["damping"], n)
    fields["converged"] = fields["iterations"] == n
    return BatchTrajectory(**fields, tau=np.full(B, tau), damping=a["damping"], td_dot=a["td_dot"])
