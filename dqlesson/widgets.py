r"""Interactive panels of the lesson: sliders, a "Run controller" button, animations.

The only module of the package that imports ipywidgets. One function per section of the
lesson returns a :class:`Panel`; showing it in a notebook (the last expression of a cell)
displays the live widgets, and, for pages without a kernel (GitHub, a saved notebook), a
static PNG of the state it was displayed in, plus a short plain-text summary.

Every panel is driven like a student drives it, in a notebook and in tests alike::

    panel = closed_loop_panel()
    panel.sliders["tx"].value = 1.5
    panel.run_button.click()
    panel.trajectory.converged, panel.message.value

A callback never loses an exception: whatever goes wrong (bad input, a warning, a bug) is
shown in ``panel.message`` and kept in ``panel.error``. Figures are off-screen matplotlib
figures rendered into ``ipywidgets.Image`` views (no Output widgets, no pyplot state).
"""
from __future__ import annotations

import base64
import html
import math
import time
import warnings

import ipywidgets as widgets
import numpy as np

from . import drawing, explorations
from .control import (StabilityWarning, closed_loop_position_control, closed_loop_position_control_batch,
                      open_loop_velocity_control)
from .robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot, check_finite_vector

__all__ = ["Panel", "fkm_panel", "ikm_panel", "dkm_panel", "idkm_panel", "open_loop_panel",
           "closed_loop_panel", "closed_loop_report", "gain_sampling_panel", "final_point_panel",
           "singularity_panel", "redundancy_panel"]

_LABEL = {"description_width": "70px"}
_LAYOUT = widgets.Layout(width="420px")


def _slider(description, value, low, high, step=0.01, continuous=True):
    """A FloatSlider; ``value`` must lie in [low, high] (else a ValueError naming it)."""
    value = float(value)
    if not low <= value <= high:
        raise ValueError(f"{description} = {value!r} is outside its slider's range [{low:g}, {high:g}]")
    return widgets.FloatSlider(value=value, min=low, max=high, step=step, description=description,
                               continuous_update=continuous, readout_format=".2f", style=_LABEL,
                               layout=_LAYOUT)


def _vector(values):
    return "(" + ", ".join(f"{v:.4f}" for v in values) + ")"


def _robot(robot):
    return OneDofPlanarRobot(1.0) if robot is None else robot


def _joint_values(robot, values, name="theta"):
    """One finite number per joint, as a float array (robots.check_finite_vector's errors)."""
    return np.array(check_finite_vector(values, robot.dof, name))


