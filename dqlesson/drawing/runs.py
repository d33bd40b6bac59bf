r"""A recorded run (:class:`~dqlesson.control.Trajectory`, :class:`~dqlesson.control.BatchTrajectory`)
as figures: velocities, error, the robot at a sample, an animation, joint motion, batches.

Every ``plot_*`` but :func:`plot_run_summary` (a figure in, or None for an off-screen view) is
``plot_*(data, ax=None, *, options)``: ``ax`` one axes or, for a figure of several plots, a
sequence of them (None: a new pyplot figure); each returns what it drew in (the axes). The data are the run's own arrays, nothing is integrated or differentiated here.
Run b of a figure is drawn in :func:`~dqlesson.drawing.robot.run_color` ``(b)``.

The animation of a panel shows at most ``max_frames`` samples, spread evenly, first and last
included:

>>> frame_indices(251, max_frames=6).tolist()
[0, 50, 100, 150, 200, 250]
>>> frame_indices(3).tolist()
[0, 1, 2]
"""
from __future__ import annotations

import math

import numpy as np

from ..control import approach_rate
from ..control_core import out_of_reach
from ..lessons.part1 import PLOT_LIMITS
from .maps import wrapped_path
from .robot import (ARROW_WIDTH, DISCARDED_COLOR, REALISED_COLOR, REQUESTED_COLOR, TARGET_COLOR, RobotArtist,
                    move_arrow, plot_robot, plot_velocity_arrow, run_color)
from .views import FigureView, grid, new_axes

__all__ = ["plot_velocities", "plot_error", "plot_error_norm", "plot_joint_offset", "frame_indices",
           "plot_trajectory_frame", "plot_run_summary", "TrajectoryAnimation", "plot_joint_motion",
           "plot_posture_runs", "plot_damping_comparison", "sample_title", "decades", "time_limit"]

#: The least value a log axis shows [m or rad/s]: a run that reaches 0 exactly stays on the plot.
LOG_FLOOR = 1e-16
#: The end effector's path: a thin purple line.
PATH_STYLE = dict(color="tab:purple", lw=1, alpha=0.8, label="end-effector path")
#: The error of a run, in every figure and panel that draws one run's error.
ERROR_COLOR = TARGET_COLOR
#: The target: a blue 'x'.
TARGET_STYLE = dict(color=TARGET_COLOR, ms=11, mew=2.5, label="target")


def on_log_axis(values):
    """``values`` raised to :data:`LOG_FLOOR` where smaller, so that a log axis can show them (zeros included)."""
    return np.maximum(values, LOG_FLOOR)


def decades(*curves, empty=(1e-6, 1.0)):
    """Limits of a log axis on whole decades around the positive values of ``curves``, with
    room above the largest (``empty`` if there are none). Few distinct limits mean that a
    panel's cached backgrounds serve many runs.

    >>> decades([0.02, 0.3, 0.0])
    (0.01, 1.0)
    """
    values = np.concatenate([np.ravel(c) for c in curves]) if curves else np.zeros(0)
    values = values[np.isfinite(values) & (values > 0)]
    if not values.size:
        return empty
    low = math.floor(math.log10(values.min()))
    high = max(math.ceil(math.log10(1.5 * values.max())), low + 1)
    return 10.0 ** low, 10.0 ** high


def time_limit(last, at_least=0.0):
    """The end of a time (or step) axis: the first of 1, 2, 5 × 10^k at or after ``last``.

    >>> time_limit(0.072), time_limit(0.25), time_limit(0.0, 0.001)
    (0.1, 0.5, 0.001)
    """
    last = max(float(last), float(at_least), 1e-12)
    power = 10.0 ** math.floor(math.log10(last))
    for mantissa in (1, 2, 5, 10):
        end = mantissa * power
        if end >= last * (1 - 1e-9):
            return float(f"{end:.12g}")
    return 10 * power


def _time_axis(ax, end=None, label="time [s]"):
    """A time axis from 0 (to ``end``) with at most six short tick labels ("0.05", not "0.05000")."""
    from matplotlib.ticker import FuncFormatter, MaxNLocator

    if end is not None:
        ax.set_xlim(0, end)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:.6g}"))
    ax.set_xlabel(label)


