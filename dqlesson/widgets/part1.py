r"""The lesson's panels, one per section: forward, inverse, differential and inverse
differential kinematics (live sliders), open- and closed-loop control (**Run controller**).

Each factory reads its defaults from :mod:`dqlesson.lessons.part1`, computes with the package
(robots, kinematics, control) and only formats the numbers it gets back;
:func:`closed_loop_report` turns a closed-loop run into sentences:

>>> from dqlesson.control import closed_loop_position_control
>>> from dqlesson.planar import OneDofPlanarRobot
>>> robot = OneDofPlanarRobot(1.0)
>>> closed_loop_report(robot, closed_loop_position_control(robot, 0.0, (0.0, 2.0, 0.0)))[1]
"Target (0.0000, 2.0000) m is out of this robot's reach: settled at the nearest reachable point (0.0000, 1.0000) m, distance 1.0000 m from the target."
"""
from __future__ import annotations

import dataclasses
import html
import math

import numpy as np

from .. import drawing
from ..argcheck import check_vector
from ..control import (SPEED_GROWTH, approach_rate, closed_loop_outcome, closed_loop_position_control,
                       open_loop_velocity_control)
from ..kinematics import resolve_velocity
from ..lessons.part1 import (CLOSED_LOOP_ETA_SLIDER, CLOSED_LOOP_TD_SLIDER, CLOSED_LOOP_THETA0_SLIDER,
                             DKM_THETA_DOT_SLIDER, DKM_THETA_SLIDER, FKM_THETA_SLIDER, IDKM_THETA_SLIDER,
                             IDKM_VELOCITY_SLIDER, IKM_TX_SLIDER, IKM_TY_SLIDER, L1, MAX_ITERATIONS,
                             OPEN_LOOP_TD_DOT_SLIDER, OPEN_LOOP_THETA0_SLIDER, PLOT_LIMITS, T_FINAL, TAU, THRESHOLD)
from ..planar import OneDofPlanarRobot
from .panel import Panel, Readout, slider

__all__ = ["fkm_panel", "ikm_panel", "dkm_panel", "idkm_panel", "open_loop_panel", "closed_loop_panel",
           "closed_loop_report"]

#: Frames of a run's animation at the most (each is one PNG sent to the browser).
MAX_FRAMES = 100
#: Length of the open loop's velocity arrows [m per m/s].
VELOCITY_ARROW_SCALE = 0.2
#: The controller panels' robot figures: their titles stay, the sample shown is named beside
#: the frame slider (and in the picture for pages without a kernel).
OPEN_LOOP_TITLE, CLOSED_LOOP_TITLE = "The run: robot, path, velocities", "The run: robot, path, target"
#: For a robot longer than the lesson's, the target sliders span ± this many times its reach.
TARGET_SPAN = 1.5
#: The closed-loop robot figure shows the target sliders' range times this (a target at the
#: end of a slider is not cut by the axes).
TARGET_MARGIN = 1.1
#: The inverse differential kinematics panel shows ± this many times the reach [m]: close
#: enough that a velocity of 0.2 m/s is a visible arrow (longer ones are cut at the edge).
IDKM_ZOOM = 1.6
#: The error plot's fixed layout: room below it for a legend of up to four lines.
ERROR_MARGINS = dict(left=0.15, right=0.95, top=0.93, bottom=0.36)
#: The error plot's log axis starts here [m]: the stopping rule ends a run near
#: threshold / η ≥ 1e-5 m, so little of interest lies below, and one range for every run
#: lets the cached backgrounds serve runs of any target (only the time axis varies).
ERROR_FLOOR = 1e-6
#: Backgrounds a controller panel's plot keeps (one per time range and kind of legend).
PLOT_BACKGROUNDS = 8
#: Sizes [in] of the panels' figures (at :func:`~dqlesson.drawing.views.panel_dpi`, 100 px per
#: inch at scale 1): a robot beside a plot takes about 950 px of the notebook's width, and a
#: controller panel with its controls fits a 768-px-tall screen.
ROBOT_FIGSIZE, PLOT_FIGSIZE, PAIR_FIGSIZE = (3.9, 3.9), (5.6, 3.9), (9.4, 4.2)


