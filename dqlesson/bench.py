"""Benchmark: ``python -m dqlesson.bench`` prints costs as ratios against baselines measured
in the same run (never used as a timed test).

Baseline: the lesson's closed-loop controller for the 1-DoF robot written as a plain
Python-float loop with the closed-form kinematics (cos, sin, J⁺ = Jᵀ/l1²). Also: batched
runs against the same runs one at a time, the symbolic derivation for n = 1 … 7 links, and
every panel's response to a drag or a click against its floor (the PNG encoding of what it
shows, plus the computation for a run), measured right after each action, and lesson 8's three
panels' Run against the unconstrained QP run (``python -m dqlesson.bench part4``: those alone), and lesson
8's constrained walls run against the dqrobotics wheel's loop (``python -m dqlesson.bench qp``).

Each bench imports what it times inside its function: the ``dqrobotics`` wheel (a test dependency,
absent from a student's environment), the panels and Part 4's QP runs load only when their rows run.
"""
from __future__ import annotations

import dataclasses
import functools
import math
import statistics
import time
import warnings

import numpy as np
from sympy.core.cache import clear_cache as _clear_sympy_cache

from . import dq, kinematics, lessons
from .control import closed_loop_position_control, closed_loop_position_control_batch, open_loop_velocity_control
from .kinematics import derive_from_scratch
from .lessons import part1 as lesson
from .planar import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot
from .symbolic import joint_symbols, length_symbols

LESSON_CLOSED = dict(theta0=lesson.CLOSED_LOOP_THETA0_SLIDER.value, td=lesson.CLOSED_LOOP_TD)
LESSON_OPEN = dict(theta0=lesson.OPEN_LOOP_THETA0_SLIDER.value, td_dot=lesson.OPEN_LOOP_VELOCITY)
HOMEWORK_TASK = dict(theta0=lesson.HOMEWORK_THETA0, td=lesson.HOMEWORK_TD)


def plain_float_closed_loop(theta1, td, l1=lesson.L1, eta=lesson.ETA, tau=lesson.TAU, threshold=lesson.THRESHOLD,
                            max_iterations=lesson.MAX_ITERATIONS):
    """The baseline: the same loop with floats and closed-form kinematics only. Returns steps."""
    tx, ty, tz = td
    old = None
    for k in range(max_iterations):
        c, s = math.cos(theta1), math.sin(theta1)
        ex, ey, ez = l1 * c - tx, l1 * s - ty, -tz
        theta1_dot = -eta * (-s * ex + c * ey) / l1
        theta1 += tau * theta1_dot
        if old is not None and math.sqrt(((ex - old[0]) / tau) ** 2 + ((ey - old[1]) / tau) ** 2
                                         + ((ez - old[2]) / tau) ** 2) <= threshold:
            return k + 1
        old = (ex, ey, ez)
    return max_iterations


def wheel_closed_loop(steps, theta0, td, l1=lesson.L1, eta=lesson.ETA, tau=lesson.TAU, final=False):
    """The same loop with the DQ Robotics wheel (``steps`` steps, no stopping rule), as its lessons write it:
    ``fkm``, ``translation``, ``pose_jacobian``, ``translation_jacobian`` and numpy's pinv each step. Returns
    the steps (``final``: the joint value after them [rad])."""
    from dqrobotics import DQ, translation, vec4
    from dqrobotics.robot_modeling import DQ_Kinematics, DQ_SerialManipulatorDH

    robot = _wheel_robot(l1, DQ_SerialManipulatorDH)
    target, q = DQ([0.0, *td]), np.array([theta0])
    for _ in range(steps):
        x = robot.fkm(q)
        Jt = DQ_Kinematics.translation_jacobian(robot.pose_jacobian(q), x)
        q = q + tau * (-eta * np.linalg.pinv(Jt) @ vec4(translation(x) - target))
    return float(q[0]) if final else steps


@functools.lru_cache(maxsize=None)
def _wheel_robot(l1, make):
    return make(np.array([[0.0], [0.0], [l1], [0.0], [0.0]]))  # one revolute link of length l1 along x


