"""Benchmark: ``python -m dqlesson.bench`` prints costs as ratios against baselines measured
in the same run (never used as a timed test).

Baseline: the lesson's closed-loop controller for the 1-DoF robot written as a plain
Python-float loop with the closed-form kinematics (cos, sin, J⁺ = Jᵀ/l1²).
"""
from __future__ import annotations

import math
import time

from .control import closed_loop_position_control, open_loop_velocity_control
from .robots import OneDofPlanarRobot, TwoDofPlanarRobot

LESSON_CLOSED = dict(theta0=1.38841, td=(0.16, -0.78, 0.0))
LESSON_OPEN = dict(theta0=-3.58, td_dot=(3.29, 3.7, 3.5))


def plain_float_closed_loop(theta1, td, l1=1.0, eta=200.0, tau=0.001, threshold=0.01, max_iterations=10_000):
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


def per_step(function, steps_of, repeat=7, min_time=0.2):
    """Best time per step in seconds of ``function()`` (which returns its own step count)."""
    best = math.inf
    for _ in range(repeat):
        runs, start = 0, time.perf_counter()
        while True:
            steps = steps_of(function())
            runs += 1
            elapsed = time.perf_counter() - start
            if elapsed > min_time / repeat:
                break
        best = min(best, elapsed / (runs * steps))
    return best


def controller_rows():
    robot = OneDofPlanarRobot(1.0)
    robot.kinematics  # compile before timing
    base = per_step(lambda: plain_float_closed_loop(1.38841, (0.16, -0.78, 0.0)), lambda n: n)
    rows = [("plain-float closed-form loop, 1-DoF (baseline)", base, base)]
    cases = [
        ("closed loop, 1-DoF, compiled (default)",
         lambda: closed_loop_position_control(robot, **LESSON_CLOSED)),
        ("open loop, 1-DoF, compiled (default)",
         lambda: open_loop_velocity_control(robot, **LESSON_OPEN)),
        ("closed loop, 1-DoF, DQ products + numpy pinv per step",
         lambda: closed_loop_position_control(robot, **LESSON_CLOSED, kinematics="dq")),
    ]
    two = TwoDofPlanarRobot(1.0, 1.0)
    two.kinematics
    cases.append(("closed loop, 2-DoF homework, compiled",
                  lambda: closed_loop_position_control(two, (0.0, math.pi / 2), (0.0, 2.0, 0.0))))
    for name, f in cases:
        rows.append((name, per_step(f, lambda run: run.iterations), base))
    return rows


def main():
    print("Controller cost per step (ratio = time / baseline, same run)")
    print(f"{'case':58s} {'us/step':>9s} {'ratio':>7s}")
    for name, seconds, base in controller_rows():
        print(f"{name:58s} {seconds * 1e6:9.2f} {seconds / base:7.2f}")


if __name__ == "__main__":
    main()