# ---------------------------------------------------------------------- sliders and their values
def _robot(robot):
    return OneDofPlanarRobot(L1) if robot is None else robot


def _joint_values(robot, values, name, spec):
    """One value per joint (the spec's default for None), checked: a tuple of floats."""
    return check_vector([spec.value] * robot.dof if values is None else values, robot.dof, name)


def _joint_sliders(robot, spec, values, *, name="theta", symbol="θ", unit="rad", continuous=True, per_second=False):
    """Sliders ``theta1 … thetan`` (``name``, with ``_dot`` names for velocities) labelled ``θ1 [rad] …``
    (``dθ1/dt [rad/s]`` with ``per_second``)."""
    values = _joint_values(robot, values, name, spec)
    suffix, rate = name.removeprefix("theta"), "/dt" if per_second else ""
    return {f"theta{i}{suffix}": slider(spec, f"{symbol}{i}{rate} [{unit}]", v, continuous=continuous)
            for i, v in enumerate(values, start=1)}


def _legend_below(ax, below=0.14, **kwargs):
    """The legend of a robot figure below its axes (``below`` axes heights under them, clear of
    the x label): it never covers the robot or its arrows."""
    return ax.legend(loc="upper center", bbox_to_anchor=(0.5, -below), frameon=False, **kwargs)


#: How the v_z mark at the tip reads: out of the page (⊙) for v_z > 0, into it (⊗) for v_z < 0.
OUT_OF_PAGE, INTO_PAGE = r"$\odot$", r"$\otimes$"


def _vz_size(vz):
    """The v_z mark's size [pt]: 0 for v_z = 0, growing with |v_z| (24 pt at 1 m/s)."""
    return 24.0 * min(abs(float(vz)), 2.0)


def _vector_sliders(prefix, specs, values, unit, continuous=True):
    """Sliders ``<prefix>x``, ``<prefix>y`` (, ``<prefix>z``) from specs, labelled ``vx [m/s]`` …"""
    values = [s.value for s in specs] if values is None else check_vector(values, len(specs), prefix, f" in {unit}")
    return {f"{prefix}{axis}": slider(spec, f"{prefix}{axis} [{unit}]", v, continuous=continuous)
            for axis, spec, v in zip("xyz", specs, values)}


def _values(sliders):
    """name -> value of sliders (before the panel that will own them exists)."""
    return {name: s.value for name, s in sliders.items()}


def _joints(values, robot, suffix=""):
    """The joint values ``theta1{suffix} … thetan{suffix}`` of a panel's values, as a float array."""
    return np.array([values[f"theta{i}{suffix}"] for i in range(1, robot.dof + 1)])


def _number(value, decimals=4):
    """A readout's number: ``decimals`` places, and never "-0.0000" (a negative that rounds to 0).

    >>> _number(-1e-9), _number(-0.5)
    ('0.0000', '-0.5000')
    """
    text = f"{value:.{decimals}f}"
    return text[1:] if text.startswith("-") and float(text) == 0 else text


def numbers_text(values, decimals=4):
    """Numbers as a tuple, ``(0.1600, -0.7800)`` (plain text: also what closed_loop_report prints)."""
    return "(" + ", ".join(_number(v, decimals) for v in values) + ")"


