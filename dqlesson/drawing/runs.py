r"""A recorded run (:class:`~dqlesson.control.Trajectory`, :class:`~dqlesson.control.BatchTrajectory`)
as figures: velocities, error, the robot at a sample, an animation, joint motion, batches.

Every ``plot_*`` takes ``ax=None``/``axes=None`` (a new pyplot figure then) and returns what it
drew; the data are the run's own arrays, nothing is integrated or differentiated here.

The animation of a panel shows at most ``max_frames`` samples, spread evenly, first and last
included:

>>> frame_indices(251, max_frames=6).tolist()
[0, 50, 100, 150, 200, 250]
>>> frame_indices(3).tolist()
[0, 1, 2]
"""
from __future__ import annotations

import numpy as np

from ..kinematics import wrap_angle
from .robot import REALISED, REQUESTED, TARGET, DISCARDED, RobotArtist, move_arrow, plot_robot, plot_velocity_arrow
from .views import FigureView, new_axes

__all__ = ["plot_velocities", "plot_error", "plot_error_norm", "frame_indices", "plot_trajectory_frame",
           "plot_run_summary", "TrajectoryAnimation", "plot_joint_motion", "plot_posture_runs",
           "plot_damping_comparison"]

#: The least value a log axis shows [m or rad/s]: a run that reaches 0 exactly stays on the plot.
LOG_FLOOR = 1e-16
#: The end effector's path: a thin purple line.
PATH_STYLE = dict(color="tab:purple", lw=1, alpha=0.8, label="end-effector path")
#: The target: a blue 'x'.
TARGET_STYLE = dict(color=TARGET, ms=11, mew=2.5, label="target")


def _on_log_axis(values):
    return np.maximum(values, LOG_FLOOR)


def _speed(run):
    """‖θ̇‖ per sample of a run, for a log axis [rad/s]."""
    return _on_log_axis(np.linalg.norm(run.theta_dot, axis=1))


def plot_velocities(trajectory, axes=None, *, limits=5.0):
    """Desired (dashed) against achieved (solid) task velocity, one panel for each of x, y, z.

    ``axes``: three axes, or None for a new figure. y-limits are [-limits, limits] m/s.
    Returns the three axes.
    """
    if trajectory.td_dot is None:
        raise ValueError("plot_velocities needs an open-loop run (a trajectory with td_dot)")
    axes = new_axes(axes, nrows=3, figsize=(5.5, 5.0), sharex=True)
    for i, (ax, name) in enumerate(zip(axes, "xyz")):
        ax.plot(trajectory.time, trajectory.td_dot[:, i], "--", color=REQUESTED, lw=2, label="desired")
        ax.plot(trajectory.time, trajectory.t_dot[:, i], "-", color=REALISED, lw=2, label="achieved")
        ax.set_ylim(-limits, limits)
        ax.set_ylabel(f"$\\dot t_{name}$ [m/s]")
        ax.grid(True, alpha=0.3)
    axes[-1].legend(loc="lower right", fontsize="small", ncols=2)
    axes[0].set_title("Task-space velocity: desired vs achieved")
    axes[-1].set_xlabel("time [s]")
    return axes


def plot_error(trajectory, ax=None, *, log=True, predicted=True, robot=None):
    r"""The error norm :math:`\|\tilde t_k\|` of a closed-loop run against time.

    ``predicted`` adds the lesson's prediction :math:`\|\tilde t_0\| e^{-\eta t}` (which
    assumes :math:`J J^+ = I`). With ``robot`` given and the target out of its reach, the
    error cannot fall below the distance of the target from the workspace: that floor is
    drawn, and so is the distance to the nearest reachable point, the part that does shrink
    (then the prediction starts from that curve). Returns the axes.
    """
    if trajectory.error is None:
        raise ValueError("plot_error needs a closed-loop run (a trajectory with an error)")
    (ax,) = new_axes(ax, figsize=(5.5, 3.2))
    time, norm = trajectory.time, trajectory.error_norm
    ax.plot(time, norm, "-", color=TARGET, lw=2, label=r"$\|\tilde{t}\|$ (error)")
    start, measured = norm[0], [norm]
    if robot is not None:
        nearest = robot.nearest_reachable_point(trajectory.td)
        floor = float(np.linalg.norm(nearest - trajectory.td))
        if floor > 1e-9 * max(1.0, start):
            ax.axhline(floor, color=DISCARDED, ls=":", lw=1.5, label="distance target-workspace")
            approach = np.linalg.norm(trajectory.t - nearest, axis=1)
            ax.plot(time, approach, "-", color=REALISED, lw=1.5, label="distance to nearest reachable point")
            start = approach[0]
            measured.append(approach)
    if predicted and trajectory.eta is not None:
        ax.plot(time, start * np.exp(-trajectory.eta * time), "--", color="black", lw=1.2,
                label=r"predicted $e^{-\eta t}$")
    if log:
        ax.set_yscale("log")
        # the axis follows the measured curves: over a long run (a target out of reach) the
        # prediction would otherwise stretch it down to 1e-300 and flatten everything else
        positive = np.concatenate(measured)
        positive = positive[np.isfinite(positive) & (positive > 0)]
        if positive.size:
            ax.set_ylim(positive.min() / 10, positive.max() * 3)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("[m]")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize="small", loc="best")
    ax.set_title(f"Error norm, eta = {trajectory.eta:g} 1/s" if trajectory.eta is not None else "Error norm")
    return ax


