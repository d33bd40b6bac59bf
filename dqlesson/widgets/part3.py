r"""Lesson 7's panels (notebook 05a), built on :class:`~dqlesson.widgets.panel.Panel`:

* :func:`posture_panel` — a uniform posture θᵢ = θ on a log slider: the arm, σ₁ and σ₂ of J_t
  against θ, the rank, and the largest joint velocity of one control step toward t_d = 7ĵ (live);
* :func:`damping_panel` — the 7-DoF run from a chosen start with a chosen damping λ (log slider on
  [1e-6, 1]) against the plain pseudo-inverse, on **Run controller**: the run as an animation with
  a frame slider, and ‖e‖(t), ‖u‖(t) overlaid;
* :func:`plot_u_panel` — the joint velocities of the first part of a run (the lesson's
  ``plot_u``), with a percentage slider (live).

Each computes with :mod:`dqlesson.robotics` and reads its numbers from :mod:`dqlesson.lessons.part3`.

>>> panel = posture_panel(theta=1e-5)
>>> panel.state["rank"], round(panel.state["max_u"] / 1e5, 2), round(panel.state["max_abs_u"] / 1e5, 2)
(2, 3.82, 4.8)
>>> panel.close()
"""
from __future__ import annotations

import functools
import html

import ipywidgets as widgets
import numpy as np

from .. import drawing
from ..robotics import (ControlObjective, DQ_PseudoinverseController, planar_robot_dh, pseudoinverse_control_run,
                        translation_jacobian)
from ..lessons import part3 as task
from ..drawing import serial, singular
from .panel import Panel, Readout, label_width, note, slider

__all__ = ["Choice", "condition_choice", "posture_panel", "damping_panel", "plot_u_panel", "one_step",
           "singular_values_over"]

#: The arm figure shows ±LIMITS m: the whole reach of 7 m and a margin.
LIMITS = 7.6
#: Postures of the σ plot's curve [rad].
CURVE = np.geomspace(task.POSTURE_SLIDER.low, task.POSTURE_SLIDER.high, 120)
#: Fixed log ranges of the norm plots (every run of the sliders fits): ‖e‖ [m] and ‖u‖ [rad/s].
ERROR_RANGE, CONTROL_RANGE = (1e-5, 1e2), (1e-3, 1e3)


class Choice(widgets.ToggleButtons):
    """Toggle buttons whose options are numbers, usable among a panel's sliders
    (``min`` and ``max`` are the smallest and largest option, as for a slider)."""

    @property
    def min(self):
        """The smallest option's value."""
        return min(value for _, value in self.options)

    @property
    def max(self):
        """The largest option's value."""
        return max(value for _, value in self.options)


def condition_choice(value=None):
    """The start of a run: condition 1, θᵢ(0) = 0 (singular), or condition 2, θᵢ(0) = π/12."""
    options = [(task.CONDITION_LABELS[c].split(": ", 1)[1], theta) for c, theta in task.CONDITIONS.items()]
    value = options[0][1] if value is None else float(value)
    if value not in [theta for _, theta in options]:
        raise ValueError(f"start = {value!r}: it is one of {[round(t, 6) for _, t in options]} (θᵢ(0) in rad)")
    # buttons as wide as their labels: "θᵢ(0) = 0 (singular)" whole, not "θᵢ(0) = 0 (singula…"
    return Choice(options=options, value=value, description="start",
                  style={"description_width": label_width(), "button_width": "auto"})


def _robot():
    return planar_robot_dh(task.LENGTHS)


def _target():
    return np.array([0.0, *task.TARGET])


