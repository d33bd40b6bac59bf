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

- dqlesson's own robot classes (exactly :class:`~dqlesson.planar.PlanarRobot`,
  :class:`~dqlesson.planar.OneDofPlanarRobot`, :class:`~dqlesson.planar.TwoDofPlanarRobot`)
  run the fast path: the law above with sympy's closed-form :math:`J^{+}` compiled once per
  number of joints (near a singularity, where the closed form loses digits, the SVD);
- any other robot — a subclass, or any object with ``fkm(theta)``,
  ``translation_jacobian(theta)`` and a number of joints — is run through its own methods.
  ``kinematics="methods"`` forces that path for dqlesson's robots too (the lesson's DQ
  products each step); it gives the same trajectory, only slower.

Many runs at once: :mod:`dqlesson.control_batch` (re-exported here). What both share — the
law, the step row, the stopping rule, the stability limit — is in :mod:`dqlesson.control_core`;
the names of it a user calls (``Trajectory``, ``stability_limit``, ``out_of_reach``, the limits, …:
this module's ``__all__``) are re-exported here, the loop's own internals are not.
"""
from __future__ import annotations

import dataclasses

import numpy as np

from . import argcheck
from .control_batch import BatchTrajectory, closed_loop_position_control_batch, open_loop_velocity_control_batch
from .control_core import (MAX_SAMPLES, MEMORY_LIMIT, REACH_TOLERANCE, RobotMethodError, RunSettings, StabilityWarning,
                    Trajectory, approach_rate, check_damping, check_max_iterations, check_memory,
                    check_vector3, joint_values, kinematics_source, out_of_reach, robot_dof,
                    run_bytes, run_samples, stability_limit, task_velocity, trajectory_columns, warn_if_unstable)
from .lessons import part1 as lesson

__all__ = ["Trajectory", "RunSettings", "RunOutcome", "StabilityWarning", "RobotMethodError", "task_velocity",
           "open_loop_velocity_control", "closed_loop_position_control", "closed_loop_outcome", "approach_rate",
           "stability_limit", "out_of_reach", "REACH_TOLERANCE",
           "speed_blow_up", "SPEED_GROWTH", "MAX_SAMPLES", "MEMORY_LIMIT", "run_bytes", "check_memory",
           "BatchTrajectory", "closed_loop_position_control_batch", "open_loop_velocity_control_batch"]

#: A joint that changed by at most this much [rad] during a run did not move (rounding can
#: leave a pseudo-inverse of an exactly singular Jacobian at 1e-17 instead of 0).
STILL = 1e-9

#: Joint speeds more than this many times those of the first step count as blowing up: the one
#: criterion of :func:`speed_blow_up`, for the homework check and the closed-loop panel alike.
SPEED_GROWTH = 10.0


# ---------------------------------------------------------------------- controllers
def open_loop_velocity_control(robot, theta0, td_dot, tau=lesson.TAU, t_final=lesson.T_FINAL, *, kinematics="auto",
                               damping=0.0):
    r"""Open-loop task-space velocity control, discretised as in the lesson.

    .. math::
        \dot{\boldsymbol\theta}_k = J_t^{+}(\boldsymbol\theta_k)\operatorname{vec}_3\dot{\boldsymbol t}_d,
        \qquad \boldsymbol\theta_{k+1} = \boldsymbol\theta_k + \tau\dot{\boldsymbol\theta}_k,

    for the samples :math:`k\tau \in [0, t_{final}]` (251 samples for the lesson's 0.25 s and
    τ = 1 ms). ``theta0`` is the start, n joint values [rad] (a bare number for one joint);
    ``td_dot`` is a pure quaternion or three numbers [m/s]; defaults from :mod:`dqlesson.lessons.part1`. ``damping`` λ ≥ 0 [m]
    replaces :math:`J_t^{+}` by the damped pseudo-inverse (see :func:`closed_loop_position_control`).

    >>> from dqlesson.planar import OneDofPlanarRobot
    >>> run = open_loop_velocity_control(OneDofPlanarRobot(1), -3.58, [3.29, 3.7, 3.5])
    >>> run.iterations, run.theta.shape
    (251, (251, 1))
    """
    dof = robot_dof(robot, theta0)
    theta = joint_values(theta0, dof)
    td_dot = check_vector3(td_dot, "td_dot", " in m/s")
    tau = argcheck.check_positive(tau, "tau", "sampling time in s")
    n = run_samples(t_final, tau)
    check_memory(n, dof, what="t_final / tau")
    damping = check_damping(damping)
    source = kinematics_source(robot, kinematics, dof)
    rows, thetas, _ = source.loop(theta, (0.0, 0.0, 0.0), td_dot, 0.0, damping, tau, n)
    cols = trajectory_columns(rows, thetas, dof)
    del cols["error"]
    n = len(cols["theta"])
    return Trajectory(time=np.arange(n) * tau, **cols, td_dot=np.tile(td_dot, (n, 1)),
                      iterations=n, tau=tau, damping=damping)


def closed_loop_position_control(robot, theta0, td, eta=lesson.ETA, tau=lesson.TAU, threshold=lesson.THRESHOLD,
                                 max_iterations=lesson.MAX_ITERATIONS, *, kinematics="auto", damping=0.0):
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
    :math:`\tilde{\boldsymbol t}_{k+1} \approx (1-g)\tilde{\boldsymbol t}_k` with the discrete
    gain g = ητ (:math:`\eta\tau\|\boldsymbol t_d\|/l_1` for the 1-DoF robot, which turns on its
    circle; :math:`\eta\tau\|\boldsymbol t_d\|/r` for a chain stretched towards a target beyond
    its reach r): a :class:`StabilityWarning` says so when ητ reaches
    :func:`~dqlesson.control_core.stability_limit`. A run that diverges emits no numpy warning: its
    speeds show it (:func:`speed_blow_up`).

    ``theta0`` is the start, n joint values [rad] (a bare number for one joint), ``eta`` the
    gain [1/s], ``tau`` the sampling time [s]; the defaults are the lesson's (:mod:`dqlesson.lessons.part1`).

    ``damping`` λ ≥ 0 [m] replaces :math:`J_t^{+}` by the damped pseudo-inverse
    :math:`J_t^T(J_tJ_t^T + \lambda^2 I)^{-1}`: λ = 0 is the Moore–Penrose path above, and
    small λ tends to it; λ > 0 keeps the joint speeds bounded (by
    :math:`\eta\|\tilde{\boldsymbol t}\|/(2\lambda)`) where :math:`J_t` loses rank, at the price
    of a slower, slightly biased approach near it.

    >>> from dqlesson.planar import OneDofPlanarRobot
    >>> run = closed_loop_position_control(OneDofPlanarRobot(1), 1.38841, [0.16, -0.78, 0])
    >>> run.converged, run.iterations, round(float(run.error_norm[-1]), 4)
    (True, 73, 0.2038)
    """
    dof = robot_dof(robot, theta0)
    theta = joint_values(theta0, dof)
    td = check_vector3(td, "td", " in m")
    eta = argcheck.check_positive(eta, "eta", "control gain in 1/s")
    tau = argcheck.check_positive(tau, "tau", "sampling time in s")
    threshold = argcheck.check_positive(threshold, "threshold", "stopping threshold in m/s")
    max_iterations = check_max_iterations(max_iterations)
    check_memory(max_iterations, dof)
    damping = check_damping(damping)
    source = kinematics_source(robot, kinematics, dof)
    warn_if_unstable(robot, td, eta, tau)
    # a diverging run overflows: it is reported as blown up, not warned about (the loop emits no numpy warning)
    rows, thetas, converged = source.loop(theta, td, (0.0, 0.0, 0.0), eta, damping, tau, max_iterations, threshold)
    n = len(thetas) // dof
    return Trajectory(time=np.arange(n) * tau, **trajectory_columns(rows, thetas, dof), td=np.array(td), converged=converged,
                      iterations=n, tau=tau, eta=eta, threshold=threshold, damping=damping)


@dataclasses.dataclass(frozen=True)
class RunOutcome:
    r"""How a closed-loop run ended, in numbers (the panels turn it into sentences).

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

    @property
    def arrived(self) -> bool:
        """The run stopped at the target itself (within the tolerance), its speeds never blowing up."""
        return self.at_nearest and not self.out_of_reach

    @property
    def summary(self) -> str:
        """How the run ended, in one sentence that never says "converged" for a run that did not arrive.

        "arrived at the target", "stopped at the reachable point nearest to the target (out of
        reach)", "stopped at an equilibrium of the loop …", "its joint speeds blew up …", or "did
        not stop within N steps".
        """
        steps = f"after {self.iterations} step{'s' if self.iterations != 1 else ''}"
        if self.blew_up:
            return (f"its joint speeds blew up (peak {self.peak_speed:.3g} rad/s): the run is chaotic from there on; "
                    + (f"the stopping rule happened to hold {steps}" if self.converged
                       else f"it did not stop within {self.iterations} steps"))
        if not self.converged:
            return f"did not stop within {self.iterations} steps (max_iterations), {self.distance:.3g} m from the target"
        if self.arrived:
            return f"arrived: stopped at the target {steps} ({self.distance:.2g} m from it)"
        if self.at_nearest:
            return (f"stopped {steps} at the reachable point nearest to the target, which is out of reach "
                    f"({self.gap:.3g} m from the workspace)")
        return (f"stopped {steps} at an equilibrium of the loop, {self.distance:.3g} m from the target: the error "
                f"no longer changes there because no joint motion reduces it (stopping is not arriving)")


def closed_loop_outcome(robot, run, tolerance=REACH_TOLERANCE) -> RunOutcome:
    """How a closed-loop run of ``robot`` ended.

    Parameters
    ----------
    robot : the robot of the run (its ``reach`` and ``nearest_reachable_point``).
    run : a closed-loop :class:`Trajectory` (one with a target ``td``).
    tolerance : how near [m] counts as at a point, relative to the reach for robots longer than 1 m.

    Returns
    -------
    RunOutcome
        Its :attr:`~RunOutcome.summary` says how the run ended in words. Its joint speeds count as blown up by :func:`speed_blow_up` with the floor
        η‖t̃_0‖/reach (the speed the first command would need with the whole reach as lever).
    """
    if run.td is None:
        raise ValueError("closed_loop_outcome needs a closed-loop run (a Trajectory with a target td)")
    with np.errstate(all="ignore"):  # the speeds of a run that diverged overflow: that is what blew_up reports
        return _outcome(robot, run, tolerance)


def _outcome(robot, run, tolerance):
    td, t = np.asarray(run.td, dtype=float), run.t[-1]
    beyond, nearest, gap = out_of_reach(robot, td, tolerance)
    tolerance = tolerance * max(1.0, float(robot.reach))
    equidistant = bool(beyond and np.hypot(*td[:2]) == 0.0)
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
                      nearest, gap, beyond, at_nearest, last_time=float(run.time[-1]),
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
