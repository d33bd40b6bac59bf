r"""Lesson 8's panels (notebook 06a), built on :class:`~dqlesson.widgets.panel.Panel`, each run on
**Run controller** with a progress bar (a run is 401 QP steps: a few seconds):

* :func:`joint_limit_panel` — the joint limits' half-width, η_JL, the target and a constraints on/off
  switch: the seven joint histories with their limits, and the arm at the frame chosen (an animation);
* :func:`walls_panel` — the two walls' heights, η_d, the target and the switch: every link end's
  distance to each wall over time with the zero line, and the arm between the walls;
* :func:`entry_sphere_panel` — d_safe, the incision point, η_d, the target and the switch: the shaft's
  distance to the incision point over time against d_safe, and the arm with its shaft.

With constraints on, the frame slider's label names the rows active at the frame shown: the joints,
link ends or shaft whose speed toward a limit, wall or the sphere's edge the QP holds back there.

Each runs :func:`dqlesson.robotics.qp_control_run` with the rows of :func:`~dqlesson.robotics.joint_limit_constraint`
or :mod:`dqlesson.constraints`, reads its numbers from :mod:`dqlesson.lessons.part4` and draws with
:mod:`dqlesson.drawing.qp`. A start outside the constraints or a step whose rows cannot all hold is shown in
the panel's message, with what to change.

>>> panel = joint_limit_panel()
>>> panel.state["final"], panel.state["max_abs_q"]
((0.7455, 5.6701), 0.3856)
>>> panel.close()
"""
from __future__ import annotations

import math

import numpy as np

from .. import constraints as vfi
from .. import drawing
from ..lessons import part4 as task
from ..dq import DQ, translation
from ..drawing import qp as qp_drawing
from ..drawing import serial
from ..homework.part4 import lesson_robot, wall_planes
from ..optimization import InfeasibleProblemError
from ..robotics import joint_limit_constraint, qp_control_run, vec4
from .panel import Panel, Readout, label_width, note, slider
from .part3 import Choice

__all__ = ["joint_limit_panel", "walls_panel", "entry_sphere_panel", "constraints_switch"]

#: The arm figures show ±LIMITS m (the 7 m reach and a margin; the shaft's 2 m more for the entry sphere).
LIMITS, SHAFT_LIMITS = 7.6, 9.6
#: Frames of an animation (every 4th of the 401 samples, the first and last included).
FRAMES = 101
#: The share of the progress bar the QP steps take (the rest: distances and drawing).
STEPS_SHARE = 0.8
#: How often [steps] a run reports its progress.
REPORT_EVERY = 20
COMMON = dict(gain=task.ETA, damping=task.DAMPING, tau=task.TAU, horizon=task.HORIZON)


def constraints_switch(on=True):
    """The constraints on/off switch (1 = on, 0 = off: the plain QP, Part 3's damped pseudo-inverse)."""
    return Choice(options=[("on", 1.0), ("off", 0.0)], value=1.0 if on else 0.0, description="constraints",
                  style={"description_width": label_width(), "button_width": "auto"})


def _r(x, digits=4):
    """``x`` rounded for a message, −0 written as 0 (the same text on every CPU)."""
    return round(float(x), digits) + 0.0


def _xy(point):
    return f"({_r(point[0]):.4f}, {_r(point[1]):.4f})"


def _point(x, y):
    return DQ([0.0, float(x), float(y), 0.0])


def _reporter(progress, share=STEPS_SHARE):
    """qp_control_run's progress(done, total) on the panel's bar (every REPORT_EVERY steps)."""
    def report(done, total):
        if done % REPORT_EVERY == 0 or done == total:
            progress(share * done / total, f"QP step {done} of {total}")
    return report