def one_step(robot, theta, damping=0.0):
    """Lesson 7's test at a uniform posture θᵢ = θ: J_t, its singular values and rank, and the
    control signal of one step toward t_d = 7ĵ.

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
        Lesson 7's arm.
    theta : float
        The posture [rad].
    damping : float, optional
        λ of the controller (default 0, the plain pseudo-inverse).

    Returns
    -------
    dict
        ``q`` (n,), ``jacobian`` (4, n), ``sigma`` (4,), ``rank`` (int, numpy's ``matrix_rank``),
        ``u`` (n,) [rad/s], ``max_abs_u``, ``max_u`` (signed) [rad/s].
    """
    q = np.full(robot.get_dim_configuration_space(), float(theta))
    J = np.asarray(translation_jacobian(robot.pose_jacobian(q), robot.fkm(q)), dtype=float)
    controller = DQ_PseudoinverseController(robot)
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(task.ETA)
    controller.set_damping(float(damping))
    u = np.asarray(controller.compute_setpoint_control_signal(q, _target()), dtype=float)
    return {"q": q, "jacobian": J, "sigma": np.linalg.svd(J, compute_uv=False), "rank": int(np.linalg.matrix_rank(J)),
            "u": u, "max_abs_u": float(np.abs(u).max()), "max_u": float(u.max())}


def singular_values_over(robot, thetas):
    """σ₁ and σ₂ of J_t at each uniform posture of ``thetas``: an array (len(thetas), 2)."""
    n = robot.get_dim_configuration_space()
    out = []
    for theta in thetas:
        q = np.full(n, float(theta))
        J = np.asarray(translation_jacobian(robot.pose_jacobian(q), robot.fkm(q)), dtype=float)
        out.append(np.linalg.svd(J, compute_uv=False)[:2])
    return np.array(out)


def posture_panel(theta=None):
    """A uniform posture θᵢ = θ on a log slider (1e-9 … π/2 rad, default π/2), live: the arm; σ₁, σ₂
    of J_t against θ with the chosen θ marked; the rank; max|u| (and the signed max(u)) of one step
    toward t_d = 7ĵ with the plain pseudo-inverse.

    ``panel.state`` is :func:`one_step`'s dict.
    """
    robot = _robot()
    arm = serial.SerialArm(robot, reach=task.DOF)
    sliders = {"theta": slider(task.POSTURE_SLIDER, "θ [rad]", theta, log=True)}
    arm_view = drawing.FigureView(figsize=(4.2, 4.2))
    artist = drawing.RobotArtist(arm, np.full(task.DOF, sliders["theta"].value), arm_view.ax, limits=LIMITS,
                                 title="the arm at θᵢ = θ")
    arm_view.animate(*artist.artists)
    sigma_view = drawing.FigureView(figsize=(5.0, 4.2))
    curve = singular_values_over(robot, CURVE)
    singular.plot_singular_values(CURVE, curve, sigma_view.ax)
    (dots,) = [line for line in sigma_view.ax.lines if line.get_label() == "chosen θ"] or [None]
    dots = dots or sigma_view.ax.loglog([np.nan, np.nan], [np.nan, np.nan], "o", color="black", ms=6,
                                        label="chosen θ")[0]
    dots.set_clip_on(False)             # whole at the ends of the θ range too
    sigma_view.ax.legend(loc="lower right")
    sigma_view.animate(dots)

    def compute(values):
        step = one_step(robot, values["theta"])
        s1, s2 = step["sigma"][:2]
        rank = step["rank"]
        verdict = ("full rank in the task space (x, y): not singular" if rank == 2
                   else "below the task space's 2 dimensions: a task-space singularity")
        return Readout([
            f"θ = {values['theta']:.3g} rad: σ₁ = {s1:.4g}, σ₂ = {s2:.3g}"
            + (f" (σ₂/θ = {s2 / values['theta']:.3g})" if values["theta"] < 1e-2 else ""),
            f"rank J<sub>t</sub> = {rank} (numpy's matrix_rank): {verdict}",
            f"one step toward t<sub>d</sub> = 7ĵ with J<sup>+</sup>: max|u| = {step['max_abs_u']:.3g} rad/s "
            f"(max(u), the largest signed entry, = {step['max_u']:.3g})"], state=step)

    def draw(readout):
        artist.set_theta(readout.state["q"])
        s = readout.state["sigma"]
        dots.set_data([readout.state["q"][0]] * 2, [max(s[0], 1e-16), max(s[1], 1e-16)])

    return Panel("posture", "A uniform posture θᵢ = θ: singular values, rank, one control step", sliders,
                 [arm_view, sigma_view], compute=compute, draw=draw, live=True)