# ---------------------------------------------------------------------- live panels
def fkm_panel(robot=None, theta=None, *, theta_slider=FKM_THETA_SLIDER, limits=PLOT_LIMITS):
    r"""Forward kinematics: a θ slider per joint (lesson: θ1 ∈ [−8, 8], −2.28 rad) redrawing
    the robot live, and the translation :math:`t = \operatorname{translation}(\underline{x})`.

    ``theta``: the sliders' start values (default the spec's). ``panel.state``:
    ``theta`` (n,) [rad] and ``position`` (3,), the end effector [m].
    """
    robot = _robot(robot)
    sliders = _joint_sliders(robot, theta_slider, theta)
    view = drawing.FigureView(figsize=ROBOT_FIGSIZE)
    artist = drawing.RobotArtist(robot, _joints(_values(sliders), robot), view.ax, limits=limits,
                                 title="The robot at θ (forward kinematics)")
    view.animate(*artist.artists)

    def compute(values):
        theta_ = _joints(values, robot)
        t = robot.fkm(theta_)
        position = robot.joint_positions(theta_)[-1]
        return Readout([f"t = fkm(θ) = {html.escape(str(t)) if t != 0 else '0'} m"
                        f" &nbsp; (x, y, z) = {numbers_text(position)} m"], state={"theta": theta_, "position": position})

    def draw(readout):
        artist.set_theta(readout.state["theta"])

    return Panel("fkm", "Forward kinematics", sliders, [view], compute=compute, draw=draw, live=True)


def ikm_panel(robot=None, tx=None, ty=None, *, tx_slider=IKM_TX_SLIDER, ty_slider=IKM_TY_SLIDER, limits=PLOT_LIMITS):
    r"""Inverse kinematics of the 1-DoF robot: a tx slider (θ1 = arccos(tx/l1)) and a ty
    slider (θ1 = arcsin(ty/l1)), each drawing the robot at its solution (solid) and at the
    other solution (faint), with the chosen coordinate as a dotted line. Lesson: both in
    [−1, 1] m, defaults 0.02 and −0.16. A value beyond the reach gives a message.

    ``panel.state``: ``solutions``, ``{"tx": (theta, other) or None, "ty": ...}`` [rad] (None:
    out of reach), and ``targets``, ``{"tx": value, "ty": value}`` [m].
    """
    robot = _robot(robot)
    if not hasattr(robot, "ikm_branches"):
        raise TypeError(f"ikm_panel needs a robot with ikm_tx/ikm_ty (a OneDofPlanarRobot), got {robot!r}")
    sliders = {"tx": slider(tx_slider, "tx [m]", tx), "ty": slider(ty_slider, "ty [m]", ty)}
    view = drawing.FigureView(figsize=PAIR_FIGSIZE, ncols=2)

    def solve(name, value):
        try:
            theta, other = robot.ikm_branches(name, value)
        except ValueError as exc:
            return None, (f"<span style='color:#b00020'>by {name} = {value:g} m: no solution — "
                          f"{html.escape(str(exc))}</span>")
        t = robot.joint_positions(theta)[-1]
        solution = (f"by {name} = {value:g} m: θ1 = {drawing.IKM_FORMULA[name]} = {_number(theta)} rad → "
                    f"t = {numbers_text(t)} m; ")
        if _number(theta) == _number(other):  # at the reach the two solutions are one
            return (theta, other), solution + "the two solutions coincide here (the arm along that axis)"
        return (theta, other), solution + f"the other solution, θ1 = {_number(other)} rad, gives the same {name}"

    def compute(values):
        solved = {name: solve(name, values[name]) for name in ("tx", "ty")}
        return Readout([line for _, line in solved.values()],
                       state={"solutions": {name: s for name, (s, _) in solved.items()},
                              "targets": {name: values[name] for name in ("tx", "ty")}})

    def draw(readout):
        with view.update():
            for ax, (name, solution) in zip(view.axes, readout.state["solutions"].items()):
                drawing.plot_ikm(robot, name, readout.state["targets"][name], *(solution or (None, None)), ax,
                                 limits=limits)

    return Panel("ikm", "Inverse kinematics", sliders, [view], compute=compute, draw=draw, live=True)