def _speed(run):
    """‖θ̇‖ per sample of a run, for a log axis [rad/s]."""
    return on_log_axis(np.linalg.norm(run.theta_dot, axis=1))


def plot_velocities(trajectory, ax=None, *, limits=5.0):
    """Desired (dashed) against achieved (solid) task velocity, one panel for each of x, y, z.

    ``ax``: three axes, or None for a new figure. y-limits are [-limits, limits] m/s, the
    time axis spans the run; the legend sits below the plots. Returns the three axes.
    """
    if trajectory.td_dot is None:
        raise ValueError("plot_velocities needs an open-loop run (a trajectory with td_dot)")
    axes = new_axes(ax, nrows=3, figsize=(5.5, 5.0), sharex=True)
    for i, (ax, name) in enumerate(zip(axes, "xyz")):
        ax.plot(trajectory.time, trajectory.td_dot[:, i], "--", color=REQUESTED_COLOR, lw=2, label="desired")
        ax.plot(trajectory.time, trajectory.t_dot[:, i], "-", color=REALISED_COLOR, lw=2, label="achieved")
        ax.set_ylim(-limits, limits)
        ax.set_ylabel(f"$\\dot t_{name}$ [m/s]")
        grid(ax)
    axes[0].set_title("Task-space velocity: desired vs achieved")
    _time_axis(axes[-1], trajectory.time[-1] if trajectory.time[-1] > 0 else trajectory.tau)
    axes[-1].legend(loc="upper center", bbox_to_anchor=(0.5, -0.5), ncols=2, frameon=False)
    return axes


def _prediction_label(robot, radius):
    """The legend of the predicted curve: the rate it uses, in the lesson's symbols (no numbers,
    so that a panel's legend, part of its cached background, serves every run of a kind)."""
    if robot is None:
        return r"predicted $|1-\eta\tau|^k$ (if $JJ^+ = I$)"
    if radius is None:
        return r"predicted $|1-\eta\tau|^k$"
    if getattr(robot, "dof", None) == 1:
        return r"predicted $|1-\eta'\tau|^k$, $\eta' = \eta\|t_d\|/l_1$"
    return rf"predicted $|1-\eta'\tau|^k$, $\eta' = \eta\|t_d\|/r$, r = {radius:g} m"


def plot_error(trajectory, ax=None, *, log=True, predicted=True, robot=None, ylim=None):
    r"""The error :math:`\|\tilde t_k\| = \|t_k - t_d\|` of a closed-loop run against time.

    ``predicted`` adds the first-order prediction of the discrete loop,
    :math:`|1 - \eta'\tau|^k \approx e^{-\eta' t}` at sample k, with the rate η' of
    :func:`dqlesson.control.approach_rate`: η where :math:`JJ^+ = I` (without ``robot`` that
    is assumed, and the legend says so), :math:`\eta\|t_d\|/l_1` for the 1-DoF robot. With
    ``robot`` given and the target out of its reach (:func:`dqlesson.control_core.out_of_reach`, the decision the
    run's messages use), the error cannot fall below the
    distance of the target from the workspace: that floor is drawn, and so is the distance to
    the nearest reachable point, the part that does shrink (the prediction then starts from
    that curve; for the centre of a circle, where every point is nearest, neither is drawn).
    The log axis spans whole decades (or ``ylim``), the time axis 0 … :func:`time_limit`; the
    legend sits below the plot. Returns the axes.
    """
    if trajectory.error is None:
        raise ValueError("plot_error needs a closed-loop run (a trajectory with an error)")
    (ax,) = new_axes(ax, figsize=(5.5, 3.8))
    time, norm = trajectory.time, trajectory.error_norm
    shown = on_log_axis if log else np.asarray
    ax.plot(time, shown(norm), "-", color=ERROR_COLOR, lw=2, label=r"error $\|\tilde{t}\| = \|t - t_d\|$")
    start, measured, distances = norm[0], [norm], False
    if robot is not None:
        out, nearest, floor = out_of_reach(robot, trajectory.td)     # the messages' decision, not one of its own
        if out:
            distances = True
            ax.axhline(floor, color=DISCARDED_COLOR, ls=":", lw=1.5, label="distance target–workspace")
            measured.append([floor])
            if np.hypot(*trajectory.td[:2]) > 0:
                approach = np.linalg.norm(trajectory.t - nearest, axis=1)
                ax.plot(time, shown(approach), "-", color=REALISED_COLOR, lw=1.5,
                        label="distance to the nearest reachable point")
                start = approach[0]
                measured.append(approach)
            else:  # every point of the circle is nearest: there is nothing to approach
                predicted = False
    if predicted and trajectory.eta is not None and start > 0:
        rate, radius = approach_rate(robot, trajectory.td, trajectory.eta) if robot is not None \
            else (trajectory.eta, None)
        steps = np.arange(trajectory.iterations)
        with np.errstate(under="ignore", over="ignore"):  # a diverging prediction leaves the axis at inf
            prediction = start * np.abs(1 - rate * trajectory.tau) ** steps
        ax.plot(time, shown(prediction), "--", color="black", lw=1.2,
                label=_prediction_label(robot, radius))
    if norm.max() == 0:
        ax.text(0.5, 0.5, "started on the target: the error is 0", transform=ax.transAxes, ha="center",
                color=TARGET_COLOR)
    if log:
        ax.set_yscale("log")
        # whole decades around the measured curves: a long run's prediction would otherwise
        # stretch the axis down to 1e-300 and flatten everything else
        ax.set_ylim(*(decades(*measured) if ylim is None else ylim))
    _time_axis(ax, time_limit(time[-1], trajectory.tau))
    ax.set_ylabel("distance [m]" if distances else r"error $\|\tilde{t}\|$ [m]")
    grid(ax, "both")
    ax.legend(loc="upper left", bbox_to_anchor=(-0.02, -0.2), frameon=False, borderaxespad=0,
              handlelength=2.5, labelspacing=0.3)
    ax.set_title("Error of the closed loop")
    return ax