#: The issue's figures on its machine: the float loop's step [s] and the target for the fixed cost per call [s];
#: the bench prints the fixed cost in float-loop steps too, a figure a loaded machine slows as much as the floor.
ISSUE_FLOAT_STEP, FIXED_COST_TARGET = 0.38e-6, 20e-6


def per_call_rows(step_counts=(1, 10, 100), rounds=7, min_time=0.04):
    """Seconds per call of the lesson's closed loop cut to runs of 1, 10 and 100 steps (``max_iterations``),
    each measured right after the float loop of the same length (best of ``rounds``), and the fixed cost
    per call: the one-step call less the per-step cost fitted on the 10- and 100-step calls.

    Returns ``(rows, fixed, base)``: rows ``(steps, seconds per call, float loop seconds per call)``, the
    fixed cost [s] and the float loop's step [s]."""
    robot = OneDofPlanarRobot(lesson.L1)
    theta0, td = LESSON_CLOSED["theta0"], LESSON_CLOSED["td"]
    calls = {n: functools.partial(closed_loop_position_control, robot, theta0, td, threshold=1e-300, max_iterations=n)
             for n in step_counts}
    floats = {n: functools.partial(plain_float_closed_loop, theta0, td, threshold=-1.0, max_iterations=n)
              for n in step_counts}
    calls[step_counts[0]]()  # compile before timing
    best, base = {n: math.inf for n in step_counts}, {n: math.inf for n in step_counts}
    for _ in range(rounds):
        for n in step_counts:
            base[n] = min(base[n], _once(floats[n], lambda _: 1, min_time))
            best[n] = min(best[n], _once(calls[n], lambda _: 1, min_time))
    step = (best[step_counts[-1]] - best[step_counts[-2]]) / (step_counts[-1] - step_counts[-2])
    float_step = (base[step_counts[-1]] - base[step_counts[-2]]) / (step_counts[-1] - step_counts[-2])
    return [(n, best[n], base[n]) for n in step_counts], best[step_counts[0]] - step_counts[0] * step, float_step


def print_per_call(rows, fixed, float_step, out=print):
    out("\nThe lesson's closed loop per call, cut to n steps (max_iterations = n), against the float loop of n steps")
    out(f"{'steps':>5s} {'us/call':>9s} {'float us/call':>14s} {'ratio':>6s}")
    for n, seconds, base in rows:
        out(f"{n:5d} {seconds * 1e6:9.2f} {base * 1e6:14.2f} {seconds / base:6.2f}")
    steps, target = fixed / float_step, FIXED_COST_TARGET / ISSUE_FLOAT_STEP
    out(f"fixed cost per call {fixed * 1e6:.2f} us = {steps:.0f} float-loop steps of this run "
        f"(target < {FIXED_COST_TARGET * 1e6:.0f} us, {target:.0f} steps of the issue's {ISSUE_FLOAT_STEP * 1e6:.2f} us: "
        f"{'met' if steps < target else 'MISSED'})")


def _once(function, steps_of, min_time):
    """Seconds per step of ``function()`` repeated for at least ``min_time`` seconds."""
    runs, steps, start = 0, 0, time.perf_counter()
    while True:
        steps += steps_of(function())
        runs += 1
        elapsed = time.perf_counter() - start
        if elapsed > min_time:
            return elapsed / steps


