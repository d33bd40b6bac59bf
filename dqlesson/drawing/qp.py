r"""Lesson 8's figures: the joint histories with their limits, distances over time against their bound, and the
workspace entities (points, lines, planes, a sphere) seen from above, beside the arm of
:func:`dqlesson.drawing.serial.plot_serial_arm`.

Every ``plot_*`` takes its data first, ``ax=None`` (one axes or a sequence of them; a new pyplot figure when
None) and returns what it drew. Nothing here computes a distance or runs a controller: runs come from
:func:`dqlesson.robotics.qp_control_run`, distances from :mod:`dqlesson.constraints`.

>>> from matplotlib.figure import Figure
>>> ax = Figure().add_subplot()
>>> line, arrow = plot_plane_top_view((0.0, -1.0, 0.0), -2.0, ax, limits=3.0)   # y = 2, normal -ĵ
>>> line.get_xydata().tolist()
[[-3.0, 2.0], [3.0, 2.0]]
"""
from __future__ import annotations

import numpy as np

from .views import grid, new_axes

__all__ = ["plot_joint_histories", "plot_distances", "plot_point_top_view", "plot_line_top_view",
           "plot_plane_top_view", "plot_circle_top_view"]


def plot_joint_histories(time, q, lower, upper, ax=None, *, ylim=(-1.0, 1.0)):
    """Each joint's value over time in its own axes (a 3 × 3 grid for up to nine joints), its limits as black lines.

    Parameters
    ----------
    time : array (N,)
        [s].
    q : array (N, n)
        The joint values [rad], n ≤ 9 for the default grid.
    lower, upper : array (n,)
        The limits [rad].
    ax : sequence of at least n Axes, optional
        Where to draw (a new 3 × 3 pyplot grid when None).
    ylim : (low, high)

    Returns
    -------
    list of Axes
        The n axes drawn in (the grid's spare axes are switched off).
    """
    q = np.asarray(q, dtype=float)
    n = q.shape[1]
    made = ax is None
    axes = new_axes(ax, 3, 3, figsize=(9.0, 6.5))
    for j, ax in enumerate(axes[:n]):
        ax.plot(time, q[:, j], color=f"C{j % 10}", lw=1.6)
        for bound in (lower[j], upper[j]):
            ax.axhline(bound, color="black", lw=1.2)
        ax.set(title=f"joint {j + 1}", ylim=ylim, xlim=(time[0], time[-1]))
        if j + 3 >= n:                 # the lowest axes of its column
            ax.set_xlabel("time [s]")
        if j % 3 == 0:
            ax.set_ylabel("q [rad]")
        grid(ax)
    if made:
        for ax in axes[n:]:
            ax.set_axis_off()
    return axes[:n]


def plot_distances(time, distances, ax=None, *, labels=None, bound=0.0, bound_label="zero", ylabel="distance [m]",
                   title=None):
    """Distances over time, one line per column, with the bound they must respect as a dashed black line.

    Parameters
    ----------
    time : array (N,)
    distances : array (N,) or (N, k)
    ax : Axes, optional
    labels : sequence of k str, optional
    bound : float
        Drawn as a horizontal line (0: the wall itself; d_safe for a safe zone).
    bound_label, ylabel, title : str

    Returns
    -------
    list of Line2D
        The k distance lines, then the bound's.
    """
    (ax,) = new_axes(ax, figsize=(6.0, 3.6))
    d = np.asarray(distances, dtype=float).reshape(len(time), -1)
    lines = [ax.plot(time, d[:, j], color=f"C{j % 10}", lw=1.4,
                     label=None if labels is None else labels[j])[0] for j in range(d.shape[1])]
    lines.append(ax.axhline(bound, color="black", ls="--", lw=1.2, label=bound_label))
    ax.relim()                  # the y-limits from these lines, not from an earlier run's (removed) ones
    ax.autoscale_view(scalex=False)
    ax.set(xlabel="time [s]", ylabel=ylabel, xlim=(time[0], time[-1]))
    if title is not None:
        ax.set_title(title)
    grid(ax)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize="small")
    return lines


def plot_point_top_view(point, ax=None, *, label=None, color="tab:purple"):
    """A workspace point (x, y[, z]) [m] as a star; returns the Line2D."""
    (ax,) = new_axes(ax)
    return ax.plot([point[0]], [point[1]], "*", ms=14, color=color, label=label, zorder=6)[0]


def plot_line_top_view(point, direction, ax=None, *, length=20.0, label=None, color="tab:purple"):
    """The line through ``point`` along ``direction`` (x, y[, z]), drawn ±``length``/2 [m]; a direction along z
    (seen end on) is drawn as a circled dot. Returns the Line2D."""
    (ax,) = new_axes(ax)
    p, v = np.asarray(point, dtype=float)[:2], np.asarray(direction, dtype=float)[:2]
    if np.linalg.norm(v) < 1e-12:
        return ax.plot([p[0]], [p[1]], "o", ms=10, mfc="none", mew=2, color=color, label=label, zorder=6)[0]
    v = v / np.linalg.norm(v)
    ends = np.array([p - 0.5 * length * v, p + 0.5 * length * v])
    return ax.plot(ends[:, 0], ends[:, 1], "-.", lw=1.6, color=color, label=label, zorder=1)[0]


def plot_plane_top_view(normal, offset, ax=None, *, limits=7.0, label=None, color="tab:brown", arrow_length=1.0):
    r"""The plane :math:`\langle p, n\rangle = d` (a normal in the xy-plane) as its trace across the view, and its
    normal as an arrow from the trace's point nearest the origin, d n (it points to the side of positive distances).

    Parameters
    ----------
    normal : (x, y[, z])
        The unit normal n (its z part must be 0: the plane stands upright).
    offset : float
        d [m].
    ax : Axes, optional
    limits : float
        The half-width of the view the trace spans [m].
    label : str, optional
        The trace's legend label.
    color : matplotlib colour
        Of the trace and the arrow.
    arrow_length : float
        The normal arrow's length [m].

    Returns
    -------
    (Line2D, FancyArrow)
    """
    (ax,) = new_axes(ax)
    n = np.asarray(normal, dtype=float)[:2]
    foot = offset * n
    along = np.array([-n[1], n[0]])
    ends = np.array([foot - limits * along, foot + limits * along]) + 0.0
    line = ax.plot(ends[:, 0], ends[:, 1], "-", lw=3, color=color, label=label, zorder=1)[0]
    arrow = ax.arrow(foot[0], foot[1], arrow_length * n[0], arrow_length * n[1], width=0.04,
                     length_includes_head=True, color=color, zorder=2)
    return line, arrow


def plot_circle_top_view(center, radius, ax=None, *, label=None, color="tab:purple"):
    """A sphere of ``radius`` [m] around ``center`` seen from above, as a shaded circle; returns the Circle."""
    import matplotlib.patches

    (ax,) = new_axes(ax)
    circle = matplotlib.patches.Circle((center[0], center[1]), radius, color=color, alpha=0.25, label=label, zorder=1)
    ax.add_patch(circle)
    return circle