def _run(robot, q0, target, rows, progress, what_to_change):
    """qp_control_run with the panel's settings; a start outside the rows or an infeasible step raises a
    ValueError whose message says what to change."""
    try:
        return qp_control_run(robot, q0, vec4(_point(*target)), constraints=rows, progress=_reporter(progress),
                              **COMMON)
    except InfeasibleProblemError as error:
        raise InfeasibleProblemError(f"{error}. The constraints cannot all hold at this step: {what_to_change}",
                                     error.rows, error.equality_rows) from None
    except ValueError as error:
        text = str(error)
        if "outside" not in text:
            raise
        raise ValueError(f"{text}. What to change: {what_to_change}") from None


def _active_notes(run, describe):
    """Per sample of ``run``, ``describe(rows)`` of the constraint rows active there (0-based, maybe none):
    what the frame slider's label adds at the frame shown."""
    return [describe([int(r) for r in run.active(k)]) for k in range(len(run.time))]


def _limits_text(rows):
    """The joints whose limit row is active (their speed held back toward it), for the frame label."""
    upper = [f"q{r - task.DOF + 1}" for r in rows if r >= task.DOF]
    lower = [f"q{r + 1}" for r in rows if r < task.DOF]
    said = ([f"by the upper limit {', '.join(upper)}"] if upper else []) + ([f"by the lower {', '.join(lower)}"]
                                                                           if lower else [])
    return "held back " + "; ".join(said) if said else "no limit row active"


def _target_sliders(default=None):
    x, y = (task.JOINT_LIMITS_TARGET[:2] if default is None else default)
    return {"target_x": slider(task.TARGET_X_SLIDER, "target x [m]", x, continuous=False),
            "target_y": slider(task.TARGET_Y_SLIDER, "target y [m]", y, continuous=False)}


def _tip(robot, q):
    return translation(robot.fkm(q)).vec3()


def _tip_lines(robot, run, target):
    tip = _tip(robot, run.q_final)
    miss = float(np.linalg.norm(tip[:2] - np.asarray(target[:2])))
    return tip, f"at T = {run.time[-1]:g} s the tip is at (x, y) = {_xy(tip)} m, ‖t − t<sub>d</sub>‖ = {miss:.3g} m"


