"""Drawing: robots, trajectories, velocity and error plots (the only module importing matplotlib)."""
from __future__ import annotations

import numpy as np


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(4.5, 4.5))
    return ax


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
    ax.set_xlim(-limits, limits)
    ax.set_ylim(-limits, limits)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)
    ax.set_title(title if title is not None else f"{type(robot).__name__} in the xy-plane")
    return ax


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
