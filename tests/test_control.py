"""Controllers: the lesson's loops, their numbers, the fast path = the DQ path, bad input."""
import math
import warnings

import numpy as np
import pytest

from dqlesson import DQ, i_, j_, k_, vec3
from dqlesson.control import StabilityWarning, closed_loop_position_control, open_loop_velocity_control
from dqlesson.robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

ROBOT = OneDofPlanarRobot(1)


def lesson_open_loop(theta1, td_dot, tau=0.001, time_final=0.25, l1=1.0):
    """The lesson's open loop, transcribed line by line (DQ products, numpy pinv)."""
    robot = OneDofPlanarRobot(l1)
    n_iterations = len(np.arange(0, time_final + tau / 2, tau))
    td_dot = DQ(td_dot)
    stored = []
    for i in range(n_iterations):
        Jt = robot.translation_jacobian(theta1)
        theta1_dot = (np.linalg.pinv(Jt) @ vec3(td_dot))[0]
        stored.append((theta1, theta1_dot, (Jt * theta1_dot).ravel()))
        theta1 = theta1 + theta1_dot * tau
    return stored, theta1


def lesson_closed_loop(theta1, td, eta=200, tau=0.001, threshold=0.01, l1=1.0):
    """The lesson's closed loop, transcribed (including its DQ(1) start for the error)."""
    robot = OneDofPlanarRobot(l1)
    td = DQ(td)
    t_error_dot, t_error = DQ(1), DQ(1)
    thetas = []
    while np.linalg.norm(t_error_dot.vec4()) > threshold:
        t = robot.fkm(theta1)
        t_error_old = t_error
        t_error = t - td
        t_error_dot = (t_error - t_error_old) / tau
        Jt = robot.translation_jacobian(theta1)
        theta1_dot = (-eta * np.linalg.pinv(Jt) @ vec3(t_error))[0]
        thetas.append(theta1)
        theta1 = theta1 + theta1_dot * tau
    return thetas, theta1, t_error


def test_open_loop_gives_the_lessons_numbers():
    run = open_loop_velocity_control(ROBOT, -3.58, [3.29, 3.7, 3.5])
    stored, final = lesson_open_loop(-3.58, [3.29, 3.7, 3.5])
    assert run.iterations == len(stored) == 251
    np.testing.assert_allclose(run.time, np.arange(251) * 0.001, rtol=0, atol=1e-15)
    np.testing.assert_allclose(run.theta[:, 0], [s[0] for s in stored], rtol=1e-12)
    np.testing.assert_allclose(run.theta_dot[:, 0], [s[1] for s in stored], rtol=1e-12)
    np.testing.assert_allclose(run.t_dot, [s[2] for s in stored], atol=1e-12)
    np.testing.assert_allclose(run.final_theta, [final], rtol=1e-12)
    assert np.all(run.td_dot == [3.29, 3.7, 3.5])
    # the robot cannot keep the desired velocity: z is never achieved, x/y only in part
    assert np.all(run.t_dot[:, 2] == 0)
    assert np.all(np.linalg.norm(run.t_dot, axis=1) < np.linalg.norm([3.29, 3.7, 3.5]))


def test_closed_loop_gives_the_lessons_numbers():
    run = closed_loop_position_control(ROBOT, 1.38841, [0.16, -0.78, 0])
    thetas, final, error = lesson_closed_loop(1.38841, [0.16, -0.78, 0])
    assert run.converged and run.iterations == len(thetas)
    np.testing.assert_allclose(run.theta[:, 0], thetas, rtol=1e-12)
    np.testing.assert_allclose(run.final_theta, [final], rtol=1e-12)
    np.testing.assert_allclose(run.error[-1], vec3(error), atol=1e-12)
    # td is inside the circle: the robot settles at the nearest point of its reach
    nearest = np.array([0.16, -0.78]) / np.hypot(0.16, -0.78)
    np.testing.assert_allclose(run.t[-1, :2], nearest, atol=1e-3)


