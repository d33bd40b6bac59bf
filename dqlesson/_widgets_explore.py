"""Panels of the explorations notebook: sliders, a Run button, the figure and a message line.

Imports ipywidgets: to be folded into :mod:`dqlesson.widgets` (the one ipywidgets importer)
when the branches meet. Every panel computes with :mod:`dqlesson.explorations`, draws with
:mod:`dqlesson.drawing`, shows any exception of a callback in its message line, and keeps
what it drew last as ``panel.result`` and ``panel.figure`` (so tests can look).
"""
from __future__ import annotations

import math
import warnings

import ipywidgets as widgets
import numpy as np
from IPython.display import clear_output, display

from . import drawing, explorations
from .control import StabilityWarning, closed_loop_position_control, closed_loop_position_control_batch
from .robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

__all__ = ["gain_sampling_panel", "final_point_panel", "singularity_panel", "redundancy_panel"]


def _slider(description, low, high, step, value, log=False, unit=""):
    style = dict(description=f"{description}{unit}", value=value, continuous_update=False,
                 style={"description_width": "110px"}, layout=widgets.Layout(width="420px"))
    if log:
        return widgets.FloatLogSlider(min=math.log10(low), max=math.log10(high), step=step, base=10,
                                      readout_format=".3g", **style)
    return widgets.FloatSlider(min=low, max=high, step=step, readout_format=".3f", **style)


def _panel(title, sliders, compute, draw):
    """A VBox: title, sliders, 'Run' button, message line, figure. ``compute(**values)`` gives a
    result and an optional note; ``draw(result)`` a matplotlib figure. Runs once on creation."""
    import matplotlib.pyplot as plt

    button = widgets.Button(description="Run", button_style="primary", icon="play")
    message = widgets.HTML()
    out = widgets.Output()
    panel = widgets.VBox([widgets.HTML(f"<b>{title}</b>"), *sliders.values(), button, message, out])
    panel.sliders, panel.button, panel.message, panel.output = sliders, button, message, out
    panel.result = panel.figure = None

    def run(_=None):
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                result, note = compute(**{name: s.value for name, s in sliders.items()})
            figure = draw(result)
        except Exception as error:  # shown in the panel, never lost in the log
            message.value = f"<span style='color:#b00'><b>{type(error).__name__}:</b> {error}</span>"
            return
        notes = [note] if note else []
        notes += [f"{w.category.__name__}: {w.message}" for w in caught if issubclass(w.category, StabilityWarning)]
        message.value = "<br>".join(notes)
        panel.result, panel.figure = result, figure
        with out:
            clear_output(wait=True)
            display(figure)
        plt.close(figure)

    button.on_click(run)
    panel.run = run
    run()
    return panel


def gain_sampling_panel(robot=None, theta0=explorations.LESSON_THETA0, td=explorations.LESSON_TD):
    """The η–τ map of the lesson's closed loop (computed once) and the run at the chosen (η, τ)."""
    robot = OneDofPlanarRobot(1.0) if robot is None else robot
    gain_map = explorations.gain_sampling_map(np.geomspace(10, 5000, 50), np.geomspace(1e-4, 1e-2, 40),
                                              robot=robot, theta0=theta0, td=td)
    sliders = dict(eta=_slider("gain η", 10, 5000, 0.01, 200.0, log=True, unit=" [1/s]"),
                   tau=_slider("sampling τ", 1e-4, 1e-2, 0.01, 1e-3, log=True, unit=" [s]"))

    def compute(eta, tau):
        run = closed_loop_position_control(robot, theta0, td, eta=eta, tau=tau, max_iterations=gain_map.max_iterations)
        state = "converged" if run.converged else "did not converge"
        return run, f"ητ = {eta * tau:.3g}: {state} after {run.iterations} steps"

    def draw(run):
        import matplotlib.pyplot as plt

        figure, axes = plt.subplots(1, 2, figsize=(10, 3.8), layout="constrained")
        drawing.plot_gain_sampling_map(gain_map, axes[0], point=(run.eta, run.tau))
        drawing.plot_error_norm(run, axes[1], title=f"η = {run.eta:.3g} 1/s, τ = {run.tau:.3g} s")
        return figure

    panel = _panel("Sampling time and gain", sliders, compute, draw)
    panel.gain_map = gain_map
    return panel