def controller_rows(rounds=7, min_time=0.04):
    """Per-step times of the controllers and of the baseline, measured in alternation (each
    case right after the baseline, best of ``rounds``) so that a busy machine slows both."""
    robot = OneDofPlanarRobot(lesson.L1)
    two = TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS)
    for r in (robot, two):  # compile before timing
        closed_loop_position_control(r, [0.1] * r.dof, (0.5, 0.5, 0.0), max_iterations=2)
    baseline = (lambda: plain_float_closed_loop(LESSON_CLOSED["theta0"], LESSON_CLOSED["td"]), lambda n: n)
    cases = [
        ("closed loop, 1-DoF, compiled (default)",
         lambda: closed_loop_position_control(robot, **LESSON_CLOSED)),
        ("open loop, 1-DoF, compiled (default)",
         lambda: open_loop_velocity_control(robot, **LESSON_OPEN)),
        ("closed loop, 1-DoF, DQ products + numpy pinv per step",
         lambda: closed_loop_position_control(robot, **LESSON_CLOSED, kinematics="methods")),
        ("closed loop, 2-DoF homework, compiled (vs the 1-DoF baseline)",
         lambda: closed_loop_position_control(two, **HOMEWORK_TASK)),
    ]
    steps = closed_loop_position_control(robot, **LESSON_CLOSED).iterations
    try:
        wheel_closed_loop(1, **LESSON_CLOSED)
        cases.append(("closed loop, 1-DoF, the DQ Robotics wheel's loop (same steps)",
                      lambda: wheel_closed_loop(steps, **LESSON_CLOSED)))
    except ImportError:  # no wheel: no row for it
        pass
    best = {name: math.inf for name, _ in cases}
    base = math.inf
    for _ in range(rounds):
        for name, f in cases:
            base = min(base, _once(*baseline, min_time))
            best[name] = min(best[name], _once(f, lambda run: run if isinstance(run, int) else run.iterations,
                                               min_time))
    return [("plain-float closed-form loop, 1-DoF (baseline)", base, base)] + \
        [(name, best[name], base) for name, _ in cases]


def batch_row(runs=10_000, sample=500, seed=0):
    """Seconds for ``runs`` 1-DoF closed-loop runs (η = 200, τ = 1 ms) batched, and one at a time.

    Random θ0 in [−π, π], targets in [−2, 2]². The one-at-a-time time is measured on the first
    ``sample`` runs and extrapolated by the number of steps (runs differ in length).
    """
    rng = np.random.default_rng(seed)
    theta0 = rng.uniform(-math.pi, math.pi, runs)
    td = np.c_[rng.uniform(-2, 2, (runs, 2)), np.zeros(runs)]
    robot = OneDofPlanarRobot(lesson.L1)
    closed_loop_position_control_batch(robot, theta0[:2], td[:2])  # compile before timing
    best = math.inf
    for _ in range(3):
        start = time.perf_counter()
        batch = closed_loop_position_control_batch(robot, theta0, td, eta=lesson.ETA, tau=lesson.TAU)
        best = min(best, time.perf_counter() - start)
    start = time.perf_counter()
    for b in range(sample):
        closed_loop_position_control(robot, theta0[b], td[b], eta=lesson.ETA, tau=lesson.TAU)
    single = (time.perf_counter() - start) * batch.iterations.sum() / batch.iterations[:sample].sum()
    return best, single, batch


def derivation_rows(max_dof=7):
    """Seconds to derive FKM + Jacobian (+ pseudo-inverse) from scratch for n = 1 … max_dof
    (without the warning and the progress line a slow derivation shows a student)."""
    slow, kinematics.SLOW_DERIVATION_DOF = kinematics.SLOW_DERIVATION_DOF, math.inf
    try:
        return _derivation_rows(max_dof)
    finally:
        kinematics.SLOW_DERIVATION_DOF = slow


def _clear_caches():
    """Forget what earlier work left to reuse: sympy's expression cache and dqlesson's unit proofs."""
    _clear_sympy_cache()
    dq._proved_unit.cache_clear()


def _derivation_rows(max_dof):
    rows = []
    for n in range(1, max_dof + 1):
        _clear_caches()  # sympy's expression cache would carry work over from n - 1 and from the first timing
        start = time.perf_counter()
        robot, q = PlanarRobot(length_symbols(n)), joint_symbols(n)
        robot.fkm(q)
        robot.translation_jacobian(q)
        fkm_jacobian = time.perf_counter() - start
        _clear_caches()
        start = time.perf_counter()
        derive_from_scratch(n)  # not the stored expressions
        rows.append((n, fkm_jacobian, time.perf_counter() - start))
    return rows


@dataclasses.dataclass(frozen=True)
class PanelRow:
    """One panel action measured n times: medians of its latency and of its floor [s], the
    median and the largest of their ratios (each action against its own floor), the target
    ratio, and how many of the n renders had to draw a new background (a time range or a
    kind of plot the panel had not shown before)."""

    panel: str
    action: str
    latency: float
    floor: float
    ratio: float
    worst: float
    target: float
    new_backgrounds: int
    n: int


