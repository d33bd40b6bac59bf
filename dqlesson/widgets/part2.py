r"""The panels of Part 2 (notebook 04a): FKM and Jacobians of a DH robot (live), and the
pseudo-inverse controller for the translation, rotation and pose objectives (**Run controller**).

Both are :class:`~dqlesson.widgets.panel.Panel` s; the numbers come from
:mod:`dqlesson.robotics` and the defaults from :mod:`dqlesson.lessons.part2`.

>>> panel = dh_fkm_panel()
>>> panel.state["t"].round(4).tolist(), panel.state["ranks"]
([2.7374, -0.2045, 0.0], {'pose': 3, 'rotation': 1, 'translation': 2})
>>> panel.close()
"""
from __future__ import annotations

import html
import math

import numpy as np

from .. import drawing, robotics
from ..drawing import serial
from ..lessons import part2 as task
from ..argcheck import check_vector
from ..dq import DQ, E_, translation, vec4, vec8
from ..kinematics import rotation_z
from .panel import Panel, Readout, note, slider

__all__ = ["dh_fkm_panel", "pose_control_panel"]

#: The robot figures show [−PLOT_LIMITS, PLOT_LIMITS]² [m]: the 3 m reach and the target sliders' ±3 m.
PLOT_LIMITS = 3.2
#: Length of the drawn frame axes (the end effector's and the target's) [m].
FRAME_LENGTH = 0.5
#: Frames of a run's animation at the most.
MAX_FRAMES = 101
#: The control panels' figures [in]: 400 px tall, so that the panel with its eight sliders, its
#: buttons and its message fits JupyterLab's notebook area at 1280×800 (about 680 px).
FIGSIZE = {"arm": (4.5, 4.0), "plots": (5.5, 4.0)}
#: The plots' fixed layout (legends change from run to run): room on the right for the u legend
#: beside the curves, and for the last tick label.
PLOT_MARGINS = dict(left=0.15, right=0.84, top=0.93, bottom=0.11, hspace=0.38)
#: The u plot's line style of joint j (j mod 4): joints that move alike (all of them, for the
#: rotation objective) are drawn on one another, and each stays visible.
JOINT_DASHES = ("-", "--", ":", "-.")
#: Joint speeds above this [rad/s] are called blown up in the message (a real arm's joints turn
#: at a few rad/s; the lesson's run peaks below 3 rad/s).
SPEED_LIMIT = 20.0
#: σ₂/σ₁ of the start's translation Jacobian below this: a start at (or next to) a singular posture.
SINGULAR_RATIO = 0.05
#: A final ‖ỹ‖ above this is called not converged.
CONVERGED = 1e-3


def _frame_points(origin, angle, length=FRAME_LENGTH):
    """x and y of a frame's two axes as one broken line: origin → x axis, gap, origin → y axis."""
    ox, oy = origin[0], origin[1]
    c, s = math.cos(angle), math.sin(angle)
    return ([ox, ox + length * c, np.nan, ox, ox - length * s], [oy, oy + length * s, np.nan, oy, oy + length * c])


class _FrameAnimation(drawing.TrajectoryAnimation):
    """The drawing's animation, with the end effector's frame drawn at each frame."""

    def __init__(self, robot, **kwargs):
        super().__init__(robot, **kwargs)
        self.effector, = self.view.ax.plot([], [], "-", color="tab:purple", lw=2, label="end-effector frame")
        self.view.animate(self.effector)

    def show(self, i):
        k = super().show(i)
        self.effector.set_data(*_frame_points(self.trajectory.t[k], self.trajectory.phi[k]))
        return k


def _matrix(M):
    """A matrix as an HTML table of 4-decimal numbers, aligned on the point (no raw numpy, no "−0.0000")."""
    M = np.asarray(M, float)
    rows = "".join("<tr>" + "".join(f'<td style="text-align:right;padding:0 0.6em">{_shown(v):.4f}</td> ' for v in row)
                   + "</tr>" for row in M)
    return f'<table class="dq-matrix" style="font-family:monospace;border-collapse:collapse">{rows}</table>'