def dkm_panel(robot=None, theta=None, theta_dot=None, *, theta_slider=DKM_THETA_SLIDER,
              theta_dot_slider=DKM_THETA_DOT_SLIDER, limits=PLOT_LIMITS):
    r"""Differential kinematics: θ and θ̇ sliders per joint (lesson: θ1 = −3.15 rad in [−8, 8],
    θ̇1 = 0.36 rad/s in [−1, 1]); shows :math:`\dot t = J_t(\theta)\dot\theta` as numbers and
    as an arrow at the end effector (1 m per m/s).

    ``panel.state``: ``theta``, ``theta_dot`` (n,), ``jacobian`` (3, n), ``t_dot`` (3,) [m/s] and
    ``position`` (3,), the arrow's start [m].
    """
    robot = _robot(robot)
    sliders = _joint_sliders(robot, theta_slider, theta)
    # "dθ1/dt", not "θ̇1": on a projector the dot over θ is lost and θ̇1 reads as θ1
    sliders.update(_joint_sliders(robot, theta_dot_slider, theta_dot, name="theta_dot", symbol="dθ", unit="rad/s",
                                  per_second=True))
    view = drawing.FigureView(figsize=ROBOT_FIGSIZE)
    start = _joints(_values(sliders), robot)
    artist = drawing.RobotArtist(robot, start, view.ax, limits=limits, title="End-effector velocity ṫ = J θ̇")
    arrow = drawing.plot_velocity_arrow(robot, start, np.zeros(3), view.ax, label="ṫ (1 m per m/s)")
    _legend_below(view.ax)
    view.animate(*artist.artists, arrow)

    def compute(values):
        theta_, theta_dot_ = _joints(values, robot), _joints(values, robot, "_dot")
        J = np.asarray(robot.translation_jacobian(theta_), dtype=float)
        t_dot = J @ theta_dot_  # the lesson's ṫ = J θ̇, shown as it is written
        return Readout(
            ["J<sub>t</sub>(θ) = " + " ".join(f"{numbers_text(column)}<sup>T</sup>" for column in J.T)
             + (" (one column per joint)" if J.shape[1] > 1 else "") + " m/rad",
             f"ṫ = J<sub>t</sub> θ̇ = {numbers_text(t_dot)} m/s, ‖ṫ‖ = {np.linalg.norm(t_dot):.4f} m/s"],
            state={"theta": theta_, "theta_dot": theta_dot_, "jacobian": J, "t_dot": t_dot,
                   "position": robot.joint_positions(theta_)[-1]})

    def draw(readout):
        artist.set_theta(readout.state["theta"])
        drawing.move_arrow(arrow, readout.state["position"], readout.state["t_dot"])

    return Panel("dkm", "Differential kinematics", sliders, [view], compute=compute, draw=draw, live=True)