def _encode_seconds(views):
    """The floor of showing these views: PNG-encoding their pixels, as the panel does."""
    from .drawing import encode_png

    start = time.perf_counter()
    for view in views:
        encode_png(view.figure.canvas)
    return time.perf_counter() - start


def _measure(name, action, panel, steps, *, run, target, views=None):
    """Latency of each step (a callable that moves sliders and clicks or drags), against its
    floor measured right after it: encoding the PNGs it showed, plus the computation for a Run."""
    views = panel.views if views is None else views
    drawn = sum(view.backgrounds_drawn for view in views)
    latencies, floors = [], []
    for step in steps:
        start = time.perf_counter()
        step()
        latencies.append(time.perf_counter() - start)
        if panel.error:
            raise RuntimeError(f"the {name} panel failed: {panel.error}")
        floors.append(_encode_seconds(views) + (panel.timings["compute"] if run else 0.0))
    ratios = [latency / floor for latency, floor in zip(latencies, floors)]
    return PanelRow(name, action, statistics.median(latencies), statistics.median(floors), statistics.median(ratios),
                    max(ratios), target, sum(view.backgrounds_drawn for view in views) - drawn, len(steps))


def _slide(panel, name, values):
    slider = panel.sliders[name]
    return [functools.partial(setattr, slider, "value", float(v)) for v in values]


def _run_clicks(panel, settings):
    def step(values):
        for name, value in values.items():
            panel.sliders[name].value = value
        panel.run_button.click()
    return [functools.partial(step, values) for values in settings]


#: A student's closed-loop session: new targets (in reach, beyond it, on the circle), new gains
#: and starts, and back to the lesson's settings; every click is a different run.
CLOSED_LOOP_SESSION = [dict(tx=0.5), dict(eta=100.0), dict(tx=2.0, ty=2.0), dict(eta=400.0), dict(theta1=-1.0),
                       dict(tx=0.6, ty=0.8), dict(eta=50.0), dict(tx=-1.5, ty=0.3), dict(eta=200.0, theta1=0.5),
                       dict(tx=0.16, ty=-0.78, theta1=1.38841), dict(eta=800.0), dict(eta=200.0, tx=0.0, ty=1.2)]


