r"""The robot in the xy-plane: links, joints, velocity arrows, the problem definition, IK solutions.

Positions come from ``robot.joint_positions``; nothing here computes kinematics. Every
``plot_*`` takes ``ax=None`` (a new pyplot figure then) and returns what it drew.

>>> from matplotlib.figure import Figure
>>> from dqlesson.planar import OneDofPlanarRobot
>>> ax = Figure().add_subplot()
>>> ax = plot_robot(OneDofPlanarRobot(1.0), 0.0, ax)
>>> ax.lines[0].get_xydata().tolist()      # the link, from the base to the end effector
[[0.0, 0.0], [1.0, 0.0]]
"""
from __future__ import annotations

import math

import numpy as np

from ..lessons.part1 import PLOT_LIMITS
from .views import grid, new_axes

__all__ = ["REQUESTED_COLOR", "REALISED_COLOR", "DISCARDED_COLOR", "TARGET_COLOR", "RUN_COLORS", "run_color",
           "plot_robot", "RobotArtist", "plot_velocity_arrow", "move_arrow", "plot_problem_definition", "plot_ikm", "IKM_FORMULA"]

#: Colours used throughout the course: a requested velocity, what the robot realises, what
#: the pseudo-inverse discards, a target.
REQUESTED_COLOR, REALISED_COLOR, DISCARDED_COLOR, TARGET_COLOR = "tab:gray", "tab:green", "tab:orange", "tab:blue"
#: The colours of the runs of one figure, in order (run 0, run 1, ...): every figure and panel
#: gives run b the colour ``RUN_COLORS[b]``, whatever it drew before (no colour cycle), so the
#: same settings give the same picture and a legend's colours are its lines' colours.
RUN_COLORS = ("tab:red", "tab:blue", "tab:green", "tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan")


def run_color(b):
    """The colour of run ``b`` of a figure: ``RUN_COLORS[b]`` (cycling past the last).

    >>> run_color(0), run_color(1), run_color(len(RUN_COLORS))
    ('tab:red', 'tab:blue', 'tab:red')
    """
    return RUN_COLORS[int(b) % len(RUN_COLORS)]

#: The 1-DoF robot's inverse kinematics by x and by y, as the figures and panels write it.
IKM_FORMULA = {"tx": "arccos(tx / l1)", "ty": "arcsin(ty / l1)"}


def _plane(ax, limits):
    ax.set_xlim(-limits, limits)
    ax.set_ylim(-limits, limits)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    grid(ax)


def plot_robot(robot, theta, ax=None, *, limits=PLOT_LIMITS, color="tab:red", title=None, label=None, alpha=None):
    """Draw a planar robot in the xy-plane: links as lines, joints 'o', base 'o', end effector 'x'.

    Parameters
    ----------
    robot : a robot with ``joint_positions(theta)`` (shape (n + 1, 3) [m], base first)
    theta : its joint values, shape (n,) [rad] (a float for one joint)
    ax : the axes to draw in (None: a new pyplot figure)
    limits : both axes span [-limits, limits] [m] (default the lesson's, :data:`dqlesson.lessons.part1.PLOT_LIMITS`)
    color, label, alpha : of the links (``label`` names them in a legend)
    title : the axes' title (default: the robot's class "in the xy-plane")

    Returns
    -------
    The axes. :class:`RobotArtist` keeps the lines of one drawing, to move them.
    """
    return RobotArtist(robot, theta, ax, limits=limits, color=color, title=title, label=label, alpha=alpha).ax


class RobotArtist:
    """One drawing of a robot (:func:`plot_robot`) that owns its lines and moves them to new joint values.

    ``links`` (the chain), ``joints`` (the joints between links, None for one link), ``base`` and
    ``end_effector`` are its :class:`~matplotlib.lines.Line2D`; ``artists`` all of them, for
    :meth:`~dqlesson.drawing.views.FigureView.animate`; ``positions`` the joint positions drawn, shape (n + 1, 3) [m].
    ``set_theta(theta)`` moves them in place, about twice as fast as drawing the robot again.
    """

    def __init__(self, robot, theta, ax=None, *, limits=PLOT_LIMITS, color="tab:red", title=None, label=None, alpha=None):
        (ax,) = new_axes(ax)
        self.robot, self.ax = robot, ax
        p = self.positions = robot.joint_positions(theta)
        self.links, = ax.plot(p[:, 0], p[:, 1], "-", color=color, lw=3, solid_capstyle="round", label=label,
                              alpha=alpha)
        self.joints = ax.plot(p[1:-1, 0], p[1:-1, 1], "o", color=color, ms=5, mfc="white", alpha=alpha)[0] \
            if len(p) > 2 else None
        self.base, = ax.plot([0], [0], "o", color="black", ms=8, alpha=alpha)
        self.end_effector, = ax.plot([p[-1, 0]], [p[-1, 1]], "x", color="black", ms=9, mew=2, alpha=alpha)
        self.artists = tuple(a for a in (self.links, self.joints, self.base, self.end_effector) if a is not None)
        _plane(ax, limits)
        ax.set_title(title if title is not None else f"{type(robot).__name__} in the xy-plane")

    def set_theta(self, theta):
        """Move the drawing to ``theta``; returns the joint positions, shape (n + 1, 3)."""
        p = self.positions = self.robot.joint_positions(theta)
        self.links.set_data(p[:, 0], p[:, 1])
        if self.joints is not None:
            self.joints.set_data(p[1:-1, 0], p[1:-1, 1])
        self.end_effector.set_data([p[-1, 0]], [p[-1, 1]])
        return p


#: Velocity arrows: line width [pt] and head size; drawn above the robot with a white
#: outline, so that an arrow along a link stays visible on it.
ARROW_WIDTH, ARROW_HEAD = 3.0, 22


