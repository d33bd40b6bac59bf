r"""Drawing: robots, velocity arrows, trajectories, velocity and error plots.

The only module of the package that imports matplotlib. Every ``plot_*`` function takes
``ax=None`` (a new pyplot figure then) and returns what it drew. Positions come from
``robot.joint_positions`` and velocities from the controllers' :class:`~dqlesson.control.Trajectory`:
nothing here computes kinematics.

For the interactive panels, :class:`FigureView` keeps one off-screen figure per panel and
renders it to PNG bytes, and :class:`RobotArtist` / :class:`TrajectoryAnimation` move the
artists of an existing drawing instead of drawing it again (a frame costs one PNG render).
"""
from __future__ import annotations

import io
import math

import numpy as np

__all__ = ["plot_robot", "plot_velocity_arrow", "plot_velocities", "plot_error",
           "plot_trajectory_frame", "plot_problem_definition", "plot_ikm", "plot_run_summary",
           "frame_indices", "FigureView", "RobotArtist", "TrajectoryAnimation",
           "plot_gain_sampling_map", "plot_error_norm", "plot_final_point_map", "plot_manipulability_map",
           "plot_damping_comparison", "plot_joint_motion", "plot_posture_runs"]

#: Colours used throughout the course.
REQUESTED, REALISED, DISCARDED, TARGET = "tab:gray", "tab:green", "tab:orange", "tab:blue"


def _axes(ax, figsize=(4.5, 4.5)):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
    return ax


def _plane(ax, limits):
    ax.set_xlim(-limits, limits)
    ax.set_ylim(-limits, limits)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)


def plot_robot(robot, theta, ax=None, *, limits=2.0, color="tab:red", title=None, label=None):
    """Draw a planar robot in the xy-plane: links as lines, base 'o', end effector 'x'.

    Returns the axes. ``limits`` sets both axes to [-limits, limits] metres.
    """
    ax = _axes(ax)
    p = robot.joint_positions(theta)
    ax.plot(p[:, 0], p[:, 1], "-", color=color, lw=3, solid_capstyle="round", label=label)
    if len(p) > 2:
        ax.plot(p[1:-1, 0], p[1:-1, 1], "o", color=color, ms=5, mfc="white")
    ax.plot([0], [0], "o", color="black", ms=8)
    ax.plot([p[-1, 0]], [p[-1, 1]], "x", color="black", ms=9, mew=2)
    _plane(ax, limits)
    ax.set_title(title if title is not None else f"{type(robot).__name__} in the xy-plane")
    return ax


class RobotArtist:
    """The lines of one :func:`plot_robot` drawing, movable to new joint values.

    ``set_theta(theta)`` moves the links, joints and end effector in place, which is about
    twice as fast as drawing the robot again.
    """

    def __init__(self, robot, theta, ax, **style):
        self.robot = robot
        before = len(ax.lines)
        plot_robot(robot, theta, ax, **style)
        lines = ax.lines[before:]
        self.links, self.end_effector = lines[0], lines[-1]
        self.joints = lines[1] if len(lines) == 4 else None
        self.positions = robot.joint_positions(theta)

    def set_theta(self, theta):
        """Move the drawing to ``theta``; returns the joint positions, shape (n + 1, 3)."""
        p = self.positions = self.robot.joint_positions(theta)
        self.links.set_data(p[:, 0], p[:, 1])
        if self.joints is not None:
            self.joints.set_data(p[1:-1, 0], p[1:-1, 1])
        self.end_effector.set_data([p[-1, 0]], [p[-1, 1]])
        return p


def _arrow(ax, start, vector, color, label=None, style="-|>", ls="-"):
    """An arrow from ``start`` (x, y) along ``vector`` (x, y) as an Annotation (``.xy`` is the tip)."""
    tip = (start[0] + vector[0], start[1] + vector[1])
    arrow = ax.annotate("", xy=tip, xytext=(start[0], start[1]),
                        arrowprops=dict(arrowstyle=style, color=color, lw=2.2, ls=ls, shrinkA=0, shrinkB=0))
    if label is not None:  # a proxy so that the arrow can appear in a legend
        ax.plot([], [], color=color, lw=2.2, ls=ls, label=label)
    return arrow