def plot_error_norm(trajectory, ax=None, *, label=None, title=None, ylim=None, color=None):
    """‖t − td‖ against the step k (log y on whole decades, or ``ylim``), ``label`` in a legend,
    in ``color`` (default ``ERROR_COLOR``, as :func:`plot_error`: the same colour for every run).
    Returns the axes."""
    (ax,) = new_axes(ax, figsize=(5.0, 3.2))
    steps = np.arange(trajectory.iterations)
    ax.semilogy(steps, on_log_axis(trajectory.error_norm), color=ERROR_COLOR if color is None else color,
                label=label)
    ax.set_xlim(0, time_limit(max(trajectory.iterations - 1, 1)))
    ax.set_ylim(*(decades(trajectory.error_norm) if ylim is None else ylim))
    ax.set(xlabel="step k", ylabel=r"error $\|\tilde t_k\|$ [m]", title=title or "error of the run")
    grid(ax, "both")
    if label is not None:
        ax.legend(loc="upper right")
    return ax


def plot_joint_offset(trajectory, ax=None, *, joint=0, steps=None, title=None):
    r"""How joint ``joint`` approaches where it ends: :math:`\theta_k - \theta_\infty` (signed, on a
    symmetric-log axis) against the step k, for the first ``steps`` steps (default all).

    A norm cannot show an overshoot; this can: a sign change from one step to the next is the
    joint passing its final value (:math:`1 < \eta\tau < 2` in the directions it moves).
    :math:`\theta_\infty` is the run's ``final_theta``. Returns the axes.
    """
    (ax,) = new_axes(ax, figsize=(5.0, 3.2))
    offset = trajectory.theta[:, joint] - trajectory.final_theta[joint]
    if steps is not None:
        offset = offset[:steps]
    k = np.arange(len(offset))
    ax.plot(k, offset, "-", color="0.6", lw=1)
    positive = offset >= 0
    ax.plot(k[positive], offset[positive], "o", ms=3.5, color="tab:red", label=r"above $\theta_\infty$")
    ax.plot(k[~positive], offset[~positive], "o", ms=3.5, color="tab:blue", label=r"below $\theta_\infty$")
    ax.axhline(0, color="black", lw=0.8)
    # a log scale on either side of 0, down to a millionth of the largest offset (then linear),
    # labelled every second decade and at 0
    from matplotlib.ticker import FixedLocator

    top = math.ceil(math.log10(max(float(np.abs(offset).max()), 1e-12)))
    linthresh = 10.0 ** (top - 6)
    ax.set_yscale("symlog", linthresh=linthresh)
    decades_shown = [10.0 ** e for e in range(top, top - 6, -2)]
    ax.yaxis.set_major_locator(FixedLocator([*decades_shown, 0.0, *(-d for d in decades_shown)]))
    ax.set(xlabel="step k", ylabel=rf"$\theta_{joint + 1} - \theta_{{{joint + 1},\infty}}$ [rad]",
           title=title or f"joint {joint + 1} against its final value")
    grid(ax)
    ax.legend(loc="upper right")
    return ax