def panel_rows(repeat=20, only=None):
    """Every panel's response, measured in-process (the kernel side of a click or a drag):
    slider → new image for the live panels (target: 4 × the PNG encoding), Run controller →
    new images for the controller and exploration panels (target: 3 × their computation plus
    the PNG encoding), frame slider → new frame. ``only``: the panel names to measure (all)."""
    from . import widgets  # the panels draw off-screen (no pyplot, no backend to choose)
    from .widgets import part2 as panels2, part3 as panels3

    sweep = np.linspace(0.05, 0.95, repeat)
    homework = dict(robot=TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS), theta0=lesson.HOMEWORK_THETA0,
                    td=lesson.HOMEWORK_TD[:2])

    def live(name, make, slider_name, spec):
        panel = make()
        values = spec.low + sweep * (spec.high - spec.low)
        yield _measure(name, f"slider {slider_name}", panel, _slide(panel, slider_name, values), run=False, target=4)
        panel.close()

    def run(name, make, session, frames=False):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # e.g. the gain map's own runs beyond the stability limit
            panel = make()
        yield _measure(name, "Run controller", panel, _run_clicks(panel, session), run=True, target=3)
        if frames:
            shown = np.linspace(0, panel.frame.max, repeat).round().astype(int)[::-1]
            yield _measure(name, "frame slider", panel, [functools.partial(setattr, panel.frame, "value", int(i))
                                                         for i in shown], run=False, target=4, views=panel.views[:1])
        panel.close()

    cases = [
        ("FKM", lambda: live("FKM", widgets.fkm_panel, "theta1", lesson.FKM_THETA_SLIDER)),
        ("IKM", lambda: live("IKM", widgets.ikm_panel, "tx", lesson.IKM_TX_SLIDER)),
        ("DKM", lambda: live("DKM", widgets.dkm_panel, "theta1", lesson.DKM_THETA_SLIDER)),
        ("IDKM", lambda: live("IDKM", widgets.idkm_panel, "theta1", lesson.IDKM_THETA_SLIDER)),
        ("open loop", lambda: run("open loop", widgets.open_loop_panel,
                                  [dict(theta1=0.5), dict(vx=-2.0), dict(vz=0.0), dict(theta1=-3.58, vx=3.29, vz=3.5),
                                   dict(vy=-4.0), dict(theta1=2.0), dict(vy=3.7), dict(theta1=-3.58)], frames=True)),
        ("closed loop", lambda: run("closed loop", widgets.closed_loop_panel, CLOSED_LOOP_SESSION)),
        ("homework closed loop", lambda: run(
            "homework closed loop", lambda: widgets.closed_loop_panel(**homework),
            [dict(ty=1.5), dict(theta1=0.3), dict(tx=1.0, ty=1.0), dict(eta=100.0), dict(theta2=-1.0), dict(ty=2.5),
             dict(ty=2.0, tx=0.0, theta1=0.0, theta2=math.pi / 2, eta=200.0), dict(tx=-1.2)])),
        ("gain-sampling map", lambda: run(
            "gain-sampling map", widgets.gain_sampling_panel,
            [dict(eta=400.0), dict(tau=0.002), dict(eta=1000.0), dict(tau=0.0005), dict(eta=2400.0, tau=0.001),
             dict(eta=200.0)])),
        ("final-point map", lambda: run("final-point map", widgets.final_point_panel,
                                        [dict(distance=1.5), dict(distance=0.3)])),
        ("singularity", lambda: run(
            "singularity", widgets.singularity_panel,
            [dict(damping=0.2), dict(target_y=2.05), dict(damping=0.05), dict(target_y=1.8), dict(damping=0.1),
             dict(target_y=2.0)])),
        ("redundancy", lambda: run(
            "redundancy", widgets.redundancy_panel,
            [dict(theta1=-0.5), dict(theta2=2.0), dict(theta3=1.0), dict(theta1=1.5, theta2=-1.0, theta3=-1.0)])),
        ("Part 2 FKM", lambda: live("Part 2 FKM", panels2.dh_fkm_panel, "theta1", lessons.part2.FKM_Q_SLIDER[0])),
        ("Part 2 pose control", lambda: run(
            "Part 2 pose control", panels2.pose_control_panel,
            [dict(tx=1.0), dict(eta=10.0), dict(gamma=-0.5), dict(q1=0.3), dict(tau=0.02), dict(ty=-1.0)], frames=True)),
        ("Part 3 posture", lambda: live("Part 3 posture", panels3.posture_panel, "theta", lessons.part3.POSTURE_SLIDER)),
        ("Part 3 damping", lambda: run(
            "Part 3 damping", panels3.damping_panel,
            [dict(damping=0.1), dict(damping=0.01), dict(damping=0.5), dict(damping=1e-6), dict(damping=1.0)],
            frames=True)),
    ]
    unknown = set(only or ()) - {name for name, _ in cases}
    if unknown:
        raise ValueError(f"no such panel: {sorted(unknown)}; the panels are {[name for name, _ in cases]}")
    return [row for name, case in cases if only is None or name in only for row in case()]


def print_panel_rows(rows):
    print("\nPanels: latency in-process (what the kernel spends on a drag or a click) against its floor, measured")
    print("right after each action: encoding the PNGs it shows (+ the run's own computation for Run controller).")
    print("ratio = median over the actions of latency / floor; worst = the largest; new bg = renders that drew a")
    print("new background (a time range or plot the panel had not shown yet).")
    print(f"{'panel':22s} {'action':16s} {'latency ms':>10s} {'floor ms':>9s} {'ratio':>6s} {'worst':>6s} "
          f"{'target':>6s} {'new bg':>7s}")
    for r in rows:
        status = "" if r.ratio <= r.target else "  MISSED"
        print(f"{r.panel:22s} {r.action:16s} {r.latency * 1e3:10.1f} {r.floor * 1e3:9.1f} {r.ratio:6.2f} {r.worst:6.2f} "
              f"{r.target:6.0f} {r.new_backgrounds:4d}/{r.n:<2d}{status}")