def plot_velocity_arrow(robot, theta, velocity, ax=None, *, scale=1.0, color=REALISED, label=None, ls="-"):
    r"""Draw the xy part of a task velocity [m/s] as an arrow from the end effector.

    The arrow is ``scale`` metres long per m/s (so, by default, the displacement in one
    second). Returns the :class:`matplotlib.text.Annotation`; ``.xytext`` is the end
    effector and ``.xy`` the tip.
    """
    ax = _axes(ax)
    v = np.asarray(velocity, dtype=float).ravel()
    if v.size != 3:
        raise ValueError(f"velocity must have 3 components (x, y, z) in m/s, got {v.size}: {velocity!r}")
    p = robot.joint_positions(theta)[-1]
    return _arrow(ax, p[:2], scale * v[:2], color, label=label, ls=ls)


def plot_velocities(trajectory, axes=None, *, limits=5.0):
    """Desired (dashed) against achieved (solid) task velocity, one panel for each of x, y, z.

    ``axes``: three axes, or None for a new figure. y-limits are [-limits, limits] m/s.
    Returns the three axes.
    """
    if axes is None:
        import matplotlib.pyplot as plt

        _, axes = plt.subplots(3, 1, figsize=(5.5, 5.0), sharex=True)
    if trajectory.td_dot is None:
        raise ValueError("plot_velocities needs an open-loop run (a trajectory with td_dot)")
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
    ax = _axes(ax, figsize=(5.5, 3.2))
    if trajectory.error is None:
        raise ValueError("plot_error needs a closed-loop run (a trajectory with an error)")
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
    ax = _axes(ax)
    k = int(k)
    if not -trajectory.iterations <= k < trajectory.iterations:
        raise IndexError(f"sample {k} is not in a run of {trajectory.iterations} samples")
    k %= trajectory.iterations
    path = trajectory.t[: k + 1]
    ax.plot(path[:, 0], path[:, 1], "-", color="tab:purple", lw=1, alpha=0.8, label="end-effector path")
    plot_robot(robot, trajectory.theta[k], ax, limits=limits,
               title=title if title is not None else _sample_title(trajectory, k))
    if target is not None:
        ax.plot([target[0]], [target[1]], "x", color=TARGET, ms=11, mew=2.5, label="target")
    return ax


def plot_problem_definition(robot, theta, ax=None, *, limits=None):
    r"""The problem-definition figure: the robot, the world frame :math:`\mathcal{F}_W`, each
    joint angle :math:`\theta_i` (as an arc, measured from the previous link), each link
    length :math:`l_i` and the end effector. Returns the axes."""
    ax = _axes(ax, figsize=(5, 5))
    reach = float(robot.reach)
    limits = 1.25 * reach if limits is None else limits
    p = robot.joint_positions(theta)
    angles = np.atleast_1d(np.asarray(theta, dtype=float))
    plot_robot(robot, theta, ax, limits=limits, title=f"The {robot.dof}-DoF planar robot")
    # the world frame
    axis = 0.45 * reach
    for vector, name in (((axis, 0), "x_W"), ((0, axis), "y_W")):
        _arrow(ax, (0, 0), vector, "black", style="->")
        ax.text(1.08 * vector[0] - 0.04 * reach, 1.08 * vector[1] + 0.03 * reach, f"${name}$", fontsize=12)
    ax.text(-0.2 * reach, -0.14 * reach, r"$\mathcal{F}_W$", fontsize=13)
    # the joint angles, from the direction of the previous link, and the link lengths
    heading = 0.0
    for i, (angle, length) in enumerate(zip(angles, robot.lengths), start=1):
        base = p[i - 1, :2]
        if i > 1:  # the previous link's direction, continued
            ax.plot(*np.c_[base, base + 0.35 * reach * np.array([math.cos(heading), math.sin(heading)])],
                    ":", color="gray", lw=1)
        radius = 0.18 * reach
        arc = np.linspace(heading, heading + angle, 40)
        ax.plot(base[0] + radius * np.cos(arc), base[1] + radius * np.sin(arc), color="tab:blue", lw=1.5)
        middle = heading + angle / 2
        ax.text(base[0] + 1.5 * radius * math.cos(middle), base[1] + 1.5 * radius * math.sin(middle),
                rf"$\theta_{i}$", color="tab:blue", fontsize=13, ha="center", va="center")
        heading += angle
        centre = (p[i - 1, :2] + p[i, :2]) / 2
        normal = np.array([-math.sin(heading), math.cos(heading)])
        ax.text(*(centre + 0.08 * reach * normal), rf"$l_{i}$", color="tab:red", fontsize=13, ha="center",
                va="center")
    ax.annotate("end effector", xy=p[-1, :2], xytext=p[-1, :2] + np.array([0.1, 0.18]) * reach,
                fontsize=11, arrowprops=dict(arrowstyle="->", color="black"))
    return ax