def frame_indices(n_samples, max_frames=100):
    """At most ``max_frames`` sample indices spread evenly over a run, first and last included."""
    if n_samples < 1:
        raise ValueError(f"a run has at least one sample, got {n_samples}")
    if max_frames < 2:
        raise ValueError(f"max_frames must be at least 2, got {max_frames}")
    return np.unique(np.linspace(0, n_samples - 1, min(n_samples, max_frames)).round().astype(int))


def sample_title(trajectory, k):
    """The one way the course names a sample: its time kτ and its number, ``t = 0.072 s (sample 73 of 73)``."""
    k = int(k) % trajectory.iterations
    return f"t = {trajectory.time[k]:.3f} s (sample {k + 1} of {trajectory.iterations})"


def plot_trajectory_frame(robot, trajectory, k, ax=None, *, target=None, limits=PLOT_LIMITS, title=None):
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
               title=title if title is not None else sample_title(trajectory, k))
    if target is not None:
        ax.plot([target[0]], [target[1]], "x", **TARGET_STYLE)
    return ax


def _velocity_arrows(robot, theta, ax, scale):
    """The open loop's desired and achieved velocity arrows at the end effector (not yet moved:
    :func:`_move_velocity_arrows`), ``scale`` m per m/s, with their legend below the axes. The
    desired arrow is wide and below, the achieved one narrow on top: both stay visible."""
    arrows = {}
    for name, color, lw, z in (("desired", REQUESTED_COLOR, 2.2 * ARROW_WIDTH, 4),
                               ("achieved", REALISED_COLOR, ARROW_WIDTH, 5)):
        arrows[name] = plot_velocity_arrow(robot, theta, np.zeros(3), ax, color=color, lw=lw, zorder=z,
                                           label=f"{name} velocity ({scale:g} m per m/s)")
    ax.legend(handles=[line for line in ax.lines if "velocity" in line.get_label()], loc="upper center",
              bbox_to_anchor=(0.5, -0.14), frameon=False)
    return arrows


def _move_velocity_arrows(arrows, run, k, scale):
    """Put the arrows of :func:`_velocity_arrows` at sample ``k`` of an open-loop ``run``."""
    if not arrows:                  # no arrows (a closed-loop run, a DH arm's run): nothing to read
        return
    velocities = {"desired": run.td_dot, "achieved": run.t_dot}
    for name, arrow in arrows.items():
        move_arrow(arrow, run.t[k], scale * velocities[name][k])