def idkm_panel(robot=None, theta=None, velocity=None, *, theta_slider=IDKM_THETA_SLIDER,
               velocity_sliders=IDKM_VELOCITY_SLIDER, limits=None):
    r"""Inverse differential kinematics: θ and requested task velocity (vx, vy, vz) sliders
    (lesson: θ1 = −1.06 rad, v = (−0.19, 0.74, −0.71) m/s in [−1, 1]); shows
    :math:`\dot\theta = J_t^+ v`, the part the robot realises, :math:`J_t J_t^+ v`, and the
    part the pseudo-inverse discards, :math:`(I - J_t J_t^+) v`, as numbers and arrows.

    ``panel.state``: ``theta`` (n,), ``v`` (3,), ``theta_dot`` (n,) [rad/s], ``realised`` and
    ``discarded`` (3,) [m/s] (:func:`dqlesson.kinematics.resolve_velocity`), ``position`` (3,) [m].
    """
    robot = _robot(robot)
    limits = IDKM_ZOOM * float(robot.reach) if limits is None else limits
    sliders = _joint_sliders(robot, theta_slider, theta)
    sliders.update(_vector_sliders("v", velocity_sliders, velocity, "m/s"))
    view = drawing.FigureView(figsize=(ROBOT_FIGSIZE[0], ROBOT_FIGSIZE[1] + 0.9))
    start = _joints(_values(sliders), robot)
    artist = drawing.RobotArtist(robot, start, view.ax, limits=limits, title="What J⁺ makes of a requested v")
    zero = np.zeros(3)
    arrows = {
        "v": drawing.plot_velocity_arrow(robot, start, zero, view.ax, color=drawing.REQUESTED_COLOR,
                                         label="requested v (its xy part)"),
        "realised": drawing.plot_velocity_arrow(robot, start, zero, view.ax, color=drawing.REALISED_COLOR,
                                                label="realised J J⁺ v"),
        "discarded": drawing.plot_velocity_arrow(robot, start, zero, view.ax, color=drawing.DISCARDED_COLOR,
                                                 label="discarded (I − J J⁺) v", ls="--"),
    }
    # v_z, perpendicular to the drawing: a mark at the tip, ⊙ out of the page or ⊗ into it, sized by |v_z|
    vz_mark, = view.ax.plot([np.nan], [np.nan], linestyle="none", marker=OUT_OF_PAGE, color=drawing.REQUESTED_COLOR,
                            markersize=12, label="requested v$_z$: ⊙ out of, ⊗ into the page")
    _legend_below(view.ax, below=0.2)
    view.animate(*artist.artists, *arrows.values(), vz_mark)

    def compute(values):
        theta_ = _joints(values, robot)
        v = np.array([values[f"v{axis}"] for axis in "xyz"])
        J = np.asarray(robot.translation_jacobian(theta_), dtype=float)
        theta_dot, realised, discarded = resolve_velocity(J, v)
        return Readout(
            [f"θ̇ = J<sub>t</sub><sup>+</sup> v = {numbers_text(theta_dot)} rad/s",
             f"realised J<sub>t</sub> θ̇ = {numbers_text(realised)} m/s (along the circle the end effector can move on)",
             f"discarded (I − J<sub>t</sub>J<sub>t</sub><sup>+</sup>) v = {numbers_text(discarded)} m/s: its xy part"
             f" points along the link, and v<sub>z</sub> = {v[2]:g} m/s is perpendicular to the plane the robot"
             " moves in — no joint motion makes either"],
            state={"theta": theta_, "v": v, "theta_dot": theta_dot, "realised": realised, "discarded": discarded,
                   "position": robot.joint_positions(theta_)[-1]})

    def draw(readout):
        state = readout.state
        artist.set_theta(state["theta"])
        drawing.move_arrow(arrows["v"], state["position"], state["v"])
        drawing.move_arrow(arrows["realised"], state["position"], state["realised"])
        # the discarded part starts where the realised one ends: together they make v
        drawing.move_arrow(arrows["discarded"], state["position"] + state["realised"], state["discarded"])
        vz = state["v"][2]
        vz_mark.set_data([state["position"][0]], [state["position"][1]])
        vz_mark.set_marker(OUT_OF_PAGE if vz >= 0 else INTO_PAGE)
        vz_mark.set_markersize(_vz_size(vz))
        vz_mark.set_visible(vz != 0)

    return Panel("idkm", "Inverse differential kinematics", sliders, [view], compute=compute, draw=draw, live=True)


# ---------------------------------------------------------------------- controller panels
def open_loop_panel(robot=None, theta0=None, td_dot=None, *, tau=TAU, t_final=T_FINAL,
                    theta_slider=OPEN_LOOP_THETA0_SLIDER, velocity_sliders=OPEN_LOOP_TD_DOT_SLIDER,
                    max_frames=MAX_FRAMES, limits=PLOT_LIMITS):
    r"""Open-loop task-space velocity control. Sliders θ (lesson: θ1 = −3.58 rad in [−8, 8])
    and the desired velocity (vx, vy, vz) = (3.29, 3.7, 3.5) m/s in [−5, 5] take effect on
    **Run controller**; shows the run as a scrub-able animation (≤ ``max_frames`` frames,
    desired velocity gray and achieved green, 0.2 m per m/s) and the desired against the
    achieved velocity for x, y and z. ``panel.trajectory`` is the last run."""
    robot = _robot(robot)
    sliders = _joint_sliders(robot, theta_slider, theta0, continuous=False)
    sliders.update(_vector_sliders("v", velocity_sliders, td_dot, "m/s", continuous=False))
    animation = drawing.TrajectoryAnimation(robot, theta=_joints(_values(sliders), robot), limits=limits,
                                            max_frames=max_frames, velocity_scale=VELOCITY_ARROW_SCALE,
                                            title=OPEN_LOOP_TITLE, figsize=ROBOT_FIGSIZE)
    velocity_view = drawing.FigureView(figsize=PLOT_FIGSIZE, nrows=3, sharex=True)
    animation.add_time_cursor(velocity_view, *velocity_view.axes)

    def compute(values):
        run = open_loop_velocity_control(robot, _joints(values, robot), [values[f"v{axis}"] for axis in "xyz"],
                                         tau=tau, t_final=t_final)
        gap = run.velocity_gap
        return Readout([f"Ran {run.iterations} steps (t = 0 … {run.time[-1]:g} s, τ = {tau:g} s). "
                        f"The achieved velocity misses the desired one by {gap.min():.3f} … {gap.max():.3f} m/s: "
                        "the end effector can only move along its circle, never along the link or along z."],
                       trajectory=run)

    def draw(readout):
        with velocity_view.update() as axes:
            drawing.plot_velocities(readout.trajectory, axes)

    return Panel("open-loop", "Open-loop task-space velocity control", sliders, [animation.view, velocity_view],
                 compute=compute, draw=draw, animation=animation)


