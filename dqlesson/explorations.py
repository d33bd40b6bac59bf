r"""Explorations beyond the lesson: maps and runs computed with the batched controllers.

Every function returns numbers (numpy arrays, frozen dataclasses,
:class:`~dqlesson.control_batch.BatchTrajectory`); the plots are in :mod:`dqlesson.drawing`, the
panels in :mod:`dqlesson.widgets.explorations`. Each map is one
call of a batched controller over all its grid points.

* :func:`gain_sampling_map` — iterations to converge over the gain η and sampling time τ.
* :func:`final_point_map` — where the 1-DoF robot ends for every initial angle and target direction.
* :func:`manipulability_at` — :func:`dqlesson.kinematics.manipulability` over a grid of joint values.
* :func:`damping_comparison` — pseudo-inverse against damped pseudo-inverse on one task.
* :func:`null_space` — the joint motions of a redundant chain that leave the end effector in place.
"""
from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np

from . import argcheck
from .control import StabilityWarning, closed_loop_position_control_batch, stability_limit
from .control_core import remember_run
from .kinematics import manipulability, wrap_angle
from .lessons import part1 as lesson
from .planar import OneDofPlanarRobot, TwoDofPlanarRobot

__all__ = ["GainSamplingMap", "gain_sampling_map", "FinalPointMap", "final_point_map", "stuck_half_width",
           "manipulability_at", "damping_comparison", "null_space", "LESSON_THETA0", "LESSON_TD", "GAINS",
           "SAMPLING_TIMES", "ANGLES"]

#: The lesson's closed-loop defaults: initial angle [rad] and target [m] (from :mod:`dqlesson.lessons.part1`).
LESSON_THETA0 = lesson.CLOSED_LOOP_THETA0_SLIDER.value
LESSON_TD = lesson.CLOSED_LOOP_TD
#: The grids of notebook 03's maps, from :mod:`dqlesson.lessons.part1`: gains η (E,) [1/s] and sampling
#: times τ (T,) [s], log-spaced, and joint angles / target directions (A,) [rad] over [−π, π].
GAINS = np.geomspace(*lesson.ETA_GRID)
SAMPLING_TIMES = np.geomspace(*lesson.TAU_GRID)
ANGLES = np.linspace(-math.pi, math.pi, lesson.ANGLE_GRID_POINTS)


def _grid(values, name, low=None):
    return argcheck.check_batch(values, None, name, low=low)


@dataclasses.dataclass(frozen=True)
class GainSamplingMap:
    """Closed-loop runs over a grid of gains and sampling times.

    ``eta`` (E,) [1/s], ``tau`` (T,) [s]; ``iterations`` and ``converged`` have shape (T, E);
    ``limit`` is the largest stable ητ of the linearised loop for this robot and target,
    :func:`~dqlesson.control_core.stability_limit` (2 inside a chain's workspace, 2 l1/|t_d| for
    the 1-DoF robot, 2r/|t_d| for a chain of reach r sent beyond it).
    """

    eta: np.ndarray
    tau: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray
    limit: float
    max_iterations: int

    def __post_init__(self):
        remember_run(self)           # its arrays refused as a student's answer by their origin


def gain_sampling_map(etas, taus, robot=None, theta0=LESSON_THETA0, td=LESSON_TD, max_iterations=2000):
    r"""Iterations to converge (or not) for every η in ``etas`` and τ in ``taus``.

    The linearised error obeys :math:`\tilde t_{k+1} = (1 - g)\tilde t_k` with the discrete
    gain :math:`g = \eta\tau` for a chain that moves freely in the plane; the 1-DoF robot
    turns on a circle, where :math:`\dot\theta = -\eta(|t_d|/l_1)\sin(\theta - \varphi_d)`
    and :math:`g = \eta\tau|t_d|/l_1`. Both converge only for 0 < g < 2.

    ``etas`` (E,) [1/s] and ``taus`` (T,) [s]: the grid (the notebook's: :data:`GAINS`, :data:`SAMPLING_TIMES`);
    ``theta0`` [rad] and ``td`` (3,) [m] the task. Returns a :class:`GainSamplingMap`.
    """
    robot = OneDofPlanarRobot(lesson.L1) if robot is None else robot
    eta, tau = _grid(etas, "etas", 0), _grid(taus, "taus", 0)
    E, T = np.meshgrid(eta, tau)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", StabilityWarning)  # the unstable corner is the point of the map
        runs = closed_loop_position_control_batch(robot, theta0, td, eta=E.ravel(), tau=T.ravel(),
                                                  max_iterations=max_iterations)
    limit = stability_limit(robot, td)
    return GainSamplingMap(eta, tau, runs.iterations.reshape(E.shape), runs.converged.reshape(E.shape),
                           float(limit), max_iterations)


