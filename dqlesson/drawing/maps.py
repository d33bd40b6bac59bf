r"""Maps of the explorations (:mod:`dqlesson.explorations`): colour over a grid of two parameters.

Every ``plot_*`` is ``plot_*(data, ax=None, *, options)`` (``ax`` one axes or a sequence of
them; None: a new pyplot figure), adds its colour bars to the axes' figure and returns the axes. Joint paths drawn over a map are wrapped to
(−π, π] and broken where they wrap, so that no line crosses the map:

>>> wrapped_path([[3.0, 0.0], [3.3, 0.0]]).round(3).tolist()
[[3.0, 0.0], [nan, nan], [-2.983, 0.0]]
"""
from __future__ import annotations

import numpy as np

from ..kinematics import wrap_angle
from .robot import run_color
from .views import new_axes

__all__ = ["plot_gain_sampling_map", "plot_final_point_map", "update_final_point_map", "plot_manipulability_map",
           "plot_joint_paths"]

#: The manipulability contour is drawn at this fraction of its largest value.
LOW_MANIPULABILITY = 0.02


def plot_gain_sampling_map(gain_map, ax=None, *, point=None):
    """Iterations to converge over η (x) and τ (y), log axes; runs that did not converge in grey.

    Draws the lines ητ = 2 and ητ = ``gain_map.limit`` (the robot's own limit) and, if given,
    ``point = (eta, tau)``. Returns the axes.
    """
    from matplotlib.colors import LogNorm

    (ax,) = new_axes(ax, figsize=(5.2, 4.0))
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
    # below the map (inside it the legend would hide cells), on the map's grey: the lines are white
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncols=3, facecolor="0.55", framealpha=1.0,
              edgecolor="none", columnspacing=1.0, handlelength=1.6)
    return ax


def plot_final_point_map(final_map, ax=None):
    """Two maps over initial angle (x) and target direction (y): how far from the nearest point
    of the circle the run ends (0 there, π at the farthest point), and how many steps it took.
    ``ax``: two axes or None. Returns the axes."""
    from matplotlib.colors import LogNorm

    axes = new_axes(ax, ncols=2, figsize=(9.6, 4.0))
    x, y = final_map.theta0, final_map.phi
    mesh = axes[0].pcolormesh(x, y, np.abs(final_map.offset), cmap="coolwarm", vmin=0, vmax=np.pi, shading="nearest")
    axes[0].figure.colorbar(mesh, ax=axes[0], label=r"final $|\theta - \varphi_d|$ [rad]", ticks=[0, np.pi / 2, np.pi],
                            pad=0.02)
    mesh = axes[1].pcolormesh(x, y, final_map.iterations, cmap="magma", norm=LogNorm(), shading="nearest")
    axes[1].figure.colorbar(mesh, ax=axes[1], label="iterations", pad=0.02)
    for ax, title in zip(axes, ["where it ends (red: farthest point)", "steps until the rule stops it"]):
        ax.set(xlabel=r"initial angle $\theta_0$ [rad]", title=title, aspect="equal")
    # one y-label for both maps (the right map's label would run into the left map's colour bar)
    axes[0].set_ylabel(r"target direction $\varphi_d$ [rad]")
    axes[1].tick_params(labelleft=False)
    axes[0].figure.suptitle(f"1-DoF robot, $|t_d|$ = {final_map.distance:g} m")
    return axes


def update_final_point_map(final_map, ax):
    """Show another map of the same grid in the axes ``ax`` of :func:`plot_final_point_map` (its
    colour meshes, the steps' colour scale and the title change; no axes are made). Returns the axes."""
    axes = list(ax)
    offset, steps = (ax.collections[0] for ax in axes[:2])
    if offset.get_array().shape != final_map.offset.shape:
        raise ValueError(f"the map's grid {final_map.offset.shape} is not the one drawn, {offset.get_array().shape}")
    offset.set_array(np.abs(final_map.offset))
    steps.set_array(final_map.iterations)
    steps.norm.vmin, steps.norm.vmax = final_map.iterations.min(), final_map.iterations.max()
    axes[0].figure.suptitle(f"1-DoF robot, $|t_d|$ = {final_map.distance:g} m")
    return axes


def wrapped_path(path):
    """Joint angles (K, n) wrapped to (−π, π], with a NaN row wherever they jump by more than π."""
    wrapped = wrap_angle(np.asarray(path, dtype=float))
    jumps = np.any(np.abs(np.diff(wrapped, axis=0)) > np.pi, axis=1)
    return np.insert(wrapped, np.flatnonzero(jumps) + 1, np.nan, axis=0)


def plot_manipulability_map(theta1, theta2, w, ax=None, *, paths=(), labels=()):
    """Manipulability w over the joint space (θ1 along x, θ2 along y), where it is small dashed,
    and joint paths (:func:`plot_joint_paths`) on top. Returns the axes."""
    (ax,) = new_axes(ax, figsize=(5.0, 4.0))
    mesh = ax.pcolormesh(theta1, theta2, w, cmap="cividis", shading="nearest")
    ax.figure.colorbar(mesh, ax=ax, label=r"manipulability $w$ [m$^2$]")
    ax.contour(theta1, theta2, w, levels=[LOW_MANIPULABILITY * w.max()], colors="white", linestyles="--",
               linewidths=1)
    ax.set(xlabel=r"$\theta_1$ [rad]", ylabel=r"$\theta_2$ [rad]",
           title=f"dashed: w < {LOW_MANIPULABILITY:.0%} of its maximum")
    plot_joint_paths(paths, ax, labels=labels)
    return ax


def plot_joint_paths(paths, ax=None, *, labels=()):
    """Joint paths (each (K, 2) [rad], wrapped to (−π, π] and broken where they wrap; start ■,
    end ○) over a map of the joint space, path b in ``run_color(b)``, with a legend if labelled.
    Path 0 is solid and wide, the others dashed on top of it (as in :func:`plot_damping_comparison`):
    a path that runs along another leaves it visible between its dashes. Returns the axes."""
    (ax,) = new_axes(ax, figsize=(5.0, 4.0))
    for b, (path, label) in enumerate(zip(paths, list(labels) + [None] * len(paths))):
        path = wrapped_path(path)
        line, = ax.plot(path[:, 0], path[:, 1], "-" if b == 0 else "--", lw=3.5 if b == 0 else 2,
                        color=run_color(b), label=label)
        ax.plot(path[0, 0], path[0, 1], "s", ms=7, color=line.get_color())
        ax.plot(path[-1, 0], path[-1, 1], "o", ms=8, mfc="white", color=line.get_color())
    if len(paths) and any(labels):  # below the map, which it would otherwise hide part of
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncols=len(paths), frameon=False)
    return ax
