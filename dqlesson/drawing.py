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