def main():
    print("Controller cost per step (ratio = time / baseline, same run)")
    print(f"{'case':64s} {'us/step':>9s} {'ratio':>7s}")
    for name, seconds, base in controller_rows():
        target = "  (target <= 5)" + ("" if seconds / base <= 5 else " MISSED") if "(default)" in name else ""
        print(f"{name:64s} {seconds * 1e6:9.2f} {seconds / base:7.2f}{target}")
    print_per_call(*per_call_rows())

    batched, single, batch = batch_row()
    print(f"\nBatched runs: {batch.size} closed-loop runs of the 1-DoF robot, eta = 200, tau = 1 ms,")
    print("random theta0 in [-pi, pi] and targets in [-2, 2]^2 "
          f"({batch.iterations.sum()} steps, {np.count_nonzero(batch.converged)} converged)")
    print(f"  batched (one call)      {batched:8.3f} s   (target <= 1 s: {'met' if batched <= 1 else 'MISSED'})")
    print(f"  one at a time           {single:8.3f} s   (500 runs timed, extrapolated by steps)")
    print(f"  ratio one-at-a-time / batched {single / batched:6.1f}")
    print(f"  batched cost per run-step {batched / batch.iterations.sum() * 1e6:.2f} us "
          f"(plain-float loop per step: see the baseline row above)")

    print("\nSymbolic derivation from scratch (n links)")
    print(f"{'n':>3s} {'fkm + Jacobian [s]':>19s} {'derive [s]':>22s}")
    for n, fkm_jacobian, derive in derivation_rows():
        print(f"{n:3d} {fkm_jacobian:19.2f} {derive:22.2f}")

    print_panel_rows(panel_rows())
    robotics_bench()
    part4_bench()
    qp_bench()


def robotics_bench(rounds=3, out=print):
    """Lessons 6–7 (:mod:`dqlesson.robotics`): the 7-DoF run of 101 steps, the student's loop over the controller
    and the nine-controller comparison (both conditions), each against the dqrobotics wheel's loop for the same
    runs in the same session (best of ``rounds``, alternated). Prints and returns rows (case, seconds, wheel s)."""
    from .lessons.part3 import CONDITIONS, DOF, ETA, HOMEWORK_DAMPINGS, LENGTHS, SAMPLES, TARGET, TAU
    from .robotics import DQ, ControlObjective, DQ_PseudoinverseController, planar_robot_dh, pseudoinverse_control_run, vec4
    robot, td, dampings = planar_robot_dh(LENGTHS), vec4(DQ([0.0, *TARGET])), list(HOMEWORK_DAMPINGS)
    try:
        from dqrobotics.robot_control import ControlObjective as WheelObjective
        from dqrobotics.robot_control import DQ_PseudoinverseController as WheelController
        from dqrobotics.robot_modeling import DQ_SerialManipulatorDH as WheelDH
    except ImportError:
        WheelController = None

    def loop(controller, objective, theta0, damping):  # the lessons' loop, 101 steps
        controller.set_control_objective(objective)
        controller.set_gain(ETA)
        controller.set_damping(damping)
        q = np.full(DOF, theta0)
        for _ in range(SAMPLES):
            q = q + TAU * controller.compute_setpoint_control_signal(q, td)

    def wheel(conditions):
        for theta0, damping in conditions:
            loop(WheelController(WheelDH(robot.dh)), WheelObjective.Translation, theta0, damping)

    nine = [(theta0, d) for theta0 in CONDITIONS.values() for d in dampings]
    cases = [
        ("7-DoF, 101 steps, lambda = 1: pseudoinverse_control_run", [(0.0, 1.0)],
         lambda: pseudoinverse_control_run(robot, [0.0] * DOF, td, ControlObjective.Translation, gain=ETA, damping=1.0)),
        ("7-DoF, 101 steps, lambda = 1: the loop over DQ_PseudoinverseController", [(0.0, 1.0)],
         lambda: loop(DQ_PseudoinverseController(robot), ControlObjective.Translation, 0.0, 1.0)),
        ("9 dampings x 2 conditions, batched (2 calls)", nine,
         lambda: [pseudoinverse_control_run(robot, [theta0] * DOF, td, ControlObjective.Translation, gain=ETA,
                                            damping=dampings) for theta0 in CONDITIONS.values()]),
        ("9 dampings x 2 conditions, one run at a time (18 calls; no target)", nine,
         lambda: [pseudoinverse_control_run(robot, [theta0] * DOF, td, ControlObjective.Translation, gain=ETA,
                                            damping=d) for theta0, d in nine]),
    ]
    cases[0][2]()  # warm up
    rows = []
    for name, conditions, f in cases:
        best, base = math.inf, math.inf
        for _ in range(rounds):
            start = time.perf_counter()
            f()
            best = min(best, time.perf_counter() - start)
            if WheelController is not None:
                start = time.perf_counter()
                wheel(conditions)
                base = min(base, time.perf_counter() - start)
        rows.append((name, best, base))
    out("\nLessons 6-7 (dqlesson.robotics): seconds, against the dqrobotics wheel's loop for the same runs "
        "(same session, best of %d)" % rounds)
    out(f"{'case':72s} {'s':>7s} {'wheel s':>8s} {'ratio':>6s} {'<= 1 s':>7s}")  # ratio = s / wheel s
    for name, best, base in rows:
        target = "-" if "no target" in name else "met" if best <= 1 else "MISSED"
        out(f"{name:72s} {best:7.3f} {base:8.3f} {best / base:6.2f} {target:>7s}")
    if WheelController is None:
        out("(dqrobotics is not installed: no wheel baseline; pip install dqrobotics)")
    return rows