@functools.lru_cache(maxsize=8)
def _damped_and_plain_runs(start, damping):
    """Runs from θᵢ(0) = start with λ = 0 and λ = damping (batched; the last few kept, so that a
    percentage or a frame costs no run)."""
    return pseudoinverse_control_run(_robot(), [start] * task.DOF, _target(), ControlObjective.Translation,
                                     gain=task.ETA, damping=np.array([0.0, damping]), tau=task.TAU,
                                     horizon=task.HORIZON)


def _summary(run):
    k = int(np.argmax(run.control_norm))
    return (f"max‖u‖ = {run.control_norm[k]:.3g} rad/s (at t = {run.time[k]:.2f} s), "
            f"final ‖e‖ = {run.error_norm[-1]:.2g} m")


#: Joint speeds above this [rad/s] are called blown up (the lesson's λ = 1 from θᵢ(0) = 0 peaks at
#: 22 rad/s, λ = 0 at 440 rad/s).
SPEED_LIMIT = 50.0
#: A final ‖e‖ above this [m] is called "damping costs accuracy".
ACCURACY = 0.05


def _damping_notes(start, plain, damped, lam):
    """What the runs of the damping panel show, and what to change (lines of its message)."""
    lines = []
    plain_peak, damped_peak = float(np.max(plain.control_norm)), float(np.max(damped.control_norm))
    rank = one_step(_robot(), start)["rank"]
    if rank < 2:
        lines.append(note("Singular start", f"at θᵢ(0) = {start:g} the arm is stretched along x̂: J<sub>t</sub> has rank "
                          f"{rank}, and the plain J<sup>+</sup> divides by σ₂ ≈ 0 in the steps that follow — "
                          f"‖u‖ up to {plain_peak:.3g} rad/s."))
    if damped_peak > SPEED_LIMIT:
        lines.append(note("Speeds blown up", f"with λ = {lam:.3g} the joints still reach {damped_peak:.3g} rad/s: "
                          "raise λ (0.1 … 1) or choose the regular start θᵢ(0) = π/12."))
    elif plain_peak > SPEED_LIMIT:
        lines.append(f"Damping works: λ = {lam:.3g} keeps ‖u‖ below {damped_peak:.3g} rad/s, where λ = 0 needs "
                     f"{plain_peak:.3g} rad/s.")
    if damped.error_norm[-1] > ACCURACY:
        lines.append(note("Damping costs accuracy", f"λ = {lam:.3g} leaves ‖e‖ = {damped.error_norm[-1]:.2g} m at "
                          "T = 1 s (each step is shorter than J<sup>+</sup>'s): lower λ for a closer final point."))
    return lines