class Panel:
    """Widgets of one section: ``sliders`` (name -> slider), ``run_button`` (or None),
    ``message`` (an HTML widget), ``output`` (the main figure's Image widget; all of them in
    ``images``), ``figure`` (the main matplotlib Figure), ``trajectory`` (the last run, or
    None), ``play``/``frame`` (animation, or None), ``error`` (text of the last exception
    shown, or None), ``timings`` (seconds of the last redraw and run) and ``widget`` (the box).
    """

    def __init__(self, name, title, sliders, views, *, run=False, animated=False):
        self.name, self.title = name, title
        self.sliders = sliders
        self.views = views
        self.images = [widgets.Image(format="png", layout=widgets.Layout(max_width="100%")) for _ in views]
        self.output = self.images[0]
        self.message = widgets.HTML(layout=widgets.Layout(min_height="2em"))
        # no icon: its glyph would become part of the button's accessible name
        self.run_button = widgets.Button(description="Run controller", button_style="primary") if run else None
        self.play = self.frame = None
        self.trajectory = None
        self.error = None
        self.timings = {}
        self._quiet = False
        self.animation = None
        if animated:
            self.play = widgets.Play(min=0, max=0, value=0, interval=60, description="Play")
            self.frame = widgets.IntSlider(min=0, max=0, value=0, description="frame", style=_LABEL,
                                           continuous_update=True, layout=_LAYOUT)
            widgets.jslink((self.play, "value"), (self.frame, "value"))
            self.frame.observe(lambda change: self._guard(self.show_frame, change["new"]), names="value")
        if self.run_button is not None:
            self.run_button.on_click(lambda _: self._guard(self.run))
            for s in sliders.values():  # run-only sliders: say that the figure is now stale
                s.observe(lambda _: self._guard(self._stale), names="value")
        else:
            for s in sliders.values():
                s.observe(lambda _: self._guard(self.update), names="value")

    # ------------------------------------------------------------------ layout
    @property
    def figure(self):
        return self.views[0].figure

    @property
    def widget(self):
        if not hasattr(self, "_widget"):
            controls = [widgets.HTML(f"<b>{html.escape(self.title)}</b>"), *self.sliders.values()]
            if self.run_button is not None:
                controls.append(self.run_button)
            if self.play is not None:
                controls.append(widgets.HBox([self.play, self.frame]))
            controls.append(self.message)
            self._widget = widgets.VBox([*controls, widgets.HBox(self.images)])
            self._widget.add_class(f"dq-{self.name}-panel")
        return self._widget

    def values(self):
        """The sliders' current values, name -> float."""
        return {name: s.value for name, s in self.sliders.items()}

    def _repr_mimebundle_(self, include=None, exclude=None, **kwargs):
        bundle = self.widget._repr_mimebundle_(**kwargs)
        bundle["text/plain"] = self.summary()
        bundle["image/png"] = base64.b64encode(self.static_png()).decode("ascii")
        return bundle

    def summary(self):
        """Plain text of the panel's controls (what a page without widgets shows as text)."""
        def bounds(s):  # a log slider keeps its exponents in min/max
            return (s.base ** s.min, s.base ** s.max) if isinstance(s, widgets.FloatLogSlider) else (s.min, s.max)

        parts = [f"{n} = {s.value:g} in [{bounds(s)[0]:g}, {bounds(s)[1]:g}]" for n, s in self.sliders.items()]
        run = "; press 'Run controller' to re-run" if self.run_button is not None else "; live"
        return f"{self.title}: {', '.join(parts)}{run}"

    def static_png(self) -> bytes:
        """PNG of the current state for pages without a kernel (the main figure by default)."""
        return self.views[0].png()

    # ------------------------------------------------------------------ callbacks
    def _guard(self, action, *args):
        """Run a callback; any exception or warning goes to the message, never to the log."""
        try:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                action(*args)
        except Exception as exc:  # noqa: BLE001 - shown to the student, kept in self.error
            self.error = f"{type(exc).__name__}: {exc}"
            self.message.value = (f"<span style='color:#b00020'><b>Error</b> — "
                                  f"{html.escape(self.error)}</span>")
            return
        self.error = None
        if caught:
            notes = "".join(f"<br><span style='color:#a15c00'><b>Warning</b> — {html.escape(str(w.message))}"
                            f"</span>" for w in caught)
            self.message.value += notes

    def _render(self, *indices):
        """Put the views' PNGs into their Image widgets (all, or those given)."""
        for i in indices or range(len(self.views)):
            self.images[i].value = self.views[i].png()

    def _say(self, *lines):
        self.message.value = "<br>".join(lines)

    def _stale(self):
        self._say("Settings changed: press <b>Run controller</b> to run the controller with them.")

    def update(self):
        """Redraw from the sliders (live panels)."""
        start = time.perf_counter()
        self.draw()
        self._render()
        self.timings["redraw"] = time.perf_counter() - start

    def run(self):
        """Run the controller with the sliders' values and show the result (button panels)."""
        start = time.perf_counter()
        self.simulate()
        self.timings["run"] = time.perf_counter() - start
        self._render()
        self.timings["run_and_draw"] = time.perf_counter() - start

    def show_frame(self, i):
        """Show frame ``i`` of the animation (the Play/frame slider's callback)."""
        if self._quiet:
            return
        start = time.perf_counter()
        self.animation.show(int(i))
        self._render(0)
        self.timings["frame"] = time.perf_counter() - start

    def _set_frames(self):
        """Point the Play/frame widgets at the new run's last frame (drawn already)."""
        last = len(self.animation.frames) - 1
        self._quiet = True
        try:
            self.play.max = self.frame.max = last
            self.play.value = self.frame.value = last
        finally:
            self._quiet = False