def plot_ikm(robot, coordinate, value, theta, other, ax=None, *, limits=2.0):
    """One inverse-kinematics solution: the robot at ``theta`` (solid), at the ``other``
    solution (faint), the chosen coordinate (``"tx"`` or ``"ty"`` = ``value``) as a dotted
    line; ``theta=None`` means out of reach (a note instead of a robot). Returns the axes."""
    ax = _axes(ax)
    formula = "arccos(tx / l1)" if coordinate == "tx" else "arcsin(ty / l1)"
    (ax.axvline if coordinate == "tx" else ax.axhline)(value, color=TARGET, ls=":", lw=1.5,
                                                       label=f"{coordinate} = {value:g} m")
    if theta is None:
        ax.plot([0], [0], "o", color="black", ms=8)
        _plane(ax, limits)
        ax.text(0, -0.4 * limits, f"|{coordinate}| > l1: out of reach,\nno joint value gives it",
                ha="center", color="#b00020")
        ax.set_title(f"by {coordinate}: no solution")
        return ax
    before = len(ax.lines)
    plot_robot(robot, other, ax, limits=limits)
    for line in ax.lines[before:]:
        line.set_alpha(0.25)
    plot_robot(robot, theta, ax, limits=limits, title=f"by {coordinate}: θ1 = {formula}")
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


class FigureView:
    """One off-screen matplotlib figure that renders itself to PNG bytes.

    Not managed by pyplot, so redrawing it thousands of times opens no windows and leaks
    no figures; the panels show the bytes in an image widget.
    """

    def __init__(self, figsize=(4.5, 4.5), dpi=80, nrows=1, ncols=1, *, freeze=True, **subplot_kw):
        # constrained layout costs as much as the drawing itself; a view whose artists only
        # move (freeze=True) keeps the layout of its first render
        self.freeze = freeze
        self.dpi = dpi
        self._layout = (figsize, nrows, ncols, subplot_kw)
        self.reset()

    def reset(self):
        """A new, empty figure of the same layout (for drawings that add axes, e.g. colour bars)."""
        from matplotlib.figure import Figure

        figsize, nrows, ncols, subplot_kw = self._layout
        self.figure = Figure(figsize=figsize, dpi=self.dpi, layout="constrained")
        self.axes = self.figure.subplots(nrows, ncols, squeeze=False, **subplot_kw).ravel() if nrows else []

    @property
    def ax(self):
        """The first (or only) axes."""
        return self.axes[0]

    def clear(self):
        for ax in self.axes:
            ax.clear()

    def png(self) -> bytes:
        """The figure as PNG bytes (no timestamp or version in the metadata: same state, same bytes)."""
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=self.dpi, metadata={"Software": None})
        if self.freeze:
            self.figure.set_layout_engine("none")
        return buffer.getvalue()


class TrajectoryAnimation:
    """Frames of a recorded run, drawn by moving the artists of one figure.

    ``frames`` are at most ``max_frames`` sample indices (see :func:`frame_indices`);
    ``show(i)`` draws frame i (robot at ``theta[frames[i]]``, path so far, target) and
    ``set_trajectory`` swaps in a new run without making a new figure.
    """

    def __init__(self, robot, trajectory, *, target=None, limits=2.0, max_frames=100, velocity_scale=None,
                 figsize=(4.5, 4.5), dpi=80):
        self.robot, self.limits, self.max_frames = robot, limits, max_frames
        self.view = FigureView(figsize=figsize, dpi=dpi)
        ax = self.view.ax
        self.path, = ax.plot([], [], "-", color="tab:purple", lw=1, alpha=0.8, label="end-effector path")
        self.robot_artist = RobotArtist(robot, trajectory.theta[0], ax, limits=limits)
        self.target, = ax.plot([], [], "x", color=TARGET, ms=11, mew=2.5, label="target")
        # desired and achieved velocity as arrows, velocity_scale metres per m/s (open loop)
        self.velocity_scale = velocity_scale
        self.arrows = {}
        if velocity_scale is not None:
            zero = np.zeros(3)
            for name, color in (("desired", REQUESTED), ("achieved", REALISED)):
                self.arrows[name] = plot_velocity_arrow(robot, trajectory.theta[0], zero, ax, color=color,
                                                        label=f"{name} velocity ({velocity_scale:g} m per m/s)")
            ax.legend(handles=[l for l in ax.lines if "velocity" in l.get_label()], loc="lower left",
                      fontsize="x-small")
        self.set_trajectory(trajectory, target=target)

    def set_trajectory(self, trajectory, *, target=None):
        """Use a new run (and target, (x, y[, z]) or None); shows its last frame."""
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
            start = run.t[k, :2]
            arrow.xyann = tuple(start)
            arrow.xy = tuple(start + self.velocity_scale * velocities[name][k, :2])
        self.view.ax.set_title(_sample_title(run, k))
        self.k = k
        return k

    def png(self) -> bytes:
        return self.view.png()