def _missing_for_closed_loop(robot):
    """The exception that says what a robot lacks for the closed-loop panel, or None: the panel
    draws it (``dof``, ``joint_positions``) and judges its runs (``reach`` [m],
    ``nearest_reachable_point``), before any run starts."""
    needed = {"dof": "its number of joints", "reach": "l1 + l2 + … in m",
              "joint_positions": "joint_positions(theta): the base, joints and end effector, shape (n + 1, 3)",
              "nearest_reachable_point": "nearest_reachable_point(point): the reachable point nearest to a target"}
    try:
        missing = [f"{name} ({what})" for name, what in needed.items() if not hasattr(robot, name)]
        if not missing:
            float(robot.reach), robot.joint_positions([0.0] * int(robot.dof))
    except (Exception, SystemExit) as exc:  # noqa: BLE001 - the student's code: said, never raised
        return TypeError(f"{type(robot).__name__} failed while the panel read it: {type(exc).__name__}: {exc}")
    if missing:
        return TypeError(f"{type(robot).__name__} has no {', no '.join(missing)}: the closed-loop panel needs them "
                         "to draw the robot and to say where a run ended. Subclass "
                         "dqlesson.planar.PlanarRobot (it has them all), or add them.")
    return None


def _failed_panel(name, title, error):
    """A panel that shows only ``error`` (an exception): what a factory gives for a robot it cannot use."""
    def compute(values):
        raise error

    return Panel(name, title, {}, [], compute=compute, draw=lambda readout: None, live=True)


def _target_slider(robot):
    """The lesson's target slider (±2 m), widened to ±TARGET_SPAN·reach for a longer robot."""
    spec = CLOSED_LOOP_TD_SLIDER[0]
    span = max(spec.high, TARGET_SPAN * float(robot.reach))
    return dataclasses.replace(spec, low=-span, high=span)


