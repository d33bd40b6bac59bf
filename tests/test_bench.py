"""The benchmark's baseline is the same algorithm as the controller (else its ratio means nothing)."""
import numpy as np

from dqlesson import bench
from dqlesson.control import closed_loop_position_control
from dqlesson.robots import OneDofPlanarRobot


def test_plain_float_baseline_takes_the_controllers_steps():
    robot = OneDofPlanarRobot(1.0)
    rng = np.random.default_rng(5)
    for theta0, tx, ty in zip(rng.uniform(-3, 3, 20), rng.uniform(-2, 2, 20), rng.uniform(-2, 2, 20)):
        run = closed_loop_position_control(robot, float(theta0), (tx, ty, 0.0))
        assert bench.plain_float_closed_loop(float(theta0), (tx, ty, 0.0)) == run.iterations


def test_benchmark_rows_run():
    rows = bench.controller_rows(rounds=1, min_time=0.001)
    assert [name for name, _, _ in rows][0].startswith("plain-float")
    assert all(seconds > 0 for _, seconds, _ in rows)