# ---------------------------------------------------------------------- joint limits
def joint_limit_panel(half_width=None, eta_jl=None, target=None, constraints=True, *, start=None):
    """The joint-limit run (q(0) = 0, t_d = 7ĵ, η = 10, d = 1, τ = 0.01 s, T = 4 s) with the limits'
    half-width (π/16 … π/2, default π/8), η_JL (default 1) and the target, constraints on or off, on
    **Run controller**: the joint histories with their limits (a cursor at the frame shown) and the arm
    at the frame chosen.

    ``start`` (every joint's q(0) [rad], default 0) is not a slider. ``panel.trajectory`` is the run's
    :class:`~dqlesson.drawing.serial.ArmRun` (its ``.run`` the QPRun); ``panel.state``: ``final`` (x, y),
    ``max_abs_q``, ``upper_active`` (the joints at their upper limit at the last step, 1-based).
    """
    robot = lesson_robot("joint_limits")
    q0 = np.full(task.DOF, task.JOINT_LIMITS_START if start is None else float(start))
    arm = serial.SerialArm(robot, reach=task.DOF)
    sliders = {"half_width": slider(task.HALF_WIDTH_SLIDER, "limit ± [rad]", half_width, continuous=False),
               "eta_jl": slider(task.CONSTRAINT_ETA_SLIDER, "η_JL [1/s]", eta_jl, continuous=False),
               **_target_sliders(target), "constraints": constraints_switch(constraints)}
    animation = drawing.TrajectoryAnimation(arm, theta=q0, limits=LIMITS, figsize=(4.2, 4.2), max_frames=FRAMES,
                                            title="the arm at the frame shown")
    history_view = drawing.FigureView(figsize=(6.6, 4.6), nrows=3, ncols=3)
    for ax in history_view.axes[task.DOF:]:
        ax.set_axis_off()
    animation.add_time_cursor(history_view, *history_view.axes[:task.DOF])

    def compute(values, progress):
        half, on = values["half_width"], bool(values["constraints"])
        target_xy = (values["target_x"], values["target_y"])
        upper = np.full(task.DOF, half)
        rows = (lambda q: joint_limit_constraint(q, -upper, upper, values["eta_jl"])) if on else None
        run = _run(robot, q0, target_xy, rows, progress,
                   "start inside the limits (widen them), or lower η_JL")
        tip, line = _tip_lines(robot, run, target_xy)
        max_q = float(np.abs(run.q).max())
        lines = [line, f"max|q| = {_r(max_q):.4f} rad over the run, the limits ±{_r(half):.4f} rad"]
        active = []
        if on:
            active = [int(r) - task.DOF + 1 for r in run.active(-1) if r >= task.DOF]
            lower = [int(r) + 1 for r in run.active(-1) if r < task.DOF]
            lines.append("at the last step joints " + (", ".join(map(str, active)) or "none")
                         + " are held at their upper limit" + (f", joints {', '.join(map(str, lower))} at their "
                                                               "lower limit" if lower else ""))
        else:
            outside = [j + 1 for j in range(task.DOF) if np.abs(run.q[:, j]).max() > half]
            lines.append(note("Constraints off", "the plain QP (Part 3's damped pseudo-inverse): joints "
                              f"{', '.join(map(str, outside)) or 'none'} leave ±{_r(half):.4f} rad"))
        notes = _active_notes(run, _limits_text) if on else None
        return Readout(lines, trajectory=serial.arm_run(arm, run, (*target_xy, 0.0)), frame_notes=notes,
                       state={"final": (_r(tip[0]), _r(tip[1])), "max_abs_q": _r(max_q), "upper_active": active,
                              "limit": half, "constraints": on})

    def draw(readout):
        run, half = readout.trajectory.run, readout.state["limit"]
        top = max(1.0, math.ceil(2.2 * max(float(np.abs(run.q).max()), half)) / 2)
        with history_view.update() as axes:
            qp_drawing.plot_joint_histories(run.time, run.q, np.full(task.DOF, -half), np.full(task.DOF, half),
                                            axes[:task.DOF], ylim=(-top, top))

    return Panel("joint-limits", "Joint limits: the QP run of the 7-DoF arm", sliders,
                 [animation.view, history_view], compute=compute, draw=draw, animation=animation)


# ---------------------------------------------------------------------- the walls
def _walls(top, bottom):
    """The planes y = top (normal −ĵ) and y = bottom (normal ĵ), normals toward the arm, as
    :data:`dqlesson.lessons.part4.WALLS` gives them: ``((normal xyz, offset d), …)``."""
    return (((0.0, -1.0, 0.0), -float(top)), ((0.0, 1.0, 0.0), float(bottom)))