def plot_error_norm(trajectory, ax=None, *, label=None, title=None):
    """‖t − td‖ against the step k (log y). Returns the axes."""
    (ax,) = new_axes(ax, figsize=(5.0, 3.2))
    ax.semilogy(np.arange(trajectory.iterations), _on_log_axis(trajectory.error_norm), label=label)
    ax.set(xlabel="step k", ylabel=r"$\|\tilde t_k\|$ [m]", title=title or "error of the run")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def frame_indices(n_samples, max_frames=100):
    """At most ``max_frames`` sample indices spread evenly over a run, first and last included."""
    if n_samples < 1:
        raise ValueError(f"a run has at least one sample, got {n_samples}")
    if max_frames < 2:
        raise ValueError(f"max_frames must be at least 2, got {max_frames}")
    return np.unique(np.linspace(0, n_samples - 1, min(n_samples, max_frames)).round().astype(int))


def _sample_title(trajectory, k):
    return f"t = {trajectory.time[k]:.3f} s (sample {k + 1} of {trajectory.iterations})"


def plot_trajectory_frame(robot, trajectory, k, ax=None, *, target=None, limits=2.0, title=None):
    """The robot at sample ``k`` of a run, with the end effector's path so far (thin) and,
    if given, the target (x, y[, z]) marked with a blue 'x'. Returns the axes."""
    k = int(k)
    if not -trajectory.iterations <= k < trajectory.iterations:
        raise IndexError(f"sample {k} is not in a run of {trajectory.iterations} samples")
    k %= trajectory.iterations
    (ax,) = new_axes(ax)
    path = trajectory.t[: k + 1]
    ax.plot(path[:, 0], path[:, 1], "-", **PATH_STYLE)
    plot_robot(robot, trajectory.theta[k], ax, limits=limits,
               title=title if title is not None else _sample_title(trajectory, k))
    if target is not None:
        ax.plot([target[0]], [target[1]], "x", **TARGET_STYLE)
    return ax


def plot_run_summary(robot, trajectory, *, limits=2.0, dpi=80):
    """A static figure of a run: the robot at its last sample with the path (and the
    target, closed loop) beside the velocity plots (open loop) or the error plot (closed
    loop). Returns the :class:`FigureView`."""
    view = FigureView(figsize=(10, 4.5), dpi=dpi, nrows=0)
    grid = view.figure.add_gridspec(3, 2)
    robot_ax = view.figure.add_subplot(grid[:, 0])
    plot_trajectory_frame(robot, trajectory, -1, robot_ax, target=trajectory.td, limits=limits)
    if trajectory.td_dot is not None:
        first = view.figure.add_subplot(grid[0, 1])
        axes = [first] + [view.figure.add_subplot(grid[i, 1], sharex=first) for i in (1, 2)]
        plot_velocities(trajectory, axes)
    else:
        axes = [view.figure.add_subplot(grid[:, 1])]
        plot_error(trajectory, axes[0], robot=robot)
    view.axes = [robot_ax, *axes]
    return view