def _rank(M):
    return int(np.linalg.matrix_rank(np.asarray(M, float)))


# ---------------------------------------------------------------------- FKM and Jacobians
def dh_fkm_panel(q=None, *, lengths=task.LENGTHS, sliders=task.FKM_Q_SLIDER):
    r"""FKM from DH, live: a θ slider per joint (the lesson's [−π, π] as [−3.14, 3.14], so that 0 lies
    on the step-0.01 grid; demo q = (−0.1, 0.55, −1.02)) redrawing the arm with its end-effector frame, and the read-outs of x, t, J_x (8×n), J_r and
    J_t (4×n) with their ranks.

    Parameters
    ----------
    q : sequence of n floats, optional
        The sliders' start values [rad] (default the lesson's demo).
    lengths : sequence of n floats
        The link lengths [m] of the planar DH arm.
    sliders : sequence of n :class:`~dqlesson.lessons.part1.Slider`
        The sliders' specifications.

    Returns
    -------
    Panel
        ``panel.state``: ``q`` (n,), ``x`` (the DQ), ``t`` (3,) [m], ``jacobians`` (``pose``,
        ``rotation``, ``translation``) and their ``ranks``.
    """
    robot = robotics.planar_robot_dh(list(lengths))
    n = robot.get_dim_configuration_space()
    if len(sliders) != n:
        raise ValueError(f"sliders: {len(sliders)} specifications for a robot of {n} joints")
    start = [s.value for s in sliders] if q is None else check_vector(q, n, "q", " in rad")
    widgets_ = {f"theta{i}": slider(spec, f"θ{i} [rad]", v) for i, (spec, v) in enumerate(zip(sliders, start), 1)}
    drawable = serial.SerialArm(robot, reach=sum(lengths))
    view = drawing.FigureView()
    artist = drawing.RobotArtist(drawable, np.asarray(start, float), view.ax, limits=PLOT_LIMITS,
                                 title="The arm at q (FKM from DH)")
    effector, = view.ax.plot([], [], "-", color="tab:purple", lw=2)
    view.animate(*artist.artists, effector)

    def compute(values):
        q_ = np.array([values[f"theta{i}"] for i in range(1, n + 1)])
        x = robot.fkm(q_)
        Jx = np.asarray(robot.pose_jacobian(q_), float)
        jacobians = {"pose": Jx, "rotation": np.asarray(robotics.rotation_jacobian(Jx), float),
                     "translation": np.asarray(robotics.translation_jacobian(Jx, x), float)}
        ranks = {name: _rank(J) for name, J in jacobians.items()}
        t = np.asarray(translation(x).vec3(), float)
        tx, ty, phi = (_shown(v) for v in (t[0], t[1], serial.planar_angle(x)))
        lines = [f"x = fkm(q) = {html.escape(_dq_text(x))}",
                 f"t = translation(x) = {tx:.4f}î {'+' if ty >= 0 else '−'} {abs(ty):.4f}ĵ m, "
                 f"rotation angle φ = {phi:.4f} rad",
                 f"J<sub>x</sub> (8×{n}), rank {ranks['pose']}:{_matrix(Jx)}",
                 f"J<sub>r</sub> (4×{n}), rank {ranks['rotation']}:{_matrix(jacobians['rotation'])}",
                 f"J<sub>t</sub> (4×{n}), rank {ranks['translation']}:{_matrix(jacobians['translation'])}"]
        return Readout(lines, state={"q": q_, "x": x, "t": t, "phi": serial.planar_angle(x), "jacobians": jacobians,
                                     "ranks": ranks})

    def draw(readout):
        artist.set_theta(readout.state["q"])
        effector.set_data(*_frame_points(readout.state["t"], readout.state["phi"]))

    return Panel("dh-fkm", "FKM and Jacobians from the DH table", widgets_, [view], compute=compute, draw=draw,
                 live=True, message_beside=True)