def walls_panel(top=None, bottom=None, eta_d=None, target=None, constraints=True, *, start=None):
    """The walls run (q(0) = 0.01, t_d = 7ĵ) with the walls' heights (default y = 2 and y = −2), η_d
    (default 1) and the target, constraints on or off, on **Run controller**: every link end's distance to
    each wall over time with the zero line (a cursor at the frame shown) and the arm between the walls.

    ``panel.state``: ``final`` (x, y) of the effector, ``min_distance`` (the smallest link-end distance
    over the run) and ``active`` (the rows active at the last step); ``panel.result`` the distances (N, 7, 2).
    """
    robot = lesson_robot("walls")
    q0 = np.full(task.DOF, task.WALLS_START if start is None else float(start))
    arm = serial.SerialArm(robot, reach=task.DOF)
    sliders = {"top": slider(task.TOP_WALL_SLIDER, "top wall y [m]", top, continuous=False),
               "bottom": slider(task.BOTTOM_WALL_SLIDER, "bottom wall y [m]", bottom, continuous=False),
               "eta_d": slider(task.CONSTRAINT_ETA_SLIDER, "η_d [1/s]", eta_d, continuous=False),
               **_target_sliders(target), "constraints": constraints_switch(constraints)}
    animation = drawing.TrajectoryAnimation(arm, theta=q0, limits=LIMITS, figsize=(4.2, 4.2), max_frames=FRAMES,
                                            title="the arm between the walls")
    distance_view = drawing.FigureView(figsize=(6.6, 4.6), nrows=2, sharex=True)
    animation.add_time_cursor(distance_view, *distance_view.axes)
    labels = [f"link {i + 1} end" for i in range(task.DOF - 1)] + ["effector"]

    def compute(values, progress):
        on, heights = bool(values["constraints"]), (values["top"], values["bottom"])
        planes = wall_planes(_walls(*heights))
        target_xy = (values["target_x"], values["target_y"])
        rows = (lambda q: vfi.joint_plane_constraint(robot, q, planes, values["eta_d"])) if on else None
        if on and heights[0] <= heights[1]:
            raise ValueError(f"the top wall (y = {heights[0]:g}) must lie above the bottom wall "
                             f"(y = {heights[1]:g}): move them apart")
        run = _run(robot, q0, target_xy, rows, progress,
                   "keep the arm between the walls at q(0) (top wall above y = 0.3, bottom wall below 0), "
                   "or lower η_d")
        progress(STEPS_SHARE, "distances to the walls…")
        distances = vfi.joint_plane_distances(robot, run.q, planes)
        tip, line = _tip_lines(robot, run, target_xy)
        k, i, wall = np.unravel_index(int(np.argmin(distances)), distances.shape)
        smallest = float(distances[k, i, wall])
        lines = [line, f"smallest distance of a link end to a wall: {_r(smallest):.4f} m ({labels[i]}, "
                       f"{task.WALL_NAMES[wall]} wall, t = {run.time[k]:.2f} s)"]
        active = [int(r) for r in run.active(-1)] if on else []
        if on:
            lines.append("active at the last step: " + (", ".join(f"{labels[r // 2]} – {task.WALL_NAMES[r % 2]} wall"
                                                                 for r in active) or "none"))
        else:
            lines.append(note("Constraints off", "the plain QP: " + (
                f"the arm crosses the walls (distance down to {_r(smallest):.4f} m)" if smallest < 0
                else "the arm stays between the walls anyway")))
        notes = _active_notes(run, lambda rows: "held back by a wall: " + ", ".join(
            f"{labels[r // 2]} ({task.WALL_NAMES[r % 2]})" for r in rows) if rows else "no wall row active") \
            if on else None
        return Readout(lines, trajectory=serial.arm_run(arm, run, (*target_xy, 0.0)), result=distances,
                       frame_notes=notes,
                       state={"final": (_r(tip[0]), _r(tip[1])), "min_distance": _r(smallest), "active": active,
                              "heights": heights, "constraints": on})

    def draw(readout):
        top, bottom = readout.state["heights"]
        with animation.view.update() as (ax,):
            for (normal, offset), name in zip(_walls(top, bottom), task.WALL_NAMES):
                qp_drawing.plot_plane_top_view(normal, offset, ax, limits=LIMITS, label=f"{name} wall")
        run, distances = readout.trajectory.run, readout.result
        with distance_view.update() as axes:
            for j, (ax, name, height) in enumerate(zip(axes, task.WALL_NAMES, (top, bottom))):
                qp_drawing.plot_distances(run.time, distances[:, :, j], ax, labels=labels if j == 0 else None,
                                          bound_label="the wall", title=f"to the {name} wall (y = {height:.2f} m)")
                if j:
                    ax.get_legend().remove()
                    ax.set_xlabel("time [s]")
                else:
                    ax.set_xlabel("")

    return Panel("walls", "Two walls: every link end kept between them", sliders,
                 [animation.view, distance_view], compute=compute, draw=draw, animation=animation)