# --- explorations ---
def _figure(axes, count, width=4.2, height=3.6):
    if axes is not None:
        return list(np.atleast_1d(axes))
    import matplotlib.pyplot as plt

    _, axes = plt.subplots(1, count, figsize=(width * count, height), layout="constrained")
    return list(np.atleast_1d(axes))


def plot_gain_sampling_map(gain_map, ax=None, *, point=None):
    """Iterations to converge over η (x) and τ (y), log axes; runs that did not converge in grey.

    Draws the lines ητ = 2 and ητ = ``gain_map.limit`` (the robot's own limit) and, if given,
    ``point = (eta, tau)``. Returns the axes.
    """
    from matplotlib.colors import LogNorm

    (ax,) = _figure(ax, 1, 5.2, 4.0)
    ax.set_facecolor("0.55")
    shown = np.ma.masked_where(~gain_map.converged, gain_map.iterations)
    mesh = ax.pcolormesh(gain_map.eta, gain_map.tau, shown, norm=LogNorm(vmin=1, vmax=gain_map.max_iterations),
                         cmap="viridis", shading="nearest")
    ax.figure.colorbar(mesh, ax=ax, label="iterations to converge")
    eta = np.array([gain_map.eta.min(), gain_map.eta.max()])
    ax.plot(eta, 2 / eta, "w--", lw=1.5, label=r"$\eta\tau = 2$")
    if not np.isclose(gain_map.limit, 2):
        ax.plot(eta, gain_map.limit / eta, "w-", lw=1.5, label=rf"$\eta\tau = {gain_map.limit:.3g}$ (this target)")
    if point is not None:
        ax.plot(*point, "r*", ms=14, mec="white", label="chosen run")
    ax.set(xscale="log", yscale="log", xlim=(eta[0], eta[1]), ylim=(gain_map.tau.min(), gain_map.tau.max()),
           xlabel=r"gain $\eta$ [1/s]", ylabel=r"sampling time $\tau$ [s]",
           title="grey: not converged in %d steps" % gain_map.max_iterations)
    ax.legend(loc="lower left", fontsize=8, framealpha=0.8)
    return ax


def plot_error_norm(trajectory, ax=None, *, label=None, title=None):
    """‖t − td‖ against the step k (log y). Returns the axes."""
    (ax,) = _figure(ax, 1, 5.0, 3.2)
    ax.semilogy(np.arange(trajectory.iterations), np.maximum(trajectory.error_norm, 1e-16), label=label)
    ax.set(xlabel="step k", ylabel=r"$\|\tilde t_k\|$ [m]", title=title or "error of the run")
    ax.grid(True, which="both", alpha=0.3)
    return ax


def plot_final_point_map(final_map, axes=None):
    """Two maps over initial angle (x) and target direction (y): how far from the nearest point
    of the circle the run ends (0 there, π at the farthest point), and how many steps it took.
    Returns the axes."""
    from matplotlib.colors import LogNorm

    axes = _figure(axes, 2, 4.8, 4.0)
    x, y = final_map.theta0, final_map.phi
    mesh = axes[0].pcolormesh(x, y, np.abs(final_map.offset), cmap="coolwarm", vmin=0, vmax=np.pi, shading="nearest")
    axes[0].figure.colorbar(mesh, ax=axes[0], label=r"final $|\theta - \varphi_d|$ [rad]", ticks=[0, np.pi / 2, np.pi])
    mesh = axes[1].pcolormesh(x, y, final_map.iterations, cmap="magma", norm=LogNorm(), shading="nearest")
    axes[1].figure.colorbar(mesh, ax=axes[1], label="iterations")
    for ax, title in zip(axes, ["where it ends (red: farthest point)", "steps until the rule stops it"]):
        ax.set(xlabel=r"initial angle $\theta_0$ [rad]", ylabel=r"target direction $\varphi_d$ [rad]",
               title=title, aspect="equal")
    axes[0].figure.suptitle(f"1-DoF robot, $|t_d|$ = {final_map.distance:g} m")
    return axes


def _wrapped_path(path):
    """Joint angles wrapped to (−π, π], with NaN rows where they jump, for drawing over a map."""
    wrapped = np.angle(np.exp(1j * np.asarray(path)))
    jumps = np.any(np.abs(np.diff(wrapped, axis=0)) > np.pi, axis=1)
    return np.insert(wrapped, np.flatnonzero(jumps) + 1, np.nan, axis=0)