def _arrow(ax, start, vector, color, label=None, style="-|>", ls="-", lw=ARROW_WIDTH, outline=True, zorder=4):
    """An arrow from ``start`` (x, y) along ``vector`` (x, y) as an Annotation (``.xy`` is the tip)."""
    from matplotlib import patheffects

    tip = (start[0] + vector[0], start[1] + vector[1])
    effects = [patheffects.withStroke(linewidth=lw + 2.5, foreground="white")] if outline else None
    # drawn even with its tip beyond the axes (annotation_clip), and cut at their edge
    arrow = ax.annotate("", xy=tip, xytext=(start[0], start[1]), zorder=zorder, annotation_clip=False,
                        arrowprops=dict(arrowstyle=style, color=color, lw=lw, ls=ls, shrinkA=0, shrinkB=0,
                                        mutation_scale=ARROW_HEAD if outline else 10, path_effects=effects))
    arrow.arrow_patch.set_clip_path(ax.patch)
    arrow.head_size = ARROW_HEAD if outline else 10
    _fit_head(arrow)
    if label is not None:  # a proxy so that the arrow can appear in a legend
        ax.plot([], [], color=color, lw=lw, ls=ls, label=label)
    return arrow


def _fit_head(arrow):
    """Make the arrow's head at most a third of its length on the page (a short arrow is then
    still an arrow, not only a head), and at most its usual size."""
    ax = arrow.axes
    if ax is None:
        return
    start, tip = ax.transData.transform([arrow.xyann, arrow.xy])
    points = float(np.hypot(*(tip - start))) * 72.0 / ax.figure.dpi
    usual = getattr(arrow, "head_size", None)
    if usual is not None:
        # kept in arrowprops too: each draw sets the patch's scale from there (Annotation.update_positions)
        arrow.arrowprops["mutation_scale"] = max(min(usual, points / 1.5), 1.0)
        arrow.arrow_patch.set_mutation_scale(arrow.arrowprops["mutation_scale"])


def move_arrow(arrow, start, vector):
    """Move an arrow of :func:`plot_velocity_arrow` to start at ``start`` and point along
    ``vector`` (their x, y parts are used) [m]; the head shrinks for a short arrow. Returns the arrow."""
    arrow.xyann = (float(start[0]), float(start[1]))
    arrow.xy = (float(start[0] + vector[0]), float(start[1] + vector[1]))
    _fit_head(arrow)
    return arrow


def plot_velocity_arrow(robot, theta, velocity, ax=None, *, scale=1.0, color=REALISED_COLOR, label=None, ls="-",
                        lw=ARROW_WIDTH, zorder=4):
    r"""Draw the xy part of a task velocity [m/s] as an arrow from the end effector.

    The arrow is ``scale`` metres long per m/s (so, by default, the displacement in one
    second); ``lw`` its width [pt] (a wider arrow drawn below, ``zorder``, stays visible
    around a narrower one on top). Returns the :class:`matplotlib.text.Annotation`;
    ``.xytext`` is the end effector and ``.xy`` the tip.
    """
    (ax,) = new_axes(ax)
    v = np.asarray(velocity, dtype=float).ravel()
    if v.size != 3:
        raise ValueError(f"velocity must have 3 components (x, y, z) in m/s, got {v.size}: {velocity!r}")
    p = robot.joint_positions(theta)[-1]
    return _arrow(ax, p[:2], scale * v[:2], color, label=label, ls=ls, lw=lw, zorder=zorder)


def plot_problem_definition(robot, theta, ax=None, *, limits=None):
    r"""The problem-definition figure: the robot, the world frame :math:`\mathcal{F}_W`, each
    joint angle :math:`\theta_i` (as an arc, measured from the previous link), each link
    length :math:`l_i` and the end effector. Returns the axes."""
    (ax,) = new_axes(ax, figsize=(5, 5))
    reach = float(robot.reach)
    limits = 1.25 * reach if limits is None else limits
    p = robot.joint_positions(theta)
    angles = np.atleast_1d(np.asarray(theta, dtype=float))
    plot_robot(robot, theta, ax, limits=limits, title=f"The {robot.dof}-DoF planar robot")
    # the world frame
    axis = 0.45 * reach
    for vector, name in (((axis, 0), "x_W"), ((0, axis), "y_W")):
        _arrow(ax, (0, 0), vector, "black", style="->", lw=2.2, outline=False)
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


def plot_ikm(robot, coordinate, value, theta, other, ax=None, *, limits=PLOT_LIMITS):
    """One inverse-kinematics solution: the robot at ``theta`` [rad] (solid, its links labelled
    "solution"), at the ``other`` solution (faint, "other solution"), the chosen coordinate
    (``"tx"`` or ``"ty"`` = ``value`` [m]) as a dotted line; ``theta=None`` means out of reach
    (a note instead of a robot). Returns the axes."""
    (ax,) = new_axes(ax)
    (ax.axvline if coordinate == "tx" else ax.axhline)(value, color=TARGET_COLOR, ls=":", lw=1.5,
                                                       label=f"{coordinate} = {value:g} m")
    if theta is None:
        ax.plot([0], [0], "o", color="black", ms=8)
        _plane(ax, limits)
        ax.text(0, -0.4 * limits, f"|{coordinate}| > l1: out of reach,\nno joint value gives it",
                ha="center", color="#b00020")
        ax.set_title(f"by {coordinate}: no solution")
        return ax
    plot_robot(robot, other, ax, limits=limits, alpha=0.25, label="other solution")
    plot_robot(robot, theta, ax, limits=limits, title=f"by {coordinate}: θ1 = {IKM_FORMULA[coordinate]}",
               label="solution")
    return ax