# ---------------------------------------------------------------------- the entry sphere
def entry_sphere_panel(d_safe=None, incision=None, eta_d=None, target=None, constraints=True):
    """The entry-sphere run (the 2 m shaft, q(0) = π/8, t_d = −î + 4ĵ) with d_safe (default 0.25 m), the
    incision point (default 5ĵ), η_d and the target, constraints on or off, on **Run controller**: the
    shaft line's distance to the incision point over time against d_safe, and the arm with its shaft.

    ``panel.state``: ``final`` (x, y) of the tip, ``first_distance``, ``max_distance``; ``panel.result`` the
    distances (N,).
    """
    robot = lesson_robot("entry_sphere")
    q0 = np.full(task.DOF, task.SPHERE_START)
    arm = serial.SerialArm(robot, reach=task.DOF + task.SHAFT_LENGTH, effector=True)    # the shaft drawn
    px, py = task.INCISION[:2] if incision is None else incision
    sliders = {"d_safe": slider(task.D_SAFE_SLIDER, "d_safe [m]", d_safe, continuous=False),
               "incision_x": slider(task.INCISION_X_SLIDER, "incision x [m]", px, continuous=False),
               "incision_y": slider(task.INCISION_Y_SLIDER, "incision y [m]", py, continuous=False),
               "eta_d": slider(task.CONSTRAINT_ETA_SLIDER, "η_d [1/s]", eta_d, continuous=False),
               **_target_sliders(task.SPHERE_TARGET[:2] if target is None else target),
               "constraints": constraints_switch(constraints)}
    animation = drawing.TrajectoryAnimation(arm, theta=q0, limits=SHAFT_LIMITS, figsize=(4.2, 4.2),
                                            max_frames=FRAMES, title="the arm and its shaft")
    distance_view = drawing.FigureView(figsize=(6.0, 3.6))
    animation.add_time_cursor(distance_view, distance_view.ax)

    def compute(values, progress):
        on, radius = bool(values["constraints"]), values["d_safe"]
        p = _point(values["incision_x"], values["incision_y"])
        target_xy = (values["target_x"], values["target_y"])
        rows = (lambda q: vfi.entry_sphere_constraint(robot, q, p, radius, values["eta_d"])) if on else None
        run = _run(robot, q0, target_xy, rows, progress,
                   "the shaft's line must pass within d_safe of the incision point at q(0): move the point "
                   "closer to the shaft or enlarge d_safe, or move the target")
        progress(STEPS_SHARE, "the shaft's distances…")
        distances = vfi.line_to_point_distance(robot, run.q, p)
        tip, line = _tip_lines(robot, run, target_xy)
        largest = float(distances.max())
        lines = [line, f"the shaft's distance to the incision point: {_r(distances[0]):.4f} m at t = 0, at most "
                       f"{_r(largest):.4f} m over the run (d_safe = {radius:.2f} m)"]
        if not on:
            lines.append(note("Constraints off", "the plain QP: " + (
                f"the shaft leaves the sphere (up to {_r(largest):.4f} m from the point)" if largest > radius
                else "the shaft stays inside the sphere anyway")))
        notes = _active_notes(run, lambda rows: "the sphere's row active: the shaft held back" if rows else
                                   "the sphere's row inactive") \
            if on else None
        return Readout(lines, trajectory=serial.arm_run(arm, run, (*target_xy, 0.0)), result=distances,
                       frame_notes=notes,
                       state={"final": (_r(tip[0]), _r(tip[1])), "first_distance": _r(distances[0]),
                              "max_distance": _r(largest), "incision": (values["incision_x"], values["incision_y"]),
                              "d_safe": radius, "constraints": on})

    def draw(readout):
        (px, py), radius = readout.state["incision"], readout.state["d_safe"]
        with animation.view.update() as (ax,):
            qp_drawing.plot_circle_top_view((px, py), radius, ax, label="entry sphere")
            qp_drawing.plot_point_top_view((px, py), ax, label="incision point")
        run = readout.trajectory.run
        with distance_view.update() as (ax,):
            qp_drawing.plot_distances(run.time, readout.result, ax, labels=["shaft line"], bound=radius,
                                      bound_label="d_safe", title="the shaft's distance to the incision point")

    return Panel("entry-sphere", "The entry sphere: the shaft kept within d_safe of the incision point", sliders,
                 [animation.view, distance_view], compute=compute, draw=draw, animation=animation)
