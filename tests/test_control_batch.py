"""Batched controllers: run b of a batch is the one-at-a-time run, stop rule and all."""
import math
import warnings

import numpy as np
import pytest

from dqlesson import vec3
from dqlesson.control import (StabilityWarning, closed_loop_position_control, closed_loop_position_control_batch,
                              open_loop_velocity_control, open_loop_velocity_control_batch)
from dqlesson.robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

RNG = np.random.default_rng(2024)
FIELDS = ("time", "theta", "theta_dot", "t", "t_dot", "error")


def assert_same_run(batch_run, single):
    assert batch_run.iterations == single.iterations
    assert batch_run.converged == single.converged
    for field in FIELDS + ("td_dot", "td", "final_theta"):
        a, b = getattr(batch_run, field), getattr(single, field)
        if b is None:
            assert a is None, field
        else:
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-12, err_msg=field)
    assert (batch_run.tau, batch_run.eta, batch_run.threshold) == (single.tau, single.eta, single.threshold)


def random_targets(B, radius):
    """Targets in the plane up to ``radius`` (beyond the reach too) with some z."""
    return np.c_[RNG.uniform(-radius, radius, (B, 2)), RNG.uniform(-0.3, 0.3, B)]


@pytest.mark.parametrize("robot", [OneDofPlanarRobot(1.0), OneDofPlanarRobot(0.7), TwoDofPlanarRobot(1.0, 0.5),
                                   TwoDofPlanarRobot(1.0, 1.0), PlanarRobot([0.5, 0.4, 0.3])])
def test_closed_loop_batch_equals_one_at_a_time(robot):
    B = 40
    theta0 = RNG.uniform(-math.pi, math.pi, (B, robot.dof))
    td = random_targets(B, 1.3 * robot.reach)  # about a third beyond the reach
    batch = closed_loop_position_control_batch(robot, theta0, td, max_iterations=3000)
    assert batch.size == B and batch.final_theta.shape == (B, robot.dof)
    reachable = 0
    for b in range(B):
        single = closed_loop_position_control(robot, theta0[b], td[b], max_iterations=3000)
        assert_same_run(batch.run(b), single)
        reachable += np.hypot(*td[b, :2]) < robot.reach
        assert batch.iterations[b] == single.iterations and batch.converged[b] == single.converged
    assert 0 < reachable < B


def test_batch_over_gains_and_sampling_times_including_unstable():
    robot = OneDofPlanarRobot(1.0)
    eta = np.array([50.0, 200.0, 1000.0, 2400.0, 3000.0])
    tau = np.array([0.001, 0.001, 0.0015, 0.001, 0.001])
    with pytest.warns(StabilityWarning, match="2 of 5 runs have eta"):
        batch = closed_loop_position_control_batch(robot, 1.38841, (0.16, -0.78, 0), eta=eta, tau=tau,
                                                   max_iterations=2000)
    for b in range(5):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", StabilityWarning)
            single = closed_loop_position_control(robot, 1.38841, (0.16, -0.78, 0), eta=eta[b], tau=tau[b],
                                                  max_iterations=2000)
        assert_same_run(batch.run(b), single)
    # eta tau = 2.4 still converges for this target inside the circle (effective gain 2.4 |td| / l1 < 2)
    assert batch.converged.tolist() == [True, True, True, True, False]