# ---------------------------------------------------------------------- live panels
def _theta_sliders(robot, theta, low, high, continuous=True):
    values = _joint_values(robot, theta)
    return {f"theta{i}": _slider(f"θ{i} [rad]", v, low, high, continuous=continuous)
            for i, v in enumerate(values, start=1)}


def _theta(panel, robot):
    return [panel.sliders[f"theta{i}"].value for i in range(1, robot.dof + 1)]


def fkm_panel(robot=None, theta=-2.28, *, theta_range=(-8.0, 8.0), limits=2.0):
    r"""Forward kinematics: a θ slider per joint (lesson: θ1 ∈ [−8, 8], −2.28 rad) redrawing
    the robot live, and the translation :math:`t = \operatorname{translation}(\underline{x})`."""
    robot = _robot(robot)
    view = drawing.FigureView()
    panel = Panel("fkm", "Forward kinematics", _theta_sliders(robot, theta, *theta_range), [view])
    artist = drawing.RobotArtist(robot, _joint_values(robot, theta), view.ax, limits=limits,
                                 title="The robot at θ (forward kinematics)")

    def draw():
        theta_ = _theta(panel, robot)
        p = artist.set_theta(theta_)
        t = robot.fkm(theta_)
        panel._say(f"t = fkm(θ) = {html.escape(str(t)) if t != 0 else '0'} m"
                   f" &nbsp; (x, y, z) = {_vector(p[-1])} m")

    panel.draw = draw
    panel._guard(panel.update)
    return panel


def ikm_panel(robot=None, tx=0.02, ty=-0.16, *, value_range=(-1.0, 1.0), limits=2.0):
    r"""Inverse kinematics of the 1-DoF robot: a tx slider (θ1 = arccos(tx/l1)) and a ty
    slider (θ1 = arcsin(ty/l1)), each drawing the robot at its solution (solid) and at the
    other solution (faint), with the chosen coordinate as a dotted line. Lesson: both in
    [−1, 1] m, defaults 0.02 and −0.16. A value beyond the reach gives a message."""
    robot = _robot(robot)
    if not hasattr(robot, "ikm_tx"):
        raise TypeError(f"ikm_panel needs a robot with ikm_tx/ikm_ty (a OneDofPlanarRobot), got {robot!r}")
    view = drawing.FigureView(figsize=(8, 4.2), ncols=2)
    sliders = {"tx": _slider("tx [m]", tx, *value_range), "ty": _slider("ty [m]", ty, *value_range)}
    panel = Panel("ikm", "Inverse kinematics", sliders, [view])
    panel.solutions = {}

    def side(ax, name, value):
        ax.clear()
        try:
            theta = (robot.ikm_tx if name == "tx" else robot.ikm_ty)(value)
        except ValueError as exc:
            drawing.plot_ikm(robot, name, value, None, None, ax, limits=limits)
            panel.solutions[name] = None
            return f"<span style='color:#b00020'>by {name} = {value:g} m: no solution — {html.escape(str(exc))}</span>"
        other = -theta if name == "tx" else math.pi - theta
        drawing.plot_ikm(robot, name, value, theta, other, ax, limits=limits)
        panel.solutions[name] = (theta, other)
        t = robot.joint_positions(theta)[-1]
        formula = "arccos(tx / l1)" if name == "tx" else "arcsin(ty / l1)"
        return (f"by {name} = {value:g} m: θ1 = {formula} = {theta:.4f} rad → t = {_vector(t)} m; "
                f"the other solution, θ1 = {other:.4f} rad, gives the same {name}")

    def draw():
        panel._say(side(view.axes[0], "tx", sliders["tx"].value), side(view.axes[1], "ty", sliders["ty"].value))

    panel.draw = draw
    panel._guard(panel.update)
    return panel


