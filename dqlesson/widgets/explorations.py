r"""The explorations' panels (notebook 03): like the lesson's (one guard, a static PNG for pages
without a kernel), but **Run controller** computes with :mod:`dqlesson.explorations`
(batched runs) and keeps what it computed in ``panel.result``.

* :func:`gain_sampling_panel` — the η–τ map of the lesson's closed loop and the run at a chosen (η, τ);
* :func:`final_point_panel` — where the 1-DoF robot ends, for a chosen |t_d|;
* :func:`singularity_panel` — pseudo-inverse against damped pseudo-inverse on the homework robot;
* :func:`redundancy_panel` — a 3-DoF chain from a chosen posture (and a reference one) to one target.
"""
from __future__ import annotations

import dataclasses
import functools

import numpy as np

from .. import drawing, explorations
from ..argcheck import check_vector
from ..control import closed_loop_position_control, closed_loop_position_control_batch
from ..explorations import ANGLES
from ..lessons.part1 import (CLOSED_LOOP_TD, CLOSED_LOOP_THETA0_SLIDER, DAMPING_SLIDER,
                             FINAL_POINT_DISTANCE_SLIDER, MAP_ETA_SLIDER, HOMEWORK_LENGTHS, L1, REDUNDANT_LENGTHS,
                             REDUNDANT_REFERENCE, REDUNDANT_START, REDUNDANT_TD, MAP_TAU_SLIDER,
                             SINGULAR_TARGET_Y_SLIDER)
from ..planar import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot
from .part1 import SLOW_STEP, numbers_text
from .panel import Panel, Readout, slider

__all__ = ["gain_sampling_panel", "final_point_panel", "singularity_panel", "redundancy_panel"]

#: Fixed ranges of the runs' log axes (every run fits, so that a new run redraws no axes):
#: error [m] and joint speed [rad/s].
ERROR_RANGE, SPEED_RANGE = (1e-6, 10.0), (1e-3, 1e7)


def _panel(name, title, sliders, compute, draw, *, figsize, ncols=1, background=None, tiled=()):
    """A Run-button :class:`~dqlesson.widgets.Panel` drawing into one off-screen figure.

    With ``background(view)`` (what stays: a map computed once) the figure is drawn once and
    each run adds ``draw(result, axes)`` over it; without, the figure is made anew for each
    run (maps that change add colour bars). ``tiled``: indices of the axes whose x-axis (the
    run's time or steps) is drawn as a tile of its own (:meth:`~dqlesson.drawing.FigureView.tile`)."""
    view = drawing.FigureView(figsize=figsize, ncols=ncols, max_backgrounds=4)
    view.tile(*(view.axes[i].xaxis for i in tiled))
    if background is not None:
        background(view)

    def draw_run(readout):
        if background is None:
            view.reset()
            draw(readout.result, view.axes)
            return
        with view.update():
            draw(readout.result, view.axes)

    return Panel(name, title, sliders, [view], compute=compute, draw=draw_run)


def gain_sampling_panel(robot=None, theta0=CLOSED_LOOP_THETA0_SLIDER.value, td=CLOSED_LOOP_TD):
    """The η–τ map of the lesson's closed loop (computed once) and the run at the chosen (η, τ).

    ``panel.result`` is the run (a Trajectory), ``panel.state["gain_map"]`` the map.
    """
    robot = OneDofPlanarRobot(L1) if robot is None else robot
    gain_map = explorations.gain_sampling_map(explorations.GAINS, explorations.SAMPLING_TIMES,
                                              robot=robot, theta0=theta0, td=td)
    sliders = {"eta": slider(MAP_ETA_SLIDER, "gain η [1/s]", log=True, continuous=False),
               "tau": slider(MAP_TAU_SLIDER, "sampling τ [s]", log=True, continuous=False)}

    def compute(values):
        run = closed_loop_position_control(robot, theta0, td, eta=values["eta"], tau=values["tau"],
                                           max_iterations=gain_map.max_iterations)
        eta_tau = run.eta * run.tau
        if run.converged:
            ending = f"stopped after {run.iterations} steps (the stopping rule held)"
        elif eta_tau < SLOW_STEP:  # a tiny step: slow, neither the geometry nor η is to blame
            ending = (f"did not stop within {run.iterations} steps: each step closes only about {100 * eta_tau:.2g} % "
                      "of the error, too little for this many steps (a larger η or τ gets there sooner)")
        else:
            ending = f"did not stop within {run.iterations} steps"
        return Readout([f"η = {run.eta:.3g} 1/s, τ = {run.tau:.3g} s, ητ = {eta_tau:.3g}: {ending} (★ on the map)"],
                       state={"gain_map": gain_map}, result=run)

    point = []

    def background(view):
        ax = drawing.plot_gain_sampling_map(gain_map, view.axes[0], point=(MAP_ETA_SLIDER.value, MAP_TAU_SLIDER.value))
        point.extend(view.animate(*(line for line in ax.lines if line.get_label() == "chosen run")))

    def draw(run, axes):
        point[0].set_data([run.eta], [run.tau])
        drawing.plot_error_norm(run, axes[1], title="error of the chosen run (★)", ylim=ERROR_RANGE)

    return _panel("gain-sampling", "Sampling time and gain", sliders, compute, draw, figsize=(10, 3.8), ncols=2,
                  background=background, tiled=[1])


#: Target directions per batch of the final-point map: a near target makes slow runs, and one
#: batch of the whole grid would record more than the controllers' memory limit.
FINAL_POINT_ROWS = 20


@functools.lru_cache(maxsize=64)
def _final_point_rows(distance, first):
    """The map's target directions ANGLES[first : first + FINAL_POINT_ROWS] for |t_d| = ``distance``
    (the last few kept: a distance run before costs nothing)."""
    return explorations.final_point_map(ANGLES, ANGLES[first:first + FINAL_POINT_ROWS], distance=distance)


