#!/usr/bin/env python3
# Usage: python tools/homework_figure.py   (rewrites the figure attached to notebooks/02_homework.ipynb)
"""Draw the homework's 2-DoF planar robot — θ1 from the x-axis, θ2 from link 1 — and attach it,
as a PNG, to the markdown cell of the exercise notebook that shows it (``attachment:two_dof_robot.png``).

The figure is drawn here, not in a code cell of the exercise: the code to draw it would give
away the forward kinematics the student is asked for.
"""
import base64
import io
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import nbformat  # noqa: E402
from matplotlib.patches import Arc  # noqa: E402

NOTEBOOK = Path(__file__).resolve().parents[1] / "notebooks" / "02_homework.ipynb"
NAME = "two_dof_robot.png"
THETA1, THETA2, L1, L2 = math.radians(30), math.radians(55), 1.0, 0.8


def draw():
    fig, ax = plt.subplots(figsize=(5.0, 3.6), dpi=100)
    elbow = (L1 * math.cos(THETA1), L1 * math.sin(THETA1))
    phi = THETA1 + THETA2
    tip = (elbow[0] + L2 * math.cos(phi), elbow[1] + L2 * math.sin(phi))
    ax.annotate("", xy=(1.7, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="-|>", color="0.4"))
    ax.annotate("", xy=(0, 1.55), xytext=(0, 0), arrowprops=dict(arrowstyle="-|>", color="0.4"))
    ax.text(1.72, -0.02, r"$x_W$", va="center")
    ax.text(0.02, 1.58, r"$y_W$", ha="left")
    ax.text(-0.12, -0.12, r"$\mathcal{F}_W$", ha="right", va="top")
    ahead = (elbow[0] + 0.55 * math.cos(THETA1), elbow[1] + 0.55 * math.sin(THETA1))
    ax.plot([elbow[0], ahead[0]], [elbow[1], ahead[1]], ls="--", color="0.55", lw=1)
    ax.plot([0, elbow[0], tip[0]], [0, elbow[1], tip[1]], color="tab:red", lw=4, solid_capstyle="round")
    ax.plot(0, 0, "o", color="black", ms=9)
    ax.plot(*elbow, "o", color="white", mec="black", ms=9)
    ax.plot(*tip, "x", color="black", ms=11, mew=2.5)
    ax.add_patch(Arc((0, 0), 0.7, 0.7, theta1=0, theta2=math.degrees(THETA1), color="tab:blue", lw=1.5))
    ax.text(0.42 * math.cos(THETA1 / 2), 0.42 * math.sin(THETA1 / 2), r"$\theta_1$", color="tab:blue", va="center")
    ax.add_patch(Arc(elbow, 0.6, 0.6, theta1=math.degrees(THETA1), theta2=math.degrees(phi), color="tab:blue", lw=1.5))
    mid = THETA1 + THETA2 / 2
    ax.text(elbow[0] + 0.36 * math.cos(mid), elbow[1] + 0.36 * math.sin(mid), r"$\theta_2$", color="tab:blue",
            ha="center", va="center")
    ax.text(0.5 * elbow[0] + 0.07, 0.5 * elbow[1] - 0.1, r"$l_1$", fontsize=12)
    ax.text(0.5 * (elbow[0] + tip[0]) - 0.14, 0.5 * (elbow[1] + tip[1]), r"$l_2$", fontsize=12)
    ax.text(0.02, -0.17, "joint 1", ha="left", fontsize=9)
    ax.text(elbow[0] + 0.06, elbow[1] - 0.1, "joint 2 (elbow)", fontsize=9)
    ax.text(tip[0] + 0.07, tip[1] + 0.05, "end effector", fontsize=9)
    ax.set_xlim(-0.35, 1.95)
    ax.set_ylim(-0.3, 1.75)
    ax.set_aspect("equal")
    ax.axis("off")
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", metadata={"Software": None})
    plt.close(fig)
    return buffer.getvalue()


def main():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    cell = next(c for c in nb.cells if c.cell_type == "markdown" and f"attachment:{NAME}" in c.source)
    cell["attachments"] = {NAME: {"image/png": base64.b64encode(draw()).decode("ascii")}}
    nbformat.write(nb, NOTEBOOK)


if __name__ == "__main__":
    main()