def dkm_panel(robot=None, theta=-3.15, theta_dot=0.36, *, theta_range=(-8.0, 8.0), theta_dot_range=(-1.0, 1.0),
              limits=2.0):
    r"""Differential kinematics: θ and θ̇ sliders per joint (lesson: θ1 = −3.15 rad in [−8, 8],
    θ̇1 = 0.36 rad/s in [−1, 1]); shows :math:`\dot t = J_t(\theta)\dot\theta` as numbers and
    as an arrow at the end effector (1 m per m/s)."""
    robot = _robot(robot)
    view = drawing.FigureView()
    sliders = _theta_sliders(robot, theta, *theta_range)
    for i, v in enumerate(_joint_values(robot, theta_dot, "theta_dot"), start=1):
        sliders[f"theta{i}_dot"] = _slider(f"θ̇{i} [rad/s]", v, *theta_dot_range)
    panel = Panel("dkm", "Differential kinematics", sliders, [view])
    artist = drawing.RobotArtist(robot, _joint_values(robot, theta), view.ax, limits=limits,
                                 title="End-effector velocity ṫ = J θ̇")
    panel.arrow = drawing.plot_velocity_arrow(robot, _joint_values(robot, theta), np.zeros(3), view.ax,
                                              label="ṫ (1 m per m/s)")
    view.ax.legend(loc="upper right", fontsize="small")

    def draw():
        theta_ = _theta(panel, robot)
        theta_dot_ = np.array([sliders[f"theta{i}_dot"].value for i in range(1, robot.dof + 1)])
        J = np.asarray(robot.translation_jacobian(theta_), dtype=float)
        t_dot = J @ theta_dot_
        p = artist.set_theta(theta_)
        panel.arrow.xyann = tuple(p[-1, :2])
        panel.arrow.xy = tuple(p[-1, :2] + t_dot[:2])
        panel.t_dot = t_dot
        panel._say(f"J<sub>t</sub>(θ) = {html.escape(np.array2string(J.T, precision=4))}<sup>T</sup>",
                   f"ṫ = J<sub>t</sub> θ̇ = {_vector(t_dot)} m/s, ‖ṫ‖ = {np.linalg.norm(t_dot):.4f} m/s")

    panel.draw = draw
    panel._guard(panel.update)
    return panel