def _shown(v):
    """``v`` rounded to 4 decimals, 0 for what rounds to zero (no "−0.0000")."""
    return 0.0 if abs(v) < 5e-5 else round(float(v), 4)


def _dq_text(x):
    """A pose written with 4 decimals (rounded: the same text on every CPU)."""
    return str(DQ([_shown(v) for v in vec8(x)]))


# ---------------------------------------------------------------------- the controllers
def _arm_legend(ax, objective):
    """The arm figure's legend below it: what each mark is (the target point, the target frame
    against the end effector's frame, its path); only what this objective draws."""
    wanted = {"end-effector frame", "end-effector path"}
    wanted |= {"target"} if objective != "rotation" else set()
    wanted |= {"target frame"} if objective != "translation" else set()
    handles = [line for line in ax.get_lines() if line.get_label() in wanted]
    return ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncols=2, frameon=False,
                     fontsize="small")


def _ratio(value):
    """A ratio for the message: 2 digits, or 0 where only rounding keeps it from 0 (the same text on every CPU)."""
    return "0" if value < 1e-9 else f"{value:.2g}"


def _diagnosis(robot, objective, result, td, gamma, max_u, reach):
    """Lines saying what went wrong in a run, and what to change (nothing for a good run):
    an unstable loop, a target out of reach, a singular start, speeds blown up, the long way round."""
    lines, warn = [], note
    if result.gain * result.tau >= 2:
        lines.append(warn("Unstable loop", f"ητ = {result.gain * result.tau:.3g} ≥ 2: each step overshoots by more "
                          "than the error itself. Lower η or τ until ητ < 2."))
    distance = math.hypot(*td)
    if objective != "rotation" and distance > reach:
        lines.append(warn("Out of reach", f"|t<sub>d</sub>| = {distance:.2f} m is beyond the arm's reach of "
                          f"{reach:g} m: the arm stretches out straight toward it — a singular posture, where "
                          "J<sup>+</sup> asks for huge speeds. Move t_x, t_y inside the circle of radius "
                          f"{reach:g} m."))
    q0 = result.q[0]
    if objective != "rotation" and len(q0) >= 2:          # one link: J_t has one column, σ₂ does not exist
        J = np.asarray(robotics.translation_jacobian(robot.pose_jacobian(q0), robot.fkm(q0)), float)
        sigma = np.linalg.svd(J, compute_uv=False)
        if sigma[1] < SINGULAR_RATIO * sigma[0]:
            lines.append(warn("Singular start", f"at q(0) the links are (nearly) aligned: σ₂/σ₁ of J<sub>t</sub> is "
                              f"{_ratio(sigma[1] / sigma[0])}, so the first steps divide by almost zero. Bend an elbow: "
                              "move q2(0) or q3(0) away from 0 and ±3.14."))
    if max_u > SPEED_LIMIT:
        lines.append(warn("Speeds blown up", f"max |u| = {max_u:.3g} rad/s, far beyond the few rad/s a real joint "
                          "turns at. Look for the cause above (reach, a singular start); else lower η."))
    turn = float(np.sum(result.q_final) - np.sum(q0))  # planar arm: the effector's angle is Σq
    if objective != "translation" and abs(turn) > math.pi + 1e-3:
        lines.append(warn("The long way round", f"the end effector turned {turn:+.2f} rad to reach γ = {gamma:.2f} rad, "
                          "more than half a turn: a unit quaternion and its negative are the same rotation, and the "
                          "controller drives the coefficients of r to those of r<sub>d</sub>, not to the nearest of "
                          "±r<sub>d</sub>. With γ near ±π (±3.14) the start is nearer to −r<sub>d</sub>; choose γ "
                          "within ±π of the start's angle, or compare the error with both signs."))
    if not lines and result.error_norm[-1] > CONVERGED:
        lines.append(f"Not there yet: ‖ỹ‖ = {result.error_norm[-1]:.3g} at t = {result.time[-1]:.2f} s. "
                     "Raise η (keeping ητ < 2) for a faster approach.")
    return lines