class TrajectoryAnimation:
    """Frames of a recorded run, drawn by moving the artists of one off-screen figure.

    ``view`` (a :class:`FigureView`) exists from construction. Without a ``trajectory`` the
    animation starts empty: the robot at ``theta`` (default all zeros), no path, no frames.
    ``set_trajectory(run)`` shows a run (its last frame), ``show(i)`` frame i: the robot at
    ``theta[frames[i]]``, the path so far, the target and, with ``velocity_scale`` [m per m/s],
    the desired (open loop) and achieved velocities as arrows. ``frames`` are at most
    ``max_frames`` sample indices (:func:`frame_indices`); ``k`` is the sample shown (None
    before the first run).
    """

    def __init__(self, robot, trajectory=None, *, theta=None, target=None, limits=2.0, max_frames=100,
                 velocity_scale=None, figsize=(4.5, 4.5), dpi=80):
        self.robot, self.limits, self.max_frames = robot, limits, max_frames
        self.view = FigureView(figsize=figsize, dpi=dpi)
        ax = self.view.ax
        start = trajectory.theta[0] if trajectory is not None else (np.zeros(robot.dof) if theta is None else theta)
        self.path, = ax.plot([], [], "-", **PATH_STYLE)
        self.robot_artist = RobotArtist(robot, start, ax, limits=limits, title="no run yet")
        self.target, = ax.plot([], [], "x", **TARGET_STYLE)
        self.velocity_scale = velocity_scale
        self.arrows = {}
        if velocity_scale is not None:
            for name, color in (("desired", REQUESTED), ("achieved", REALISED)):
                self.arrows[name] = plot_velocity_arrow(robot, start, np.zeros(3), ax, color=color,
                                                        label=f"{name} velocity ({velocity_scale:g} m per m/s)")
            ax.legend(handles=[line for line in ax.lines if "velocity" in line.get_label()], loc="lower left",
                      fontsize="x-small")
        self.trajectory, self.frames, self.k = None, np.zeros(0, dtype=int), None
        if trajectory is not None:
            self.set_trajectory(trajectory, target=target)

    def set_trajectory(self, trajectory, *, target=None):
        """Use a new run (and target, (x, y[, z]) or None); shows its last frame and returns its sample."""
        self.trajectory = trajectory
        self.frames = frame_indices(trajectory.iterations, self.max_frames)
        self.target.set_data(([target[0]], [target[1]]) if target is not None else ([], []))
        return self.show(len(self.frames) - 1)

    def show(self, i):
        """Draw frame ``i`` (0 ≤ i < len(frames)); returns the sample index it shows."""
        if not 0 <= i < len(self.frames):
            raise IndexError(f"frame {i} is not in 0 .. {len(self.frames) - 1}")
        k = int(self.frames[i])
        run = self.trajectory
        self.robot_artist.set_theta(run.theta[k])
        self.path.set_data(run.t[: k + 1, 0], run.t[: k + 1, 1])
        velocities = {"desired": run.td_dot, "achieved": run.t_dot}
        for name, arrow in self.arrows.items():
            move_arrow(arrow, run.t[k], self.velocity_scale * velocities[name][k])
        self.view.ax.set_title(_sample_title(run, k))
        self.k = k
        return k

    def png(self) -> bytes:
        """The frame shown, as PNG bytes."""
        return self.view.png()


def plot_joint_motion(runs, labels, axes=None, *, joint=1, xlim=None):
    """Joint-speed norm ‖θ̇‖ (log scale) and joint ``joint``'s angle wrapped to (−π, π] against
    time, one curve per Trajectory in ``runs``. Returns the two axes."""
    axes = new_axes(axes, ncols=2, figsize=(9.0, 3.5))
    for run, label in zip(runs, labels):
        axes[0].semilogy(run.time, _speed(run), label=label)
        axes[1].plot(run.time, wrap_angle(run.theta[:, joint]), label=label)
    axes[0].set(xlabel="time [s]", ylabel=r"$\|\dot\theta\|$ [rad/s]", title="joint speed")
    axes[1].set(xlabel="time [s]", ylabel=rf"$\theta_{joint + 1}$ (wrapped) [rad]", title=f"joint {joint + 1}")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        if xlim is not None:
            ax.set_xlim(*xlim)
    return axes


def plot_damping_comparison(batch, axes=None):
    """Runs 0 (pseudo-inverse) and 1 (damped) of a BatchTrajectory: error norm and joint-speed
    norm against time, both log scale. Returns the axes."""
    axes = new_axes(axes, ncols=2, figsize=(8.8, 3.2))
    for b, style in [(0, "-"), (1, "--")]:
        run = batch.run(b)
        label = "pseudo-inverse" if batch.damping[b] == 0 else rf"damped, $\lambda$ = {batch.damping[b]:g} m"
        axes[0].semilogy(run.time, _on_log_axis(run.error_norm), style, label=label)
        axes[1].semilogy(run.time, _speed(run), style, label=label)
    axes[0].set(xlabel="time [s]", ylabel=r"$\|\tilde t\|$ [m]", title="task error")
    axes[1].set(xlabel="time [s]", ylabel=r"$\|\dot\theta\|$ [rad/s]", title="joint speed")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    return axes


def plot_posture_runs(robot, batch, ax=None, *, limits=2.2):
    """A redundant chain from several initial postures to one target: initial postures faint,
    final postures solid, end-effector paths thin, the target a blue 'x'. Returns the axes."""
    import matplotlib

    (ax,) = new_axes(ax, figsize=(4.8, 4.8))
    colors = matplotlib.rcParams["axes.prop_cycle"].by_key()["color"]
    for b in range(batch.size):
        run, color = batch.run(b), colors[b % len(colors)]
        p = robot.joint_positions(run.theta[0])
        ax.plot(p[:, 0], p[:, 1], "-", color=color, lw=1.5, alpha=0.35)
        ax.plot(run.t[:, 0], run.t[:, 1], ":", color=color, lw=1)
        plot_robot(robot, batch.final_theta[b], ax=ax, limits=limits, color=color, label=f"posture {b}")
    ax.plot(*batch.td[0, :2], "x", color=TARGET_STYLE["color"], ms=12, mew=3)
    ax.set_title(f"{robot.dof} joints, one target: different final postures")
    ax.legend(fontsize=8, loc="lower left")
    return ax