def test_exactly_singular_and_antipodal_starts():
    two = TwoDofPlanarRobot(1.0, 1.0)
    theta0 = np.array([[0.0, 0.0], [0.3, math.pi], [0.0, math.pi / 2], [1.0, 1e-12]])
    td = np.array([[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0, 2.5, 0.0]])
    batch = closed_loop_position_control_batch(two, theta0, td, max_iterations=500)
    for b in range(len(td)):
        assert_same_run(batch.run(b), closed_loop_position_control(two, theta0[b], td[b], max_iterations=500))
    # the 1-DoF robot started exactly opposite its target: J+ (t - td) = 0, the rule stops at once
    one = OneDofPlanarRobot(1.0)
    batch = closed_loop_position_control_batch(one, [math.pi, 0.0], [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert batch.iterations.tolist()[0] == 2 and batch.converged.all()
    np.testing.assert_allclose(batch.final_theta[0], [math.pi], atol=1e-12)  # stuck at the farthest point


def test_damped_batch_follows_the_damped_formula():
    robot, lam, eta, tau = TwoDofPlanarRobot(1.0, 1.0), 0.1, 200.0, 0.001
    theta0, td = np.array([0.0, math.pi / 2]), np.array([0.0, 2.2, 0.0])  # beyond the reach
    batch = closed_loop_position_control_batch(robot, theta0, td, damping=[0.0, lam], max_iterations=400)
    theta, thetas = theta0.copy(), []
    for _ in range(batch.iterations[1]):
        J = robot.translation_jacobian(theta)
        error = vec3(robot.fkm(theta)) - td
        thetas.append(theta)
        theta = theta + tau * (J.T @ np.linalg.solve(J @ J.T + lam ** 2 * np.eye(3), -eta * error))
    np.testing.assert_allclose(batch.run(1).theta, thetas, atol=1e-9)
    assert_same_run(batch.run(0), closed_loop_position_control(robot, theta0, td, max_iterations=400))
    # damping bounds the joint speeds the plain pseudo-inverse lets grow at the stretched arm
    speeds = np.abs(batch.theta_dot).max(axis=(0, 2))
    assert speeds[1] < speeds[0] / 10


def test_histories_are_frozen_after_each_run_stops():
    robot = OneDofPlanarRobot(1.0)
    batch = closed_loop_position_control_batch(robot, [0.0, 0.0], [[0.0, 1.0, 0.0], [0.0, 0.05, 0.0]])
    K = batch.iterations.max()
    short = int(np.argmin(batch.iterations))
    n = batch.iterations[short]
    assert batch.theta.shape == (K, 2, 1) and batch.error.shape == (K, 2, 3) and batch.time.shape == (K, 2)
    np.testing.assert_array_equal(batch.theta[n:, short], np.broadcast_to(batch.theta[n - 1, short], (K - n, 1)))
    np.testing.assert_array_equal(batch.error_norm[:n, short], batch.run(short).error_norm)
    assert batch.time[-1, short] == (n - 1) * 0.001


@pytest.mark.parametrize("robot", [OneDofPlanarRobot(1.0), TwoDofPlanarRobot(1.0, 0.5)])
def test_open_loop_batch_equals_one_at_a_time(robot):
    theta0 = RNG.uniform(-3, 3, (6, robot.dof))
    td_dot = RNG.uniform(-4, 4, (6, 3))
    batch = open_loop_velocity_control_batch(robot, theta0, td_dot, t_final=0.1)
    assert batch.converged.all() and batch.error is None
    for b in range(6):
        assert_same_run(batch.run(b), open_loop_velocity_control(robot, theta0[b], td_dot[b], t_final=0.1))


def test_shared_inputs_broadcast():
    robot = TwoDofPlanarRobot(1.0, 0.5)
    batch = closed_loop_position_control_batch(robot, [0.2, 0.4], [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0]])
    assert batch.size == 2 and batch.theta.shape[1:] == (2, 2)
    one = closed_loop_position_control_batch(OneDofPlanarRobot(1.0), [0.1, 0.2, 0.3], (0.0, 1.0, 0.0))
    assert one.size == 3 and one.final_theta.shape == (3, 1)


@pytest.mark.parametrize("kwargs,match", [
    (dict(theta0=[[0.1, 0.2, 0.3]]), r"theta0 must have shape \(2,\) or \(B, 2\)"),
    (dict(td=[1, 2]), r"td must have shape \(3,\)"), (dict(td=[[0, 0, float("nan")]]), "td must be finite"),
    (dict(eta=[200, -1]), "eta .* must be positive"), (dict(tau=0), "tau .* must be positive"),
    (dict(damping=-0.1), "damping"), (dict(eta=[[1.0]]), "one number or one per run"),
    (dict(theta0=np.zeros((3, 2)), td=np.zeros((2, 3))), "1 or the same number B of runs"),
    (dict(max_iterations=0), "max_iterations"), (dict(theta0="a"), "theta0 must be real"),
])
def test_batch_bad_input(kwargs, match):
    args = dict(theta0=[0.1, 0.2], td=[0.5, 0.5, 0]) | kwargs
    with pytest.raises((ValueError, TypeError), match=match):
        closed_loop_position_control_batch(TwoDofPlanarRobot(1, 1), **args)


def test_run_index_checked():
    batch = closed_loop_position_control_batch(OneDofPlanarRobot(1.0), [0.1, 0.2], (0.0, 1.0, 0.0))
    with pytest.raises(ValueError, match=r"run index must be a whole number in \[0, 2\)"):
        batch.run(2)
    assert batch.run(-1).iterations == batch.iterations[1]


def test_damped_batch_runs_equal_damped_single_runs():
    from dqlesson.control import closed_loop_position_control, closed_loop_position_control_batch
    from dqlesson.robots import TwoDofPlanarRobot

    robot = TwoDofPlanarRobot(1, 1)
    theta0 = [[0.0, math.pi / 2], [0.3, 1.0], [-1.0, 2.0]]
    td = [[0, 2, 0], [0, 2.5, 0], [1.0, 0.5, 0]]
    batch = closed_loop_position_control_batch(robot, theta0, td, damping=0.1)
    for b in range(3):
        single = closed_loop_position_control(robot, theta0[b], td[b], damping=0.1)
        run = batch.run(b)
        assert run.iterations == single.iterations and run.converged == single.converged
        assert run.damping == single.damping == 0.1
        np.testing.assert_allclose(run.theta, single.theta, atol=1e-9)