def plot_run_summary(robot, trajectory, ax=None, *, limits=PLOT_LIMITS, dpi=None, velocity_scale=None):
    """A static figure of a run: the robot at its last sample with the path (and the
    target, closed loop) beside the velocity plots (open loop) or the error plot (closed
    loop). With ``velocity_scale`` [m per m/s], an open-loop run's desired and achieved
    velocities at that sample are arrows at the end effector, as in the panel's animation.

    ``ax``: None for a new off-screen :class:`FigureView` (10 in × 4.5 in at ``dpi``, default
    :func:`~dqlesson.drawing.views.panel_dpi`), or a matplotlib Figure (or SubFigure) to draw
    in. Returns the FigureView, or the figure's new axes (robot first).
    """
    view = None
    if ax is None:
        view = FigureView(figsize=(10, 4.5), dpi=dpi, nrows=0)
        ax = view.figure
    layout = ax.add_gridspec(3, 2)
    figure = ax
    robot_ax = figure.add_subplot(layout[:, 0])
    plot_trajectory_frame(robot, trajectory, -1, robot_ax, target=trajectory.td, limits=limits)
    if trajectory.td_dot is not None and velocity_scale is not None:
        last = len(trajectory.time) - 1
        _move_velocity_arrows(_velocity_arrows(robot, trajectory.theta[last], robot_ax, velocity_scale), trajectory,
                              last, velocity_scale)
    if trajectory.td_dot is not None:
        first = figure.add_subplot(layout[0, 1])
        axes = [first] + [figure.add_subplot(layout[i, 1], sharex=first) for i in (1, 2)]
        plot_velocities(trajectory, axes)
    else:
        axes = [figure.add_subplot(layout[:, 1])]
        plot_error(trajectory, axes[0], robot=robot)
    if view is None:
        return [robot_ax, *axes]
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
    before the first run). The title names the sample shown (:func:`sample_title`), or is the
    fixed ``title`` if one is given (a panel then shows the sample beside its frame slider:
    a text drawn anew costs more than the rest of a frame).
    """

    def __init__(self, robot, trajectory=None, *, theta=None, target=None, limits=PLOT_LIMITS, max_frames=100,
                 velocity_scale=None, figsize=(4.5, 4.5), dpi=None, title=None):
        self.robot, self.limits, self.max_frames = robot, limits, max_frames
        self.view = FigureView(figsize=figsize, dpi=dpi)
        ax = self.view.ax
        start = trajectory.theta[0] if trajectory is not None else (np.zeros(robot.dof) if theta is None else theta)
        self.path, = ax.plot([], [], "-", **PATH_STYLE)
        self.title = title
        self.robot_artist = RobotArtist(robot, start, ax, limits=limits, title="no run yet" if title is None else title)
        self.target, = ax.plot([], [], "x", **TARGET_STYLE)
        self.velocity_scale = velocity_scale
        self.arrows = {} if velocity_scale is None else _velocity_arrows(robot, start, ax, velocity_scale)
        # everything that moves from frame to frame is drawn over a cached background
        self.view.animate(self.path, *self.robot_artist.artists, self.target, *self.arrows.values(),
                          *([ax.title] if title is None else []))
        self.trajectory, self.frames, self.k = None, np.zeros(0, dtype=int), None
        self.cursors = []  # (view, line) pairs: where the frame is on a time plot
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
        _move_velocity_arrows(self.arrows, run, k, self.velocity_scale)
        for _, line in self.cursors:
            line.set_xdata([run.time[k], run.time[k]])
        if self.title is None:
            self.view.ax.set_title(sample_title(run, k))
        self.k = k
        return k

    def png(self) -> bytes:
        """The frame shown, as PNG bytes."""
        return self.view.png()

    def add_time_cursor(self, view, *axes):
        """Mark the time of the frame shown on time plots: a vertical line in each of ``axes``
        (axes of ``view``, a :class:`FigureView` whose x-axis is time [s]), moved by :meth:`show`.
        Returns the lines. ``cursor_views`` are the views that then change with each frame."""
        lines = []
        for ax in axes:
            line = ax.axvline(0.0, color="black", lw=1.2, ls="-", alpha=0.6, zorder=6, label="_frame")
            view.animate(line)
            self.cursors.append((view, line))
            lines.append(line)
        return lines

    @property
    def cursor_views(self):
        """The views other than ``view`` that :meth:`show` changes (time cursors), each once."""
        views = []
        for view, _ in self.cursors:
            if view is not self.view and all(view is not v for v in views):
                views.append(view)
        return views

    def frame_title(self):
        """What the frame slider's label says: ``frame i of n`` and the sample it shows
        (:func:`sample_title`), or "" before the first run."""
        if self.trajectory is None or self.k is None:
            return ""
        i = int(np.searchsorted(self.frames, self.k))
        return f"frame {i + 1} of {len(self.frames)}: {sample_title(self.trajectory, self.k)}"


def plot_joint_motion(runs, labels, ax=None, *, joint=1, xlim=None):
    """Joint-speed norm ‖θ̇‖ (log scale) and joint ``joint``'s angle wrapped to (−π, π] against
    time, one curve per Trajectory in ``runs`` (run b in ``run_color(b)``). ``ax``: two axes or
    None. Returns the two axes."""
    axes = new_axes(ax, ncols=2, figsize=(9.0, 3.5))
    for b, (run, label) in enumerate(zip(runs, labels)):
        axes[0].semilogy(run.time, _speed(run), color=run_color(b), label=label)
        # wrapped angles jump by 2π where they pass ±π: a break there, not a line across the plot
        wrapped = wrapped_path(run.theta[:, [joint]])
        axes[1].plot(_with_breaks(run.time, wrapped[:, 0]), wrapped[:, 0], color=run_color(b), label=label)
    axes[0].set(ylabel=r"$\|\dot\theta\|$ [rad/s]", title="joint speed")
    axes[1].set(ylabel=rf"$\theta_{joint + 1}$ (wrapped to $(-\pi, \pi]$) [rad]", title=f"joint {joint + 1}")
    for ax in axes:
        _time_axis(ax)
        grid(ax)
        ax.legend()
        if xlim is not None:
            ax.set_xlim(*xlim)
    return axes


def _with_breaks(x, broken):
    """``x`` with a NaN inserted wherever ``broken`` (x's values with NaN rows added) has one."""
    out = np.full(len(broken), np.nan)
    out[~np.isnan(broken)] = x
    return out


def plot_damping_comparison(batch, ax=None, *, ylims=(None, None)):
    """Runs 0 (pseudo-inverse) and 1 (damped) of a BatchTrajectory: error norm and joint-speed
    norm against time, both log scale on whole decades (or ``ylims``, one per plot); run b in
    ``run_color(b)``. ``ax``: two axes or None. Returns the axes."""
    axes = new_axes(ax, ncols=2, figsize=(8.8, 3.2))
    for b, style in [(0, "-"), (1, "--")]:
        run = batch.run(b)
        label = "pseudo-inverse" if batch.damping[b] == 0 else rf"damped, $\lambda$ = {batch.damping[b]:g} m"
        axes[0].semilogy(run.time, on_log_axis(run.error_norm), style, color=run_color(b), label=label)
        axes[1].semilogy(run.time, _speed(run), style, color=run_color(b), label=label)
    end = time_limit(batch.time.max(), batch.tau.max())
    axes[0].set(ylabel=r"error $\|\tilde t\|$ [m]", title="task error",
                ylim=ylims[0] or decades(batch.error_norm))
    axes[1].set(ylabel=r"joint speed $\|\dot\theta\|$ [rad/s]", title="joint speed",
                ylim=ylims[1] or decades(np.linalg.norm(batch.theta_dot, axis=-1)))
    for ax in axes:
        _time_axis(ax, end)
        grid(ax, "both")
        ax.legend()
    return axes


def plot_posture_runs(robot, batch, ax=None, *, limits=2.2, labels=None):
    """A redundant chain from several initial postures to one target: initial postures faint,
    final postures solid, end-effector paths dotted, run b in ``run_color(b)``, the target a blue
    'x'. ``labels``: the legend's name of each run (default "posture b"). The legend says which
    line is which and sits below the plot. Returns the axes."""
    from matplotlib.lines import Line2D

    (ax,) = new_axes(ax, figsize=(4.8, 4.8))
    labels = [f"posture {b}" for b in range(batch.size)] if labels is None else list(labels)
    for b in range(batch.size):
        run, color = batch.run(b), run_color(b)
        p = robot.joint_positions(run.theta[0])
        ax.plot(p[:, 0], p[:, 1], "-", color=color, lw=1.5, alpha=0.35)
        ax.plot(run.t[:, 0], run.t[:, 1], ":", color=color, lw=1)
        plot_robot(robot, batch.final_theta[b], ax=ax, limits=limits, color=color, label=f"{labels[b]}: final")
    ax.plot(*batch.td[0, :2], "x", color=TARGET_STYLE["color"], ms=12, mew=3, label="target")
    ax.set_title(f"{robot.dof} joints, one target (blue ×): different final postures")
    keys = [Line2D([], [], color="0.3", lw=1.5, alpha=0.35, label="faint: initial posture"),
            Line2D([], [], color="0.3", ls=":", lw=1, label="dotted: end-effector path")]
    ax.legend(handles=[*(line for line in ax.lines if line.get_label().endswith(": final")), *keys],
              loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=2, frameon=False)
    return ax