def _final_point_map(distance, progress=None):
    """:func:`dqlesson.explorations.final_point_map` over ANGLES × ANGLES, computed a few target
    directions at a time (any |t_d| of the slider fits the memory limit), as one map.
    ``progress(fraction, text)`` hears after each part."""
    starts = range(0, len(ANGLES), FINAL_POINT_ROWS)
    parts = []
    for n, i in enumerate(starts, 1):
        parts.append(_final_point_rows(float(distance), i))
        if progress is not None:
            progress(n / len(starts), f"{n} of {len(starts)} rows of {len(ANGLES)}×{FINAL_POINT_ROWS} runs")
    return dataclasses.replace(parts[0], phi=ANGLES, **{name: np.concatenate([getattr(p, name) for p in parts])
                                                        for name in ("offset", "iterations", "converged")})


def final_point_panel():
    """Where the 1-DoF robot ends, over initial angle and target direction, for a chosen |t_d|
    (any value of its slider, 0.05 … 2.5 m).

    ``panel.result`` is the :class:`~dqlesson.explorations.FinalPointMap`.
    """
    sliders = {"distance": slider(FINAL_POINT_DISTANCE_SLIDER, "target |t_d| [m]", continuous=False)}

    def compute(values, progress):
        final_map = _final_point_map(values["distance"], progress)
        half_width = explorations.stuck_half_width(final_map.distance)
        return Readout([f"{np.count_nonzero(final_map.stuck)} of {final_map.stuck.size} runs stopped at the "
                        f"farthest point; the band of such starts is ±{half_width:.2g} rad wide"], result=final_map)

    view = drawing.FigureView(figsize=(9, 3.8), ncols=2)

    def draw(readout):
        if len(view.figure.axes) == 2:  # the first map: its colour bars come with it
            drawing.plot_final_point_map(readout.result, view.axes)
        else:  # the same grid, new colours: no axes made, the layout stays
            drawing.update_final_point_map(readout.result, view.axes)
            view.invalidate()

    return Panel("final-point", "Where does the 1-DoF robot go?", sliders, [view], compute=compute, draw=draw)


def singularity_panel():
    """The homework robot: pseudo-inverse against damped pseudo-inverse, over the manipulability map.

    ``panel.result`` is the BatchTrajectory (run 0 plain, run 1 damped).
    """
    robot = TwoDofPlanarRobot(*HOMEWORK_LENGTHS)
    w = explorations.manipulability_at(robot, np.stack(np.meshgrid(ANGLES, ANGLES), axis=-1))
    sliders = {"damping": slider(DAMPING_SLIDER, "damping λ [m]", continuous=False),
               "target_y": slider(SINGULAR_TARGET_Y_SLIDER, "target y [m]", continuous=False)}

    def compute(values):
        batch = explorations.damping_comparison(values["damping"], values["target_y"], robot=robot)
        fastest = np.abs(batch.theta_dot).max(axis=(0, 2))  # per run, over samples and joints
        final = batch.error_norm[-1]
        return Readout([f"largest joint speed: {fastest[0]:.3g} rad/s with J⁺, {fastest[1]:.3g} rad/s damped; "
                        f"final error {final[0]:.3g} m and {final[1]:.3g} m"], result=batch)

    def background(view):
        drawing.plot_manipulability_map(ANGLES, ANGLES, w, view.axes[0])

    def draw(batch, axes):
        drawing.plot_joint_paths([batch.run(0).theta, batch.run(1).theta], axes[0], labels=["pseudo-inverse", "damped"])
        drawing.plot_damping_comparison(batch, axes[1:], ylims=(ERROR_RANGE, SPEED_RANGE))

    return _panel("singularity", "Singularities of the 2-DoF robot", sliders, compute, draw, figsize=(13, 3.6),
                  ncols=3, background=background, tiled=[1, 2])


def redundancy_panel(robot=None, td=REDUNDANT_TD, *, reference=REDUNDANT_REFERENCE, start=REDUNDANT_START):
    """A redundant chain (default the 3-DoF one of :mod:`dqlesson.lessons.part1`) from a chosen initial
    posture (sliders over one turn, default ``start``) and from ``reference`` to one target ``td``.

    ``panel.result`` is the BatchTrajectory (run 0 from ``reference``, run 1 from the sliders).
    """
    robot = PlanarRobot(REDUNDANT_LENGTHS) if robot is None else robot
    reference = np.array(check_vector(reference, robot.dof, "reference", " in rad"))
    start = check_vector(start, robot.dof, "start", " in rad")
    sliders = {f"theta{i}": slider(CLOSED_LOOP_THETA0_SLIDER, f"θ{i}(0) [rad]", value, continuous=False)
               for i, value in enumerate(start, start=1)}

    def compute(values):
        chosen = [values[f"theta{i}"] for i in range(1, robot.dof + 1)]
        batch = closed_loop_position_control_batch(robot, np.stack([reference, chosen]), td)
        finals = [numbers_text(theta, 3) for theta in batch.final_theta]
        null = [numbers_text(explorations.null_space(robot, theta)[0], 3) for theta in batch.final_theta]
        return Readout([f"final postures: reference {finals[0]} rad, yours {finals[1]} rad; "
                        f"null-space directions there {null[0]} and {null[1]}"], result=batch)

    def draw(batch, axes):
        drawing.plot_posture_runs(robot, batch, axes[0], labels=["reference posture", "your posture (sliders)"])

    return _panel("redundancy", "Redundancy: three joints for a two-dimensional task", sliders, compute, draw,
                  figsize=(5, 5), background=lambda view: None)