def plot_manipulability_map(theta1, theta2, w, ax=None, *, paths=(), labels=()):
    """Manipulability w over the joint space (θ1 along x, θ2 along y), where it is small dashed,
    and joint paths (each (K, 2), wrapped to (−π, π]; start ■, end ○) on top. Returns the axes."""
    (ax,) = _figure(ax, 1, 5.0, 4.0)
    mesh = ax.pcolormesh(theta1, theta2, w, cmap="cividis", shading="nearest")
    ax.figure.colorbar(mesh, ax=ax, label=r"manipulability $w$ [m$^2$]")
    ax.contour(theta1, theta2, w, levels=[0.02 * w.max()], colors="white", linestyles="--", linewidths=1)
    for path, label in zip(paths, list(labels) + [None] * len(paths)):
        path = _wrapped_path(path)
        line, = ax.plot(path[:, 0], path[:, 1], "-", lw=1.5, label=label)
        ax.plot(path[0, 0], path[0, 1], "s", ms=6, color=line.get_color())
        ax.plot(path[-1, 0], path[-1, 1], "o", ms=7, mfc="white", color=line.get_color())
    ax.set(xlabel=r"$\theta_1$ [rad]", ylabel=r"$\theta_2$ [rad]", title="dashed: w < 2 % of its maximum")
    if paths and any(labels):
        ax.legend(fontsize=8, loc="upper right")
    return ax


def plot_damping_comparison(batch, axes=None):
    """Runs 0 (pseudo-inverse) and 1 (damped) of a BatchTrajectory: error norm and joint-speed
    norm against time, both log scale. Returns the axes."""
    axes = _figure(axes, 2, 4.4, 3.2)
    for b, style in [(0, "-"), (1, "--")]:
        run = batch.run(b)
        label = "pseudo-inverse" if batch.damping[b] == 0 else rf"damped, $\lambda$ = {batch.damping[b]:g} m"
        axes[0].semilogy(run.time, np.maximum(run.error_norm, 1e-16), style, label=label)
        axes[1].semilogy(run.time, np.maximum(np.linalg.norm(run.theta_dot, axis=1), 1e-16), style, label=label)
    axes[0].set(xlabel="time [s]", ylabel=r"$\|\tilde t\|$ [m]", title="task error")
    axes[1].set(xlabel="time [s]", ylabel=r"$\|\dot\theta\|$ [rad/s]", title="joint speed")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    return axes


def plot_joint_motion(runs, labels, axes=None, *, joint=1, xlim=None):
    """Joint-speed norm ‖θ̇‖ (log scale) and joint ``joint``'s angle wrapped to (−π, π] against
    time, one curve per Trajectory in ``runs``. Returns the two axes."""
    axes = _figure(axes, 2, 4.5, 3.5)
    for run, label in zip(runs, labels):
        axes[0].semilogy(run.time, np.maximum(np.linalg.norm(run.theta_dot, axis=1), 1e-16), label=label)
        axes[1].plot(run.time, np.angle(np.exp(1j * run.theta[:, joint])), label=label)
    axes[0].set(xlabel="time [s]", ylabel=r"$\|\dot\theta\|$ [rad/s]", title="joint speed")
    axes[1].set(xlabel="time [s]", ylabel=rf"$\theta_{joint + 1}$ (wrapped) [rad]", title=f"joint {joint + 1}")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        if xlim is not None:
            ax.set_xlim(*xlim)
    return axes


def plot_posture_runs(robot, batch, ax=None, *, limits=2.2):
    """A redundant chain from several initial postures to one target: initial postures faint,
    final postures solid, end-effector paths thin, the target a blue 'x'. Returns the axes."""
    import matplotlib.pyplot as plt

    (ax,) = _figure(ax, 1, 4.8, 4.8)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for b in range(batch.size):
        run, color = batch.run(b), colors[b % len(colors)]
        p = robot.joint_positions(run.theta[0])
        ax.plot(p[:, 0], p[:, 1], "-", color=color, lw=1.5, alpha=0.35)
        ax.plot(run.t[:, 0], run.t[:, 1], ":", color=color, lw=1)
        plot_robot(robot, batch.final_theta[b], ax=ax, limits=limits, color=color, label=f"posture {b}")
    ax.plot(*batch.td[0, :2], "x", color="blue", ms=12, mew=3)
    ax.set_title(f"{robot.dof} joints, one target: different final postures")
    ax.legend(fontsize=8, loc="lower left")
    return ax