def idkm_panel(robot=None, theta=-1.06, velocity=(-0.19, 0.74, -0.71), *, theta_range=(-8.0, 8.0),
               velocity_range=(-1.0, 1.0), limits=2.0):
    r"""Inverse differential kinematics: θ and requested task velocity (vx, vy, vz) sliders
    (lesson: θ1 = −1.06 rad, v = (−0.19, 0.74, −0.71) m/s in [−1, 1]); shows
    :math:`\dot\theta = J_t^+ v`, the part the robot realises, :math:`J_t J_t^+ v`, and the
    part the pseudo-inverse discards, :math:`(I - J_t J_t^+) v`, as numbers and arrows."""
    robot = _robot(robot)
    view = drawing.FigureView()
    sliders = _theta_sliders(robot, theta, *theta_range)
    for name, v in zip("xyz", velocity):
        sliders[f"v{name}"] = _slider(f"v{name} [m/s]", v, *velocity_range)
    panel = Panel("idkm", "Inverse differential kinematics", sliders, [view])
    theta0 = _joint_values(robot, theta)
    artist = drawing.RobotArtist(robot, theta0, view.ax, limits=limits, title="What J⁺ makes of a requested v")
    zero = np.zeros(3)
    panel.arrows = {
        "requested": drawing.plot_velocity_arrow(robot, theta0, zero, view.ax, color=drawing.REQUESTED,
                                                 label="requested v (xy part)"),
        "realised": drawing.plot_velocity_arrow(robot, theta0, zero, view.ax, color=drawing.REALISED,
                                                label="realised J J⁺ v"),
        "discarded": drawing.plot_velocity_arrow(robot, theta0, zero, view.ax, color=drawing.DISCARDED,
                                                 label="discarded (I − J J⁺) v", ls="--"),
    }
    view.ax.legend(loc="upper right", fontsize="small")

    def draw():
        theta_ = _theta(panel, robot)
        v = np.array([sliders[f"v{n}"].value for n in "xyz"])
        J = np.asarray(robot.translation_jacobian(theta_), dtype=float)
        theta_dot = np.linalg.pinv(J) @ v
        realised = J @ theta_dot
        discarded = v - realised
        p = artist.set_theta(theta_)[-1, :2]
        for name, start, vector in (("requested", p, v), ("realised", p, realised),
                                    ("discarded", p + realised[:2], discarded)):
            panel.arrows[name].xyann = tuple(start)
            panel.arrows[name].xy = tuple(start + vector[:2])
        panel.theta_dot, panel.realised, panel.discarded = theta_dot, realised, discarded
        panel._say(
            f"θ̇ = J<sub>t</sub><sup>+</sup> v = {_vector(theta_dot)} rad/s",
            f"realised J<sub>t</sub> θ̇ = {_vector(realised)} m/s (along the circle the end effector can move on)",
            f"discarded (I − J<sub>t</sub>J<sub>t</sub><sup>+</sup>) v = {_vector(discarded)} m/s: its xy part"
            f" points along the link, and v<sub>z</sub> = {v[2]:g} m/s leaves the plane — no joint motion makes either")

    panel.draw = draw
    panel._guard(panel.update)
    return panel


# ---------------------------------------------------------------------- controller panels
def open_loop_panel(robot=None, theta0=-3.58, td_dot=(3.29, 3.7, 3.5), *, tau=0.001, t_final=0.25,
                    theta_range=(-8.0, 8.0), velocity_range=(-5.0, 5.0), max_frames=100, limits=2.0):
    r"""Open-loop task-space velocity control. Sliders θ (lesson: θ1 = −3.58 rad in [−8, 8])
    and the desired velocity (vx, vy, vz) = (3.29, 3.7, 3.5) m/s in [−5, 5] take effect on
    **Run controller**; shows the run as a scrub-able animation (≤ ``max_frames`` frames,
    desired velocity gray and achieved green, 0.1 m per m/s) and the desired against the
    achieved velocity for x, y and z."""
    robot = _robot(robot)
    sliders = _theta_sliders(robot, theta0, *theta_range, continuous=False)
    for name, v in zip("xyz", td_dot):
        sliders[f"v{name}"] = _slider(f"v{name} [m/s]", v, *velocity_range, continuous=False)
    velocity_view = drawing.FigureView(figsize=(5.5, 4.5), nrows=3, freeze=False, sharex=True)
    panel = Panel("open-loop", "Open-loop task-space velocity control", sliders, [None, velocity_view],
                  run=True, animated=True)

    def simulate():
        theta_ = _theta(panel, robot)
        v = [sliders[f"v{n}"].value for n in "xyz"]
        run = panel.trajectory = open_loop_velocity_control(robot, theta_, v, tau=tau, t_final=t_final)
        if panel.animation is None:
            panel.animation = drawing.TrajectoryAnimation(robot, run, limits=limits, max_frames=max_frames,
                                                          velocity_scale=0.1)
            panel.views[0] = panel.animation.view
        else:
            panel.animation.set_trajectory(run)
        velocity_view.clear()
        drawing.plot_velocities(run, velocity_view.axes)
        panel._set_frames()
        gap = np.linalg.norm(run.td_dot - run.t_dot, axis=1)
        panel._say(f"Ran {run.iterations} steps (t = 0 … {run.time[-1]:g} s, τ = {tau:g} s). "
                   f"The achieved velocity misses the desired one by {gap.min():.3f} … {gap.max():.3f} m/s: "
                   "the end effector can only move along its circle, never along the link or along z.")

    panel.simulate = simulate
    panel.static_png = lambda: drawing.plot_run_summary(robot, panel.trajectory, limits=limits).png()
    panel._guard(panel.run)
    return panel