#: A Part 4 panel's Run may cost this many times the same QP steps without constraints (issue 29's floor).
PANEL_RUN_TARGET = 3.0


def part4_bench(rounds=3, out=print):
    """Lesson 8's three panels (:mod:`dqlesson.widgets.part4`): CPU seconds (``time.process_time``) of each
    one's Run (the 401 constrained QP steps, the distances, the frame notes, the drawing) against its floor,
    the same 401 QP steps without constraints (:func:`dqlesson.robotics.qp_control_run` alone) in the same
    session (best of ``rounds``, alternated). Prints a row per panel and returns ``{name: (run s, floor s)}``."""
    from .lessons import part4 as task
    from .homework.part4 import lesson_robot
    from .robotics import DQ, qp_control_run, vec4
    from .widgets import part4 as panels

    cases = {"joint limits": (panels.joint_limit_panel, "joint_limits", task.JOINT_LIMITS_START,
                              task.JOINT_LIMITS_TARGET),
             "walls": (panels.walls_panel, "walls", task.WALLS_START, task.WALLS_TARGET),
             "entry sphere": (panels.entry_sphere_panel, "entry_sphere", task.SPHERE_START, task.SPHERE_TARGET)}

    def seconds(function):
        start = time.process_time()
        function()
        return time.process_time() - start

    found = {}
    out(f"\nLesson 8's panels, Run (CPU s, best of {rounds}), against the same {task.SAMPLES} QP steps unconstrained")
    out(f"{'panel':14s} {'Run s':>7s} {'floor s':>8s} {'ratio':>6s} {'<= ' + format(PANEL_RUN_TARGET, 'g') + 'x':>7s}")
    for name, (make, scenario, start, target) in cases.items():
        robot, q0, td = lesson_robot(scenario), np.full(task.DOF, start), vec4(DQ([0.0, *target]))
        panel = make()       # its first run, untimed: the figures' backgrounds drawn
        best, base = math.inf, math.inf
        try:
            for _ in range(rounds):
                best = min(best, seconds(panel.run))
                base = min(base, seconds(lambda: qp_control_run(robot, q0, td, gain=task.ETA,
                                                                damping=task.DAMPING, tau=task.TAU,
                                                                horizon=task.HORIZON)))
        finally:
            panel.close()
        found[name] = (best, base)
        met = "met" if best <= PANEL_RUN_TARGET * base else "MISSED"
        out(f"{name:14s} {best:7.3f} {base:8.3f} {best / base:6.2f} {met:>7s}")
    return found


