"""Benchmark: ``python -m dqlesson.bench`` prints costs as ratios against baselines measured
in the same run (never used as a timed test).

Baseline: the lesson's closed-loop controller for the 1-DoF robot written as a plain
Python-float loop with the closed-form kinematics (cos, sin, J⁺ = Jᵀ/l1²). Also: batched
runs against the same runs one at a time, the symbolic derivation for n = 1 … 7 links, and
the time from a slider change to a re-rendered figure in a panel.
"""
from __future__ import annotations

import math
import time

import numpy as np
from sympy.core.cache import clear_cache

from . import lesson
from .control import closed_loop_position_control, closed_loop_position_control_batch, open_loop_velocity_control
from .kinematics import derive
from .robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot
from .symbolic import joint_symbols, length_symbols

LESSON_CLOSED = dict(theta0=lesson.CLOSED_LOOP_THETA0.value, td=(*(s.value for s in lesson.CLOSED_LOOP_TD), 0.0))
LESSON_OPEN = dict(theta0=lesson.OPEN_LOOP_THETA0.value, td_dot=tuple(s.value for s in lesson.OPEN_LOOP_TD_DOT))
HOMEWORK = dict(theta0=lesson.HOMEWORK_THETA0, td=lesson.HOMEWORK_TD)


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
         lambda: closed_loop_position_control(two, **HOMEWORK)),
    ]
    best = {name: math.inf for name, _ in cases}
    base = math.inf
    for _ in range(rounds):
        for name, f in cases:
            base = min(base, _once(*baseline, min_time))
            best[name] = min(best[name], _once(f, lambda run: run.iterations, min_time))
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
    """Seconds to derive FKM + Jacobian (+ pseudo-inverse) from scratch for n = 1 … max_dof."""
    rows = []
    for n in range(1, max_dof + 1):
        clear_cache()  # sympy's expression cache would carry work over from n - 1 and from the first timing
        start = time.perf_counter()
        robot, q = PlanarRobot(length_symbols(n)), joint_symbols(n)
        robot.fkm(q)
        robot.translation_jacobian(q)
        fkm_jacobian = time.perf_counter() - start
        clear_cache()
        start = time.perf_counter()
        derive.__wrapped__(n)  # bypass the lru_cache
        rows.append((n, fkm_jacobian, time.perf_counter() - start))
    return rows


def slider_row(repeat=10):
    """Best seconds from a slider change to a re-rendered figure (FKM panel), and from a
    **Run controller** click to the redrawn closed-loop panel (lesson defaults)."""
    from . import widgets  # the panels draw off-screen (no pyplot, no backend to choose)

    panel = widgets.fkm_panel()
    slider = panel.sliders["theta1"]
    best_slider = math.inf
    for x in np.linspace(slider.min, slider.max, repeat + 1)[1:]:
        before = panel.output.value
        start = time.perf_counter()
        slider.value = float(x)  # the handler redraws synchronously
        elapsed = time.perf_counter() - start
        if panel.output.value == before or panel.error:
            raise RuntimeError(f"the FKM panel did not redraw: {panel.error}")
        best_slider = min(best_slider, elapsed)
    panel = widgets.closed_loop_panel()
    best_run = math.inf
    for _ in range(max(3, repeat // 3)):
        start = time.perf_counter()
        panel.run_button.click()
        best_run = min(best_run, time.perf_counter() - start)
    if panel.error:
        raise RuntimeError(f"the closed-loop panel failed: {panel.error}")
    return best_slider, best_run


def main():
    print("Controller cost per step (ratio = time / baseline, same run)")
    print(f"{'case':64s} {'us/step':>9s} {'ratio':>7s}")
    for name, seconds, base in controller_rows():
        print(f"{name:64s} {seconds * 1e6:9.2f} {seconds / base:7.2f}")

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

    slider, run = slider_row()
    print("\nPanels (in-process, without the browser's round trip):")
    print(f"  FKM slider change -> re-rendered figure     {slider * 1e3:7.1f} ms (best of 10)")
    print(f"  Run controller click -> closed-loop panel   {run * 1e3:7.1f} ms (lesson defaults, best of 3)")


if __name__ == "__main__":
    main()