def closed_loop_panel(robot=None, theta0=None, td=None, eta=None, tau=TAU, threshold=THRESHOLD,
                      max_iterations=MAX_ITERATIONS, *, theta_slider=CLOSED_LOOP_THETA0_SLIDER, target_slider=None,
                      eta_slider=CLOSED_LOOP_ETA_SLIDER, max_frames=MAX_FRAMES, limits=None):
    r"""Closed-loop task-space position control for any planar robot.

    Sliders: one θ per joint (lesson: θ1 = 1.38841 rad in [−π, π]), the target tx, ty
    (lesson (0.16, −0.78) m in ±2 m, or ±1.5·reach for a longer robot; ``target_slider``
    replaces that range) and the gain η (lesson 200 1/s in [10, 1000]); they take effect on
    **Run controller**. Shows the run as a scrub-able animation with the target marked, the
    error on a log scale against its first-order prediction at the rate that applies
    (:func:`dqlesson.drawing.plot_error`), and a message: the steps to converge, where the
    robot settled for a target out of its reach, why it did not settle within
    ``max_iterations`` steps, that its joint speeds blew up (then the run is chaotic and is
    never called settled, :attr:`~dqlesson.control.RunOutcome.blew_up`), or why it did not move
    (an equilibrium that is not the target, the centre of a circular workspace) — a start on
    the target is said as such.

    ``panel.trajectory`` is the last run, ``panel.state["outcome"]`` its
    :class:`~dqlesson.control.RunOutcome`.
    """
    robot = _robot(robot)
    problem = _missing_for_closed_loop(robot)
    if problem is not None:  # shown in a panel, not raised from the cell: the student sees what to add
        return _failed_panel("closed-loop", "Closed-loop task-space position control", problem)
    target_slider = _target_slider(robot) if target_slider is None else target_slider
    limits = TARGET_MARGIN * target_slider.high if limits is None else limits  # a target at the edge stays in view
    target = [s.value for s in CLOSED_LOOP_TD_SLIDER] if td is None else check_vector(tuple(td)[:2], 2, "td", " in m")
    sliders = _joint_sliders(robot, theta_slider, theta0, continuous=False)
    sliders.update(_vector_sliders("t", (target_slider, target_slider), target, "m", continuous=False))
    sliders["eta"] = slider(eta_slider, "η [1/s]", eta, continuous=False)
    animation = drawing.TrajectoryAnimation(robot, theta=_joints(_values(sliders), robot), limits=limits,
                                            max_frames=max_frames, title=CLOSED_LOOP_TITLE,
                                            figsize=(ROBOT_FIGSIZE[0], ROBOT_FIGSIZE[1] + 0.25))
    # which × is which: the target (blue) and the end effector (black), and the path; in one row
    # (the panel with its controls stays within a 768-px projector under JupyterLab's bars)
    from matplotlib.lines import Line2D

    effector = Line2D([], [], marker="x", ls="none", color="black", ms=9, mew=2, label="end effector")
    path = Line2D([], [], **{**drawing.runs.PATH_STYLE, "label": "path"})
    _legend_below(animation.view.ax, handles=[animation.target, effector, path], ncols=3, fontsize="small",
                  handlelength=1.2, columnspacing=1.0)
    error_view = drawing.FigureView(figsize=PLOT_FIGSIZE, margins=ERROR_MARGINS, max_backgrounds=PLOT_BACKGROUNDS)
    error_view.tile(error_view.ax.xaxis)  # the time axis follows each run
    animation.add_time_cursor(error_view, error_view.ax)
    # the largest error: from the farthest start to the farthest target of the sliders
    ylim = (ERROR_FLOOR, drawing.decades([float(robot.reach) + math.sqrt(2) * target_slider.high])[1])

    def compute(values):
        run = closed_loop_position_control(robot, _joints(values, robot), (values["tx"], values["ty"], 0.0),
                                           eta=values["eta"], tau=tau, threshold=threshold,
                                           max_iterations=max_iterations)
        outcome = closed_loop_outcome(robot, run)
        return Readout(closed_loop_report(robot, run, outcome), state={"outcome": outcome}, trajectory=run)

    def draw(readout):
        with error_view.update() as (ax,):
            drawing.plot_error(readout.trajectory, ax, robot=robot, ylim=ylim)

    return Panel("closed-loop", "Closed-loop task-space position control", sliders, [animation.view, error_view],
                 compute=compute, draw=draw, animation=animation)


#: A run that did not settle is "still approaching" (too few steps, not unstable) when its
#: first-order step ητ' (:func:`dqlesson.control.approach_rate`) is below this.
SLOW_STEP = 0.05


def _slow_step(robot, run, outcome):
    """ητ' of a run that did not settle because each step is tiny (None otherwise)."""
    if outcome.converged or outcome.blew_up or not outcome.moved or run.eta is None:
        return None
    try:
        rate, _ = approach_rate(robot, run.td, run.eta)
    except Exception:  # noqa: BLE001 - a student's robot: no claim rather than a wrong one
        return None
    step = rate * run.tau
    return step if step < SLOW_STEP and run.error_norm[-1] < run.error_norm[0] else None