def closed_loop_panel(robot=None, theta0=1.38841, td=(0.16, -0.78), eta=200.0, tau=0.001, threshold=0.01,
                      max_iterations=10_000, *, theta_range=(-math.pi, math.pi), target_range=None,
                      eta_range=(10.0, 1000.0), max_frames=100, limits=None):
    r"""Closed-loop task-space position control for any planar robot.

    Sliders: one θ per joint (``theta_range``, lesson: θ1 = 1.38841 rad in [−π, π]), the
    target tx, ty (``target_range``, default ±max(2, 1.5·reach): the lesson's ±2 m for l1 = 1 m;
    lesson target (0.16, −0.78) m) and the gain η (``eta_range``, lesson 200 1/s); they take
    effect on **Run controller**. Shows the run as a scrub-able animation with the target
    marked, the error norm on a log scale against :math:`e^{-\eta t}`, and a message: the
    steps to converge, or where the robot settled for a target out of its reach, or why it
    did not settle within ``max_iterations`` steps.
    """
    robot = _robot(robot)
    reach = float(robot.reach)
    span = max(2.0, 1.5 * reach) if target_range is None else float(target_range)
    limits = span if limits is None else limits
    sliders = _theta_sliders(robot, theta0, *theta_range, continuous=False)
    td = tuple(float(v) for v in td)[:2]
    sliders["tx"] = _slider("tx [m]", td[0], -span, span, continuous=False)
    sliders["ty"] = _slider("ty [m]", td[1], -span, span, continuous=False)
    sliders["eta"] = _slider("η [1/s]", eta, *eta_range, step=1.0, continuous=False)
    error_view = drawing.FigureView(figsize=(5.5, 4.5), freeze=False)
    panel = Panel("closed-loop", "Closed-loop task-space position control", sliders, [None, error_view],
                  run=True, animated=True)

    def simulate():
        theta_ = _theta(panel, robot)
        target = (sliders["tx"].value, sliders["ty"].value, 0.0)
        run = panel.trajectory = closed_loop_position_control(
            robot, theta_, target, eta=sliders["eta"].value, tau=tau, threshold=threshold,
            max_iterations=max_iterations)
        if panel.animation is None:
            panel.animation = drawing.TrajectoryAnimation(robot, run, target=target, limits=limits,
                                                          max_frames=max_frames)
            panel.views[0] = panel.animation.view
        else:
            panel.animation.set_trajectory(run, target=target)
        error_view.clear()
        drawing.plot_error(run, error_view.ax, robot=robot)
        panel._set_frames()
        panel._say(*closed_loop_report(robot, run))

    panel.simulate = simulate
    panel.static_png = lambda: drawing.plot_run_summary(robot, panel.trajectory, limits=limits).png()
    panel._guard(panel.run)
    return panel