def _wheel_walls_run(task):
    """Lesson 8's walls run with the dqrobotics wheel, as its Python lesson writes it: per step, every link
    end's point-to-plane rows (its translation Jacobian padded to n columns), the wheel's QP controller."""
    import dqrobotics as dq
    from dqrobotics.robot_control import ControlObjective, DQ_ClassicQPController
    from dqrobotics.robot_modeling import DQ_Kinematics, DQ_SerialManipulatorDH
    from dqrobotics.solvers import DQ_QuadprogSolver
    from dqrobotics.utils import DQ_Geometry
    n = task.DOF
    robot = DQ_SerialManipulatorDH(np.array([[0.0] * n, [0.0] * n, list(task.LENGTHS), [0.0] * n, [0.0] * n]))
    planes = [dq.DQ([0.0, *normal]) + dq.E_ * offset for normal, offset in task.WALLS]
    solver = DQ_QuadprogSolver()
    controller = DQ_ClassicQPController(robot, solver)
    controller.set_control_objective(ControlObjective.Translation)
    controller.set_gain(task.ETA)
    controller.set_damping(task.DAMPING)
    q, td = np.full(n, task.WALLS_START), dq.DQ([0.0, *task.WALLS_TARGET]).vec4()
    for _ in range(task.SAMPLES):
        W, w = [], []
        for i in range(n):
            x, J = robot.fkm(q, i), robot.pose_jacobian(q, i)
            Jt = np.hstack([DQ_Kinematics.translation_jacobian(J, x), np.zeros((4, n - i - 1))])
            t = dq.translation(x)
            for plane in planes:
                W.append(-DQ_Kinematics.point_to_plane_distance_jacobian(Jt, t, plane).ravel())
                w.append(task.ETA_D * DQ_Geometry.point_to_plane_distance(t, plane))
        controller.set_inequality_constraint(np.array(W), np.array(w))
        q = q + task.TAU * controller.compute_setpoint_control_signal(q, td)
    return q


def qp_bench(rounds=2, out=print):
    """Lesson 8's 401-step walls run (:func:`dqlesson.robotics.qp_control_run` with
    :func:`dqlesson.constraints.joint_plane_constraint`) against the dqrobotics wheel's loop for the same run, in
    the same session (CPU seconds, best of ``rounds``, alternated), and the final q of both. Prints and returns
    ``(dqlesson s, wheel s)``; the wheel's column is None without dqrobotics."""
    from .lessons import part4 as task
    from .homework.part4 import lesson_robot, wall_planes
    from .constraints import joint_plane_constraint
    from .robotics import DQ, qp_control_run, vec4

    robot, planes = lesson_robot("walls"), wall_planes()
    q0, td = np.full(task.DOF, task.WALLS_START), vec4(DQ([0.0, *task.WALLS_TARGET]))

    def ours():
        return qp_control_run(robot, q0, td, gain=task.ETA, damping=task.DAMPING, tau=task.TAU,
                              horizon=task.HORIZON,
                              constraints=lambda q: joint_plane_constraint(robot, q, planes, task.ETA_D)).q_final

    def timed(function):
        start = time.process_time()
        result = function()
        return time.process_time() - start, result

    try:
        import dqrobotics  # noqa: F401
        wheel = lambda: _wheel_walls_run(task)        # noqa: E731
    except ImportError:
        wheel = None
    best, best_wheel, gap = math.inf, math.inf, None
    for _ in range(rounds):
        seconds, q_ours = timed(ours)
        best = min(best, seconds)
        if wheel is not None:
            seconds, q_wheel = timed(wheel)
            best_wheel, gap = min(best_wheel, seconds), float(np.max(np.abs(q_ours - q_wheel)))
    out(f"\nLesson 8's walls run, {task.SAMPLES} QP steps with 14 VFI rows (CPU s, best of {rounds}), against the "
        "dqrobotics wheel's loop")
    if wheel is None:
        out(f"{best:8.3f} s   (dqrobotics is not installed: no wheel baseline)")
        return best, None
    out(f"{'dqlesson s':>11s} {'wheel s':>8s} {'ratio':>6s} {'max |q_final - wheel|':>22s}")
    out(f"{best:11.3f} {best_wheel:8.3f} {best / best_wheel:6.2f} {gap:22.2e}")
    return best, best_wheel


if __name__ == "__main__":
    import sys
    if sys.argv[1:] == ["part4"]:       # python -m dqlesson.bench part4: lesson 8's panels alone
        part4_bench()
    elif sys.argv[1:] == ["qp"]:        # python -m dqlesson.bench qp: lesson 8's run against the wheel alone
        qp_bench()
    else:
        main()