@dataclasses.dataclass(frozen=True)
class FinalPointMap:
    r"""Where the 1-DoF robot ends, for initial angles ``theta0`` (A,) and target directions ``phi`` (P,).

    ``offset`` (P, A) is the final angle minus the target direction, wrapped to (−π, π]:
    0 at the nearest point of the circle, ±π at the farthest. ``iterations`` and ``converged``
    (P, A); ``distance`` is |t_d| [m].
    """

    theta0: np.ndarray
    phi: np.ndarray
    distance: float
    offset: np.ndarray
    iterations: np.ndarray
    converged: np.ndarray

    def __post_init__(self):
        remember_run(self)

    @property
    def stuck(self) -> np.ndarray:
        """(P, A) runs that stopped nearer the farthest point than the nearest."""
        return np.abs(self.offset) > math.pi / 2


def final_point_map(theta0s, phis, distance=lesson.FINAL_POINT_DISTANCE_SLIDER.value, l1=lesson.L1, eta=lesson.ETA,
                    tau=lesson.TAU, max_iterations=5000):
    r"""Run the 1-DoF closed loop from every angle in ``theta0s`` to every target
    :math:`|t_d|(\cos\varphi, \sin\varphi, 0)` with φ in ``phis``; one batch.

    The loop is :math:`\dot\theta = -\eta(|t_d|/l_1)\sin(\theta - \varphi)`: the nearest point
    (θ = φ) is a stable equilibrium, the farthest (θ = φ + π) an unstable one, where
    :math:`J^+\tilde t = 0` and the stopping rule — "the error no longer changes" — is met at once.
    """
    theta0, phi = _grid(theta0s, "theta0s"), _grid(phis, "phis")
    distance = argcheck.check_positive(distance, "distance", "|td| in m")
    A, P = np.meshgrid(theta0, phi)
    td = np.c_[distance * np.cos(P.ravel()), distance * np.sin(P.ravel()), np.zeros(P.size)]
    runs = closed_loop_position_control_batch(OneDofPlanarRobot(l1), A.ravel(), td, eta=eta, tau=tau,
                                              max_iterations=max_iterations)
    offset = wrap_angle(runs.final_theta[:, 0] - P.ravel()).reshape(P.shape)
    return FinalPointMap(theta0, phi, float(distance), offset, runs.iterations.reshape(P.shape),
                         runs.converged.reshape(P.shape))


def stuck_half_width(distance, eta=lesson.ETA, threshold=lesson.THRESHOLD):
    r"""Half-width [rad] of the band of initial angles around the farthest point where the run stops at once.

    The first error change is :math:`\tau l_1|\dot\theta_0| = \tau\eta|t_d||\sin\psi_0|` for the
    angle ψ0 from the target direction, so the rule (change/τ ≤ threshold) holds at step 1 when
    :math:`|\sin\psi_0| \le \text{threshold}/(\eta|t_d|)`; the link length does not enter.
    """
    return math.asin(min(1.0, threshold / (eta * distance)))


def manipulability_at(robot, theta):
    r""":func:`~dqlesson.kinematics.manipulability` of ``robot`` at joint values ``theta`` (..., n) [rad]: (...,) [m²]."""
    return manipulability(robot.chain.fkm_jacobian(theta)[1])


def damping_comparison(damping=lesson.DAMPING_SLIDER.value, target_y=lesson.SINGULAR_TARGET_Y_SLIDER.value, robot=None,
                       theta0=lesson.HOMEWORK_THETA0, eta=lesson.ETA, tau=lesson.TAU, max_iterations=1000):
    r"""The homework task with the pseudo-inverse (run 0) and the damped one :math:`J^T(JJ^T+\lambda^2I)^{-1}` (run 1).

    The target is :math:`t_d = y\,\hat\jmath`; with l1 = l2 = 1 it is on the boundary of the
    workspace for y = 2 (the homework) and beyond it for y > 2. Returns the BatchTrajectory.
    """
    robot = TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS) if robot is None else robot
    damping = argcheck.check_positive(damping, "damping", "λ in m")
    target_y = argcheck.check_real(target_y, "target_y", "in m")
    return closed_loop_position_control_batch(robot, theta0, (0.0, target_y, 0.0), eta=eta, tau=tau,
                                              damping=[0.0, damping], max_iterations=max_iterations)


def null_space(robot, theta):
    r"""Unit joint velocities that do not move the end effector: the null space of the xy rows of J.

    ``theta`` (n,) [rad]; returns (n − r, n), r the rank (2 away from singularities), each row
    with :math:`J\,\dot{\boldsymbol\theta} = 0`. Sign: the first nonzero component positive.
    """
    A = robot.chain.jacobian(robot.check_theta(theta))[:2]
    _, s, vt = np.linalg.svd(A)
    rank = int(np.sum(s > 1e-10 * max(1.0, s.max(initial=0.0))))
    basis = vt[rank:]
    signs = np.sign([row[np.flatnonzero(np.abs(row) > 1e-12)[0]] for row in basis]) if len(basis) else []
    return basis * np.asarray(signs)[:, None] if len(basis) else basis