@pytest.mark.parametrize("robot,theta0,td", [
    (OneDofPlanarRobot(1), 0.3, [-0.5, 0.2, 0.1]),
    (TwoDofPlanarRobot(1, 1), [0, math.pi / 2], [0, 2, 0]),
    (TwoDofPlanarRobot(1, 0.5), [0.3, -1.2], [0.9, 0.6, 0]),
    (PlanarRobot([0.5, 0.4, 0.3]), [0.1, 0.2, 0.3], [0.2, 0.7, 0]),
])
def test_fast_path_equals_dq_product_path(robot, theta0, td):
    fast = closed_loop_position_control(robot, theta0, td)
    slow = closed_loop_position_control(robot, theta0, td, kinematics="dq")
    assert fast.iterations == slow.iterations and fast.converged == slow.converged
    for field in ("theta", "theta_dot", "t", "t_dot", "error"):
        np.testing.assert_allclose(getattr(fast, field), getattr(slow, field), atol=1e-9, err_msg=field)
    fast = open_loop_velocity_control(robot, theta0, [0.3, -0.2, 0.1], t_final=0.1)
    slow = open_loop_velocity_control(robot, theta0, [0.3, -0.2, 0.1], t_final=0.1, kinematics="dq")
    for field in ("theta", "theta_dot", "t", "t_dot"):
        np.testing.assert_allclose(getattr(fast, field), getattr(slow, field), atol=1e-9, err_msg=field)


def test_targets_as_dq_or_numbers_and_homework_reaches_2j():
    robot = TwoDofPlanarRobot(1, 1)
    a = closed_loop_position_control(robot, [0, math.pi / 2], 2 * j_)
    b = closed_loop_position_control(robot, [0, math.pi / 2], (0, 2, 0))
    np.testing.assert_array_equal(a.theta, b.theta)
    assert a.converged and a.error_norm[-1] < 1e-3
    c = open_loop_velocity_control(ROBOT, 0.1, DQ([1, 2, 3]))
    np.testing.assert_array_equal(c.td_dot[0], [1, 2, 3])


def test_unstable_gain_warns_and_never_hangs():
    with pytest.warns(StabilityWarning, match=r"eta \* tau = 2.2 >= 2"):
        run = closed_loop_position_control(ROBOT, 0.3, [-1, 0.3, 0], eta=2200, max_iterations=500)
    assert not run.converged and run.iterations == 500
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        closed_loop_position_control(ROBOT, 0.3, [0.5, 0.5, 0], eta=1900)


def test_bounded_run_reports_not_converged():
    run = closed_loop_position_control(ROBOT, 0.3, [-1, 0, 0], eta=1, max_iterations=50)
    assert run.iterations == 50 and not run.converged


@pytest.mark.parametrize("kwargs,match", [
    (dict(tau=0), "tau .* must be a positive"), (dict(tau=-1e-3), "tau"), (dict(tau=float("nan")), "tau"),
    (dict(eta=0), "eta .* must be a positive"), (dict(eta=-5), "eta"), (dict(eta=float("inf")), "eta"),
    (dict(td=[float("nan"), 0, 0]), "td must be finite"), (dict(td=[1, 2]), "td must have 3 value"),
    (dict(td=DQ([1, 0, 0, 0])), "pure quaternion"), (dict(theta0=[1, 2]), "theta must have 1 joint"),
    (dict(theta0=float("inf")), "theta must be finite"), (dict(threshold=0), "threshold"),
    (dict(max_iterations=0), "max_iterations"),
])
def test_closed_loop_bad_input(kwargs, match):
    args = dict(theta0=0.3, td=[0.5, 0.5, 0]) | kwargs
    with pytest.raises((ValueError, TypeError), match=match):
        closed_loop_position_control(ROBOT, **args)


@pytest.mark.parametrize("kwargs,match", [
    (dict(tau=0), "tau"), (dict(t_final=-1), "t_final"), (dict(t_final=1e9), "at most"),
    (dict(td_dot=[1, float("inf"), 0]), "td_dot must be finite"), (dict(theta0=[0, 0]), "theta must have 1"),
])
def test_open_loop_bad_input(kwargs, match):
    args = dict(theta0=0.3, td_dot=[0.5, 0.5, 0]) | kwargs
    with pytest.raises((ValueError, TypeError), match=match):
        open_loop_velocity_control(ROBOT, **args)


def test_trajectory_is_frozen():
    run = open_loop_velocity_control(ROBOT, 0.3, [1, 0, 0])
    with pytest.raises(Exception):
        run.theta = None