def _reference(objective, td, gamma):
    """``(task reference, target point or None, target angle or None)`` for the sliders' t_d, γ."""
    r = rotation_z(gamma)
    t = DQ([0.0, td[0], td[1], 0.0])
    if objective == "translation":
        return np.asarray(vec4(t), float), td, None
    if objective == "rotation":
        return np.asarray(vec4(r), float), None, gamma
    return np.asarray(vec8(r + 0.5 * E_ * t * r), float), td, gamma


def pose_control_panel(objective="pose", q_init=None, td=None, gamma=None, eta=None, tau=None, *,
                       lengths=task.LENGTHS, horizon=task.HORIZON, damping=task.DAMPING, max_frames=MAX_FRAMES):
    r"""The pseudo-inverse controller of lesson 6 for one objective, on **Run controller**.

    Sliders: q_init per joint ([−3.14, 3.14], the lesson's ±π on the slider's grid; lesson
    (−0.4, 1.71, 0.85)), the target t_x, t_y ([−3, 3] m, step 0.01; lesson (1.25, 1.25)) and γ ([−3.14, 3.14]; lesson 0.49 rad), the gain η (lesson 5 1/s)
    and the sampling time τ (lesson 0.01 s); the horizon T = 1 s and λ = 0 are fixed. Shows the
    run as an animation with a frame slider (the arm, the end effector's path and frame, the
    target point and, for rotation and pose, the target frame), the error norm ‖ỹ‖ and the
    joint velocities u over time, and a message with where the run ended.

    Parameters
    ----------
    objective : {"translation", "rotation", "pose"}
    q_init, td, gamma, eta, tau : optional
        The sliders' start values (default the lesson's; for an arm of n ≠ 3 links the lesson's q_init
        repeated or cut to n values).
    lengths : sequence of n floats
        The planar arm's link lengths [m].
    horizon, damping : float
        T [s] and λ.
    max_frames : int
        Frames of the animation at the most.

    Returns
    -------
    Panel
        ``panel.trajectory`` is the last :class:`~dqlesson.drawing.serial.ArmRun` (``.run`` the PseudoinverseRun);
        ``panel.state``: ``final_t`` (3,), ``final_phi``, ``max_u`` [rad/s], ``final_error``.
    """
    if objective not in task.OBJECTIVES:
        raise ValueError(f"objective = {objective!r}: one of {', '.join(task.OBJECTIVES)}")
    kind = {"translation": robotics.ControlObjective.Translation, "rotation": robotics.ControlObjective.Rotation,
            "pose": robotics.ControlObjective.Pose}[objective]
    robot = robotics.planar_robot_dh(list(lengths))
    n = robot.get_dim_configuration_space()
    start = tuple(np.resize(task.Q_INIT, n)) if q_init is None else check_vector(q_init, n, "q_init", " in rad")
    target = task.TD if td is None else check_vector(td, 2, "td", " in m")
    widgets_ = {f"q{i}": slider(spec, f"q{i}(0) [rad]", v, continuous=False)
                for i, (spec, v) in enumerate(zip(task.Q_INIT_SLIDER * (n // 3 + 1), start), 1)}
    widgets_["tx"] = slider(task.TARGET_SLIDER[0], "t_x [m]", target[0], continuous=False)
    widgets_["ty"] = slider(task.TARGET_SLIDER[1], "t_y [m]", target[1], continuous=False)
    widgets_["gamma"] = slider(task.GAMMA_SLIDER, "γ [rad]", gamma, continuous=False)
    widgets_["eta"] = slider(task.ETA_SLIDER, "η [1/s]", eta, continuous=False)
    widgets_["tau"] = slider(task.TAU_SLIDER, "τ [s]", tau, continuous=False)
    drawable = serial.SerialArm(robot, reach=sum(lengths))
    animation = _FrameAnimation(drawable, theta=np.asarray(start, float), limits=PLOT_LIMITS, max_frames=max_frames,
                                title=f"{objective.capitalize()} control: arm, path, target", figsize=FIGSIZE["arm"])
    goal, = animation.view.ax.plot([], [], "--", color=drawing.TARGET_COLOR, lw=2, label="target frame")
    animation.view.animate(goal)
    _arm_legend(animation.view.ax, objective)
    plots = drawing.FigureView(figsize=FIGSIZE["plots"], nrows=2, sharex=True, margins=PLOT_MARGINS)
    for ax in plots.axes:       # the axes follow each run: drawn as tiles, the background stays
        plots.tile(ax.xaxis, ax.yaxis)
    animation.add_time_cursor(plots, *plots.axes)      # the frame's time on both plots

    def compute(values):
        q0 = [values[f"q{i}"] for i in range(1, n + 1)]
        reference, point, angle = _reference(objective, (values["tx"], values["ty"]), values["gamma"])
        result = robotics.pseudoinverse_control_run(robot, q0, reference, kind, gain=values["eta"],
                                                    damping=damping, tau=values["tau"], horizon=horizon)
        run = serial.arm_run(drawable, result, point, angles=True)
        final = robot.fkm(result.q_final)
        t, phi = np.asarray(translation(final).vec3(), float), serial.planar_angle(final)
        max_u = float(np.max(np.abs(result.u)))
        lines = [f"After the loop over t = 0, τ, …, {result.time[-1]:.2f} s ({len(result.time)} steps of τ = "
                 f"{result.tau:g} s, η = {result.gain:g} 1/s): t = ({t[0]:.4f}, {t[1]:.4f}) m, "
                 f"rotation φ = {phi:.3f} rad; ‖ỹ‖ went from {result.error_norm[0]:.4f} to "
                 f"{result.error_norm[-1]:.4f}; max |u| = {max_u:.2f} rad/s."]
        aim = {"translation": f"target t_d = ({values['tx']:.2f}, {values['ty']:.2f}) m",
               "rotation": f"target rotation γ = {values['gamma']:.2f} rad (the translation is free)",
               "pose": f"target t_d = ({values['tx']:.2f}, {values['ty']:.2f}) m and γ = {values['gamma']:.2f} rad"}
        lines.append(f"Objective: {objective} — {aim[objective]}. ỹ = y(q) − y_d is the difference of the "
                     f"{'vec8' if objective == 'pose' else 'vec4'} coefficients.")
        lines += _diagnosis(robot, objective, result, (values["tx"], values["ty"]), values["gamma"], max_u, sum(lengths))
        return Readout(lines, state={"final_t": t, "final_phi": phi, "max_u": max_u,
                                     "final_error": float(result.error_norm[-1]), "angle": angle},
                       trajectory=run)

    def draw(readout):
        run, angle = readout.trajectory, readout.state["angle"]
        if angle is None:
            goal.set_data([], [])
        else:   # rotation: the target frame drawn where the run ends (only its orientation is asked)
            origin = run.td if run.td is not None else run.t[-1]
            goal.set_data(*_frame_points(origin, angle))
        result = run.run
        with plots.update() as (top, bottom):
            top.plot(result.time, result.error_norm, color="tab:red")
            top.set_ylabel("‖ỹ‖")
            top.set_title("error norm")
            for j in range(n):   # a dash per joint: joints that move alike (rotation) stay visible on each other
                bottom.plot(result.time, result.u[:, j], color=f"C{j}", ls=JOINT_DASHES[j % len(JOINT_DASHES)],
                            lw=2, label=f"u{j + 1}")
            bottom.set_ylabel("u [rad/s]")
            bottom.set_xlabel("time [s]")
            bottom.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)  # beside the curves
            for ax in (top, bottom):
                ax.relim()
                ax.autoscale_view()
                ax.grid(True, alpha=0.3)

    return Panel(f"{objective}-control", f"{objective.capitalize()} control (pseudo-inverse)", widgets_,
                 [animation.view, plots], compute=compute, draw=draw, animation=animation)