def _report(outcome, td, slow=None):
    """Sentences on a :class:`~dqlesson.control.RunOutcome` of a run towards ``td`` (``slow``:
    the ητ' of :func:`_slow_step`, for a run that was only too slow)."""
    at = f"end effector at {numbers_text(outcome.final_t[:2])} m"
    steps = f"{outcome.iterations} steps (t = 0 … {outcome.last_time:.3f} s)"
    error = f"error ‖t̃‖ = {outcome.distance:.4g} m"
    nearest = f"{numbers_text(outcome.nearest[:2])} m"
    why_still = ("J<sup>+</sup>t̃ = 0 here: the error is perpendicular to every direction the end effector can "
                 "move, so the controller commands no motion")
    if outcome.started_on_target:
        return [f"Started on the target: {error} at t = 0 s, so there was nothing to do "
                f"(the stopping rule ended the run after {outcome.iterations} steps)."]
    if outcome.equidistant:
        lines = [f"{'Did not move in' if not outcome.moved else 'Stopped after'} {steps}: {at}, {error}. "
                 f"The target {numbers_text(td[:2])} m is the centre of the circle the end effector can reach: "
                 f"every point of the circle is {outcome.gap:.4f} m from it, so no motion brings it nearer "
                 "and the controller commands none."]
        return lines
    if not outcome.moved:
        lines = [f"Did not move in {steps}: {at}, {error}. {why_still} — an equilibrium of the loop that is not "
                 "the target (as when the arm points straight away from the target, or is folded onto itself). "
                 "Start from a slightly different θ: then the controller can turn the arm towards the target."]
    elif outcome.blew_up:
        ended = "the stopping rule happened to hold after" if outcome.converged else "it did not settle within"
        lines = [f"The joint speeds blew up (up to {outcome.peak_speed:.3g} rad/s, more than {SPEED_GROWTH:g} times "
                 "those of the first step): near a fully stretched or folded arm the pseudo-inverse divides by a "
                 "vanishing singular value. From there on the run is chaotic — where it ends, and whether the "
                 f"stopping rule ever holds, depend on rounding: here {ended} {steps}, {at}, {error}. "
                 "The damped pseudo-inverse keeps them bounded; so does a target well inside the reach."]
    elif outcome.equilibrium:
        lines = [f"Stopped after {steps} at an equilibrium that is not the target: {at}, {error}. {why_still}."]
    elif outcome.converged:
        where = "not at the target" if outcome.out_of_reach else "at the target"
        lines = [f"Stopped after {steps} (the stopping rule held), {where}: {at}, {error}."]
    elif slow is not None:
        lines = [f"Did not settle within {steps}, still approaching: {at}, {error}. With ητ' = {slow:.3g} each "
                 f"step closes only about {100 * slow:.2g} % of the error, too little for {outcome.iterations} "
                 "steps: a larger η (or a longer sampling time τ) gets there in fewer steps."]
    else:
        lines = [f"Did not settle within {steps}: {at}, {error}. "
                 "Try a smaller η, or a target inside the reach (near a fully stretched or folded "
                 "arm the pseudo-inverse asks for very large joint velocities)."]
    if outcome.out_of_reach:
        where = ("settled at the nearest reachable point" if outcome.at_nearest
                 else "where this run ended says nothing about the nearest reachable point" if outcome.blew_up
                 else "it is not at the nearest reachable point")
        lines.append(f"Target {numbers_text(td[:2])} m is out of this robot's reach: {where} "
                     f"{nearest}, distance {outcome.gap:.4f} m from the target.")
    elif not outcome.at_nearest and (outcome.equilibrium or not outcome.moved):
        lines.append(f"The target {numbers_text(td[:2])} m is within reach.")
    return lines


def closed_loop_report(robot, run, outcome=None):
    """Sentences on a closed-loop run of ``robot``: converged or not, and where for a target out
    of reach (``outcome``, :func:`dqlesson.control.closed_loop_outcome` of the run, in words; computed
    here when None). What the closed-loop panel prints."""
    outcome = closed_loop_outcome(robot, run) if outcome is None else outcome
    return _report(outcome, run.td, _slow_step(robot, run, outcome))