def closed_loop_report(robot, run, tolerance=1e-3):
    """Sentences on a closed-loop run: converged or not, and where for a target out of reach."""
    td, t = np.asarray(run.td, dtype=float), run.t[-1]
    nearest = robot.nearest_reachable_point(td)
    gap = float(np.linalg.norm(nearest - td))
    distance = float(np.linalg.norm(t - td))
    at = f"end effector at {_vector(t[:2])} m"
    seconds = f"{run.iterations} steps ({run.iterations * run.tau:.3f} s)"
    lines = []
    if run.converged:
        lines.append(f"Converged in {seconds}: {at}, error ‖t̃‖ = {distance:.4g} m.")
    else:
        lines.append(f"Did not settle within {seconds}: {at}, error ‖t̃‖ = {distance:.4g} m. "
                     "Try a smaller η, or a target inside the reach (near a fully stretched or folded "
                     "arm the pseudo-inverse asks for very large joint velocities).")
    if gap > tolerance * max(1.0, float(robot.reach)):
        where = ("settled at the nearest reachable point" if run.converged and abs(distance - gap) <= tolerance
                 else "it is not at the nearest reachable point")
        lines.append(f"Target {_vector(td[:2])} m is out of this robot's reach: {where} {_vector(nearest[:2])} m, "
                     f"distance {gap:.4f} m from the target.")
    return lines


# ---------------------------------------------------------------------- explorations (notebook 03)
# Panels like the lesson's (one guard, static PNG for pages without a kernel) whose Run
# computes with dqlesson.explorations (batched runs) and keeps the result in ``panel.result``.


def _explore_slider(description, low, high, step, value, log=False, unit=""):
    style = dict(description=f"{description}{unit}", value=value, continuous_update=False,
                 style={"description_width": "110px"}, layout=widgets.Layout(width="420px"))
    if log:
        return widgets.FloatLogSlider(min=math.log10(low), max=math.log10(high), step=step, base=10,
                                      readout_format=".3g", **style)
    return widgets.FloatSlider(min=low, max=high, step=step, readout_format=".3f", **style)


def _explore_panel(name, title, sliders, compute, draw, *, figsize, ncols=1):
    """A :class:`Panel` with a Run button whose run is ``compute(**values) -> (result, note)``
    followed by ``draw(result, axes)`` into one off-screen figure; runs once on creation. The
    last good result stays in ``panel.result`` when a run fails."""
    view = drawing.FigureView(figsize=figsize, ncols=ncols, freeze=False)
    panel = Panel(name, title, sliders, [view], run=True)
    panel.result = None

    def simulate():
        result, note = compute(**panel.values())
        view.reset()
        draw(result, view.axes)
        panel.result = result
        panel._say(note)

    panel.simulate = simulate
    panel._guard(panel.run)
    return panel


def gain_sampling_panel(robot=None, theta0=explorations.LESSON_THETA0, td=explorations.LESSON_TD):
    """The η–τ map of the lesson's closed loop (computed once) and the run at the chosen (η, τ)."""
    robot = OneDofPlanarRobot(1.0) if robot is None else robot
    gain_map = explorations.gain_sampling_map(np.geomspace(10, 5000, 50), np.geomspace(1e-4, 1e-2, 40),
                                              robot=robot, theta0=theta0, td=td)
    sliders = dict(eta=_explore_slider("gain η", 10, 5000, 0.01, 200.0, log=True, unit=" [1/s]"),
                   tau=_explore_slider("sampling τ", 1e-4, 1e-2, 0.01, 1e-3, log=True, unit=" [s]"))

    def compute(eta, tau):
        run = closed_loop_position_control(robot, theta0, td, eta=eta, tau=tau, max_iterations=gain_map.max_iterations)
        state = "converged" if run.converged else "did not converge"
        return run, f"ητ = {eta * tau:.3g}: {state} after {run.iterations} steps"

    def draw(run, axes):
        drawing.plot_gain_sampling_map(gain_map, axes[0], point=(run.eta, run.tau))
        drawing.plot_error_norm(run, axes[1], title=f"η = {run.eta:.3g} 1/s, τ = {run.tau:.3g} s")

    panel = _explore_panel("gain-sampling", "Sampling time and gain", sliders, compute, draw,
                           figsize=(10, 3.8), ncols=2)
    panel.gain_map = gain_map
    return panel