def damping_panel(damping=None, start=None):
    """The 7-DoF run toward t_d = 7ĵ (η = 10, τ = 0.01 s, T = 1 s) from a chosen start with a
    chosen damping λ (log slider on [1e-6, 1], default 1), on **Run controller**: the run as an
    animation (frame slider, ▶), and ‖e‖(t), ‖u‖(t) of the damped run over those of the plain
    pseudo-inverse (λ = 0).

    ``panel.trajectory`` is the damped run (:class:`~dqlesson.drawing.serial.ArmRun`; its
    ``.run`` the :class:`~dqlesson.robotics.PseudoinverseRun`), ``panel.result`` the batch (λ = 0, λ).
    """
    arm = serial.SerialArm(_robot(), reach=task.DOF)
    sliders = {"damping": slider(task.DAMPING_SLIDER, "damping λ", damping, log=True, continuous=False),
               "start": condition_choice(start)}
    animation = drawing.TrajectoryAnimation(arm, theta=np.zeros(task.DOF), limits=LIMITS, figsize=(4.2, 4.2),
                                            max_frames=task.SAMPLES,  # every sample a frame
                                            title="the damped run")
    norms_view = drawing.FigureView(figsize=(8.4, 3.4), ncols=2)
    animation.add_time_cursor(norms_view, *norms_view.axes)      # the frame's time on both plots

    def compute(values):
        batch = _damped_and_plain_runs(values["start"], values["damping"])
        plain, damped = batch.run(0), batch.run(1)
        lam = values["damping"]
        lines = [f"λ = {lam:.3g}: {_summary(damped)}", f"λ = 0 (plain J<sup>+</sup>): {_summary(plain)}"]
        return Readout(lines + _damping_notes(values["start"], plain, damped, lam),
                       trajectory=serial.arm_run(arm, damped, task.TARGET), result=batch)

    def draw(readout):
        batch = readout.result
        with norms_view.update(legends_change=True) as axes:  # the legend names λ
            singular.plot_norms(batch.time, batch.error_norm, batch.control_norm, axes,
                                labels=[r"$\lambda$ = 0", rf"$\lambda$ = {batch.damping[1]:.3g}"],
                                ylims=(ERROR_RANGE, CONTROL_RANGE))

    return Panel("damping", "Damping against the singularity: the 7-DoF run", sliders, [animation.view, norms_view],
                 compute=compute, draw=draw, animation=animation)


#: The plot_u panel's figure margins (subplots_adjust): room for the tick labels on the left and the
#: legend on the right.
PLOT_U_MARGINS = dict(left=0.13, right=0.84, top=0.9, bottom=0.14)


def plot_u_panel(percentage=None, damping=0.0, start=None):
    """The joint velocities of the first ``percentage`` % of a run (the lesson's ``plot_u``; default
    10 %, the plain pseudo-inverse from q = 0), live: a percentage slider, the damping and the start.

    ``panel.state``: ``samples`` (how many are shown), ``percentage`` (the slider's), ``run`` (the PseudoinverseRun).
    """
    sliders = {"percentage": slider(task.PERCENTAGE_SLIDER, "shown [%]", percentage),
               "damping": slider(task.PLOT_U_DAMPING_SLIDER, "damping λ", damping, continuous=False),
               "start": condition_choice(start)}
    # the limits and the title follow the samples shown: the axes are drawn as tiles and the title on
    # the background at each render, so a move of the slider draws no new background (fixed margins:
    # a wider tick label cannot move the layout)
    view = drawing.FigureView(figsize=(6.0, 3.8), max_backgrounds=8, margins=PLOT_U_MARGINS)
    view.tile(view.ax.xaxis, view.ax.yaxis)
    view.animate(view.ax.title)

    def compute(values):
        run = _damped_and_plain_runs(values["start"], values["damping"]).run(1)
        k = task.shown_samples(len(run.time), values["percentage"])
        fastest = np.abs(run.u[:k]).max()
        return Readout([f"{k} samples (t = 0 … {run.time[k - 1]:.2f} s): the fastest joint reaches "
                        f"{fastest:.3g} rad/s; u(0) = {html.escape(str(np.round(run.u[0], 2).tolist()))} rad/s"],
                       state={"samples": k, "percentage": values["percentage"], "run": run})

    def draw(readout):
        run = readout.state["run"]
        with view.update() as (ax,):
            singular.plot_u(run.time, run.u, ax, percentage=readout.state["percentage"])

    return Panel("plot-u", "plot_u: the joint velocities of the first part of a run", sliders, [view],
                 compute=compute, draw=draw, live=True)