def final_point_panel():
    """Where the 1-DoF robot ends, over initial angle and target direction, for a chosen |t_d|."""
    grid = np.linspace(-math.pi, math.pi, 121)
    sliders = dict(distance=_slider("target |t_d|", 0.05, 2.5, 0.05, 0.8, unit=" [m]"))

    def compute(distance):
        final_map = explorations.final_point_map(grid, grid, distance=distance)
        return final_map, (f"{np.count_nonzero(final_map.stuck)} of {final_map.stuck.size} runs stopped at "
                           f"the farthest point; the band of such starts is ±"
                           f"{explorations.stuck_half_width(distance):.2g} rad wide")

    def draw(final_map):
        return drawing.plot_final_point_map(final_map)[0].figure

    return _panel("Where does the 1-DoF robot go?", sliders, compute, draw)


def singularity_panel():
    """The homework robot: pseudo-inverse against damped pseudo-inverse, over the manipulability map."""
    robot = TwoDofPlanarRobot(1.0, 1.0)
    grid = np.linspace(-math.pi, math.pi, 121)
    w = explorations.manipulability(robot, np.stack(np.meshgrid(grid, grid), axis=-1))
    sliders = dict(damping=_slider("damping λ", 0.01, 0.5, 0.01, 0.1, unit=" [m]"),
                   target_y=_slider("target y", 1.5, 2.5, 0.01, 2.0, unit=" [m]"))

    def compute(damping, target_y):
        batch = explorations.damping_comparison(damping, target_y, robot=robot)
        speeds = np.abs(batch.theta_dot).max(axis=(0, 2))
        return batch, (f"largest joint speed: {speeds[0]:.3g} rad/s with J⁺, {speeds[1]:.3g} rad/s damped; "
                       f"final error {batch.error_norm[-1, 0]:.3g} m and {batch.error_norm[-1, 1]:.3g} m")

    def draw(batch):
        import matplotlib.pyplot as plt

        figure, axes = plt.subplots(1, 3, figsize=(13, 3.6), layout="constrained")
        drawing.plot_manipulability_map(grid, grid, w, axes[0], paths=[batch.run(0).theta, batch.run(1).theta],
                                        labels=["pseudo-inverse", "damped"])
        drawing.plot_damping_comparison(batch, axes[1:])
        return figure

    return _panel("Singularities of the 2-DoF robot", sliders, compute, draw)


def redundancy_panel(robot=None, td=(0.6, 1.2, 0.0)):
    """A 3-DoF chain from a chosen initial posture (and a reference one) to one target."""
    robot = PlanarRobot([1.0, 0.7, 0.5]) if robot is None else robot
    reference = np.linspace(0.3, 0.9, robot.dof)  # a bent arm (stretched would start on a singularity)
    sliders = {f"theta{i + 1}": _slider(f"θ{i + 1}(0)", -math.pi, math.pi, 0.01, value, unit=" [rad]")
               for i, value in enumerate([1.5, -1.0, -1.0][:robot.dof])}

    def compute(**theta):
        start = np.array([theta[f"theta{i + 1}"] for i in range(robot.dof)])
        batch = closed_loop_position_control_batch(robot, np.stack([reference, start]), td)
        n = [explorations.null_space(robot, batch.final_theta[b])[0] for b in range(2)]
        return batch, (f"final postures {np.round(batch.final_theta[0], 3)} and {np.round(batch.final_theta[1], 3)} rad; "
                       f"null-space directions there {np.round(n[0], 3)} and {np.round(n[1], 3)}")

    def draw(batch):
        return drawing.plot_posture_runs(robot, batch).figure

    return _panel("Redundancy: three joints for a two-dimensional task", sliders, compute, draw)