def final_point_panel():
    """Where the 1-DoF robot ends, over initial angle and target direction, for a chosen |t_d|."""
    grid = np.linspace(-math.pi, math.pi, 121)
    sliders = dict(distance=_explore_slider("target |t_d|", 0.05, 2.5, 0.05, 0.8, unit=" [m]"))

    def compute(distance):
        final_map = explorations.final_point_map(grid, grid, distance=distance)
        return final_map, (f"{np.count_nonzero(final_map.stuck)} of {final_map.stuck.size} runs stopped at "
                           f"the farthest point; the band of such starts is ±"
                           f"{explorations.stuck_half_width(distance):.2g} rad wide")

    def draw(final_map, axes):
        drawing.plot_final_point_map(final_map, axes)

    return _explore_panel("final-point", "Where does the 1-DoF robot go?", sliders, compute, draw,
                          figsize=(9, 3.8), ncols=2)


def singularity_panel():
    """The homework robot: pseudo-inverse against damped pseudo-inverse, over the manipulability map."""
    robot = TwoDofPlanarRobot(1.0, 1.0)
    grid = np.linspace(-math.pi, math.pi, 121)
    w = explorations.manipulability(robot, np.stack(np.meshgrid(grid, grid), axis=-1))
    sliders = dict(damping=_explore_slider("damping λ", 0.01, 0.5, 0.01, 0.1, unit=" [m]"),
                   target_y=_explore_slider("target y", 1.5, 2.5, 0.01, 2.0, unit=" [m]"))

    def compute(damping, target_y):
        batch = explorations.damping_comparison(damping, target_y, robot=robot)
        speeds = np.abs(batch.theta_dot).max(axis=(0, 2))
        return batch, (f"largest joint speed: {speeds[0]:.3g} rad/s with J⁺, {speeds[1]:.3g} rad/s damped; "
                       f"final error {batch.error_norm[-1, 0]:.3g} m and {batch.error_norm[-1, 1]:.3g} m")

    def draw(batch, axes):
        drawing.plot_manipulability_map(grid, grid, w, axes[0], paths=[batch.run(0).theta, batch.run(1).theta],
                                        labels=["pseudo-inverse", "damped"])
        drawing.plot_damping_comparison(batch, axes[1:])

    return _explore_panel("singularity", "Singularities of the 2-DoF robot", sliders, compute, draw,
                          figsize=(13, 3.6), ncols=3)


def redundancy_panel(robot=None, td=(0.6, 1.2, 0.0)):
    """A 3-DoF chain from a chosen initial posture (and a reference one) to one target."""
    robot = PlanarRobot([1.0, 0.7, 0.5]) if robot is None else robot
    reference = np.linspace(0.3, 0.9, robot.dof)  # a bent arm (stretched would start on a singularity)
    sliders = {f"theta{i + 1}": _explore_slider(f"θ{i + 1}(0)", -math.pi, math.pi, 0.01, value, unit=" [rad]")
               for i, value in enumerate([1.5, -1.0, -1.0][:robot.dof])}

    def compute(**theta):
        start = np.array([theta[f"theta{i + 1}"] for i in range(robot.dof)])
        batch = closed_loop_position_control_batch(robot, np.stack([reference, start]), td)
        n = [explorations.null_space(robot, batch.final_theta[b])[0] for b in range(2)]
        return batch, (f"final postures {np.round(batch.final_theta[0], 3)} and {np.round(batch.final_theta[1], 3)} rad; "
                       f"null-space directions there {np.round(n[0], 3)} and {np.round(n[1], 3)}")

    def draw(batch, axes):
        drawing.plot_posture_runs(robot, batch, axes[0])

    return _explore_panel("redundancy", "Redundancy: three joints for a two-dimensional task", sliders,
                          compute, draw, figsize=(5, 5))
