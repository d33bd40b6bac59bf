"""Controllers: the lesson's loops, their numbers, the fast path = the DQ path, bad input."""
import math
import warnings

import numpy as np
import pytest

from dqlesson import DQ, j_, vec3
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


# ---------------------------------------------------------------------- damped pseudo-inverse
SINGULAR = dict(robot=TwoDofPlanarRobot(1, 1), theta0=[0, math.pi / 2])


def numpy_damped_loop(robot, theta, td, damping, eta=200.0, tau=0.001, steps=30):
    """The damped closed loop written with numpy: J^T (J J^T + λ² I)^-1, the 3×3 identity."""
    thetas, td = [], np.asarray(td, dtype=float)
    theta = np.asarray(theta, dtype=float)
    for _ in range(steps):
        J = robot.translation_jacobian(list(theta))
        damped = J.T @ np.linalg.inv(J @ J.T + damping ** 2 * np.eye(3))
        thetas.append(theta)
        theta = theta + tau * (-eta * damped @ (vec3(robot.fkm(list(theta))) - td))
    return np.array(thetas)


@pytest.mark.parametrize("td", [[0, 2, 0], [0.9, 0.6, 0], [0, 2.5, 0]])
def test_zero_damping_is_the_moore_penrose_run_exactly(td):
    plain = closed_loop_position_control(SINGULAR["robot"], SINGULAR["theta0"], td, max_iterations=3000)
    zero = closed_loop_position_control(SINGULAR["robot"], SINGULAR["theta0"], td, max_iterations=3000, damping=0.0)
    for field in ("theta", "theta_dot", "t", "t_dot", "error"):
        np.testing.assert_array_equal(getattr(plain, field), getattr(zero, field))
    assert zero.damping == 0.0 and plain.iterations == zero.iterations


@pytest.mark.parametrize("robot,theta0,td,damping", [
    (TwoDofPlanarRobot(1, 1), [0, math.pi / 2], [0, 2, 0], 0.1),
    (TwoDofPlanarRobot(1, 0.5), [0.3, -1.2], [0.9, 0.6, 0.2], 0.05),
    (PlanarRobot([0.5, 0.4, 0.3]), [0.1, 0.2, 0.3], [0.2, 0.7, 0], 0.3),
    (OneDofPlanarRobot(1), 0.3, [-0.5, 0.2, 0.1], 0.2),
])
def test_damped_run_matches_the_numpy_formula(robot, theta0, td, damping):
    expected = numpy_damped_loop(robot, theta0 if robot.dof > 1 else [theta0], td, damping)
    for kinematics in ("compiled", "dq"):
        run = closed_loop_position_control(robot, theta0, td, damping=damping, max_iterations=30,
                                           threshold=1e-12, kinematics=kinematics)
        np.testing.assert_allclose(run.theta, expected, atol=1e-12, err_msg=kinematics)
        np.testing.assert_allclose(run.t_dot, np.einsum("kij,kj->ki", np.array(
            [robot.translation_jacobian(list(np.atleast_1d(q))) for q in run.theta]), run.theta_dot), atol=1e-12)
        assert run.damping == damping


def test_damping_keeps_joint_speeds_bounded_where_the_arm_is_stretched():
    # 0.5 m beyond the reach: the Moore–Penrose inverse blows up near the stretched arm
    td, eta = [0, 2.5, 0], 200.0
    plain = closed_loop_position_control(**SINGULAR, td=td)
    assert not plain.converged and np.abs(plain.theta_dot).max() > 1e4
    for damping in (0.2, 0.3, 0.5):
        run = closed_loop_position_control(**SINGULAR, td=td, damping=damping)
        speeds = np.linalg.norm(run.theta_dot, axis=1)
        # |J^T (J J^T + λ² I)^-1| <= 1 / (2 λ): the joint speed is at most η |error| / (2 λ)
        assert np.all(speeds <= eta * run.error_norm / (2 * damping) + 1e-9)
        assert run.converged
        # it settles at the nearest reachable point, the arm stretched towards the target
        np.testing.assert_allclose(run.t[-1], [0, 2, 0], atol=1e-3)


def test_damped_open_loop_matches_numpy():
    robot, theta, v, lam = TwoDofPlanarRobot(1, 0.5), np.array([0.3, -1.2]), np.array([0.3, -0.2, 0.1]), 0.1
    run = open_loop_velocity_control(robot, theta, v, t_final=0.02, damping=lam)
    for k in range(run.iterations):
        J = robot.translation_jacobian(list(theta))
        np.testing.assert_allclose(run.theta[k], theta, atol=1e-12)
        theta = theta + 0.001 * J.T @ np.linalg.solve(J @ J.T + lam ** 2 * np.eye(3), v)
    np.testing.assert_allclose(run.final_theta, theta, atol=1e-12)


@pytest.mark.parametrize("damping", [-0.1, float("nan"), float("inf"), "0.1", True])
def test_bad_damping_is_refused(damping):
    with pytest.raises(ValueError, match="damping .* must be a finite number >= 0"):
        closed_loop_position_control(ROBOT, 0.3, [0.5, 0.5, 0], damping=damping)
    with pytest.raises(ValueError, match="damping"):
        open_loop_velocity_control(ROBOT, 0.3, [0.5, 0.5, 0], damping=damping)
