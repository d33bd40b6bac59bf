"""Controllers: the lesson's loops and their numbers, the law, damping, robots users write, bad input."""
import dataclasses
import math
import re
import warnings

import numpy as np
import pytest
import sympy

from dqlesson import DQ, E_, i_, j_, vec3
from dqlesson.lessons import part1 as lesson
from dqlesson.control import (MAX_SAMPLES, SPEED_GROWTH, RobotMethodError, StabilityWarning, closed_loop_outcome,
                              closed_loop_position_control, open_loop_velocity_control, speed_blow_up, task_velocity)
from dqlesson.planar import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

ROBOT = OneDofPlanarRobot(lesson.L1)
HOMEWORK_ROBOT = TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS)
#: The lesson's runs (the slider defaults) and the homework's.
OPEN_THETA0, TD_DOT = lesson.OPEN_LOOP_THETA0_SLIDER.value, lesson.OPEN_LOOP_VELOCITY
CLOSED_THETA0, TD = lesson.CLOSED_LOOP_THETA0_SLIDER.value, lesson.CLOSED_LOOP_TD
HOMEWORK = dict(theta0=lesson.HOMEWORK_THETA0, td=lesson.HOMEWORK_TD)
#: The stretched homework arm, θ = (0, 0), asked to go to (0, 1, 0): J has rank 1 at the start.
SINGULAR_START = dict(theta0=(0.0, 0.0), td=(0.0, 1.0, 0.0))
#: Rounding of a few float operations on numbers of order one (and relative, against the lesson's loops).
EXACT = 1e-12
#: The compiled fast path against the robot's own methods (DQ products, SVD), over a whole run.
PATHS = 1e-9
#: A settled run is this close to its target or to the nearest reachable point [m] (closed_loop_outcome's default).
REACHED = 1e-3
#: The lesson's open loop has the samples 0, τ, ..., 0.25 s: 251 of them.
LESSON_SAMPLES = 251
#: Joint speeds [rad/s] that only a near-singular undamped pseudo-inverse commands.
BLOWN_UP = 1e4
#: A tiny damping λ against none, over a whole run.
TINY_DAMPING = 1e-9


def lesson_open_loop(theta1, td_dot, tau=lesson.TAU, time_final=lesson.T_FINAL, l1=lesson.L1):
    """The lesson's open loop, transcribed line by line (DQ products, numpy pinv)."""
    robot = OneDofPlanarRobot(l1)
    n_iterations = len(np.arange(0, time_final + tau / 2, tau))
    td_dot = DQ(td_dot)
    stored = []
    for _ in range(n_iterations):
        Jt = robot.translation_jacobian(theta1)
        theta1_dot = (np.linalg.pinv(Jt) @ vec3(td_dot))[0]
        stored.append((theta1, theta1_dot, (Jt * theta1_dot).ravel()))
        theta1 = theta1 + theta1_dot * tau
    return stored, theta1


def lesson_closed_loop(theta1, td, eta=lesson.ETA, tau=lesson.TAU, threshold=lesson.THRESHOLD, l1=lesson.L1):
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


# ---------------------------------------------------------------------- the lesson's numbers
def test_open_loop_gives_the_lessons_numbers(open_run):
    stored, final = lesson_open_loop(OPEN_THETA0, TD_DOT)
    assert open_run.iterations == len(stored) == LESSON_SAMPLES
    np.testing.assert_allclose(open_run.time, np.arange(LESSON_SAMPLES) * lesson.TAU, rtol=0, atol=EXACT)
    np.testing.assert_allclose(open_run.theta[:, 0], [s[0] for s in stored], rtol=EXACT)
    np.testing.assert_allclose(open_run.theta_dot[:, 0], [s[1] for s in stored], rtol=EXACT)
    np.testing.assert_allclose(open_run.t_dot, [s[2] for s in stored], atol=EXACT)
    np.testing.assert_allclose(open_run.final_theta, [final], rtol=EXACT)
    assert np.all(open_run.td_dot == TD_DOT)
    # the robot cannot keep the desired velocity: z is never achieved, x/y only in part
    assert np.all(open_run.t_dot[:, 2] == 0)
    assert np.all(np.linalg.norm(open_run.t_dot, axis=1) < np.linalg.norm(TD_DOT))


def test_closed_loop_gives_the_lessons_numbers(closed_run):
    thetas, final, error = lesson_closed_loop(CLOSED_THETA0, TD)
    assert closed_run.converged and closed_run.iterations == len(thetas)
    np.testing.assert_allclose(closed_run.theta[:, 0], thetas, rtol=EXACT)
    np.testing.assert_allclose(closed_run.final_theta, [final], rtol=EXACT)
    np.testing.assert_allclose(closed_run.error[-1], vec3(error), atol=EXACT)
    np.testing.assert_allclose(closed_run.error, closed_run.t - np.array(TD), atol=EXACT)
    np.testing.assert_allclose(closed_run.error_norm, np.linalg.norm(closed_run.error, axis=1), atol=EXACT)
    # td is inside the circle: the robot settles at the nearest point of its reach
    nearest = np.array(TD[:2]) * lesson.L1 / math.hypot(*TD)
    np.testing.assert_allclose(closed_run.t[-1, :2], nearest, atol=REACHED)


def test_velocity_gap_is_what_the_robot_could_not_follow(open_run):
    np.testing.assert_allclose(open_run.velocity_gap, np.linalg.norm(open_run.td_dot - open_run.t_dot, axis=1),
                               atol=EXACT)
    assert np.all(open_run.velocity_gap >= abs(TD_DOT[2]))  # z is never achieved
    # a velocity along the tangent of the circle is followed exactly in the first step
    tangent = open_loop_velocity_control(ROBOT, 0.0, (0.0, 0.5, 0.0), t_final=lesson.TAU)
    assert tangent.velocity_gap[0] == pytest.approx(0, abs=EXACT)


@pytest.mark.parametrize("robot,theta0,td", [
    (OneDofPlanarRobot(1), 0.3, [-0.5, 0.2, 0.1]),
    (TwoDofPlanarRobot(1, 1), lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD),
    (TwoDofPlanarRobot(1, 0.5), [0.3, -1.2], [0.9, 0.6, 0]),
    (PlanarRobot([0.5, 0.4, 0.3]), [0.1, 0.2, 0.3], [0.2, 0.7, 0]),
])
def test_fast_path_equals_the_robots_own_methods(robot, theta0, td, same_run):
    same_run(closed_loop_position_control(robot, theta0, td),
             closed_loop_position_control(robot, theta0, td, kinematics="methods"), atol=PATHS)
    same_run(closed_loop_position_control(robot, theta0, td, kinematics="compiled"),
             closed_loop_position_control(robot, theta0, td))
    velocity, t_final = [0.3, -0.2, 0.1], 0.1
    same_run(open_loop_velocity_control(robot, theta0, velocity, t_final=t_final),
             open_loop_velocity_control(robot, theta0, velocity, t_final=t_final, kinematics="methods"), atol=PATHS)


def test_targets_as_dq_or_numbers_and_homework_reaches_2j(same_run):
    a = closed_loop_position_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, 2 * j_)
    same_run(a, closed_loop_position_control(HOMEWORK_ROBOT, **HOMEWORK))
    assert a.converged
    np.testing.assert_allclose(a.t[-1], lesson.HOMEWORK_TD, atol=REACHED)
    c = open_loop_velocity_control(ROBOT, 0.1, DQ([1, 2, 3]))
    np.testing.assert_array_equal(c.td_dot[0], [1, 2, 3])


def test_the_exactly_singular_start_takes_the_moore_penrose_step():
    # stretched along x, the closed-form pseudo-inverse would divide by zero; the SVD takes over
    for kinematics in ("compiled", "methods"):
        run = closed_loop_position_control(HOMEWORK_ROBOT, **SINGULAR_START, max_iterations=1, kinematics=kinematics)
        J = np.array([[0.0, 0.0], [2.0, 1.0], [0.0, 0.0]])
        error = np.array([2.0, 0.0, 0.0]) - SINGULAR_START["td"]
        np.testing.assert_allclose(run.theta_dot[0], np.linalg.pinv(J) @ (-lesson.ETA * error), atol=EXACT)


# ---------------------------------------------------------------------- the law, the outcome
def test_task_velocity_on_sympy_matrices_equals_numpy():
    t, td, td_dot = (sympy.Matrix(sympy.symbols(f"{n}_x {n}_y {n}_z", real=True)) for n in ("t", "td", "v"))
    eta = sympy.Symbol("eta", positive=True)
    law = task_velocity(t, td, td_dot, eta)
    assert law == td_dot - eta * (t - td)
    rng = np.random.default_rng(5)
    numbers = rng.uniform(-2, 2, (4, 3, 3))
    gains = rng.uniform(1, 300, 4)
    by_numpy = task_velocity(numbers[:, 0], numbers[:, 1], numbers[:, 2], gains[:, None])
    for k in range(4):
        values = {**dict(zip(t, numbers[k, 0])), **dict(zip(td, numbers[k, 1])), **dict(zip(td_dot, numbers[k, 2])),
                  eta: gains[k]}
        np.testing.assert_allclose(np.array(law.subs(values), dtype=float).ravel(), by_numpy[k], rtol=EXACT)


def test_outcome_of_the_lessons_run_inside_the_circle(closed_run):
    # |t_d| < l1: the one-link robot reaches only its circle, so t_d is out of reach by 1 - |t_d|
    outcome = closed_loop_outcome(ROBOT, closed_run)
    distance = math.hypot(*TD)
    assert outcome.gap == pytest.approx(lesson.L1 - distance, rel=EXACT)
    np.testing.assert_allclose(outcome.nearest, np.array(TD) * lesson.L1 / distance, atol=EXACT)
    assert outcome.out_of_reach and outcome.at_nearest and outcome.converged
    assert outcome.iterations == closed_run.iterations and outcome.duration == closed_run.iterations * lesson.TAU
    np.testing.assert_array_equal(outcome.final_t, closed_run.t[-1])
    assert outcome.distance == pytest.approx(np.linalg.norm(closed_run.t[-1] - TD), rel=EXACT)
    with pytest.raises(dataclasses.FrozenInstanceError):
        outcome.gap = 0.0


@pytest.mark.parametrize("robot,theta0,td", [
    (ROBOT, 0.3, (0.6, 0.8, 0.0)),  # on the circle
    (HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD),  # on the boundary of the disc
    (HOMEWORK_ROBOT, (0.3, 1.0), (0.5, 0.9, 0.0)),  # inside the disc
])
def test_outcome_of_a_reachable_target(robot, theta0, td):
    outcome = closed_loop_outcome(robot, closed_loop_position_control(robot, theta0, td))
    assert outcome.gap == pytest.approx(0, abs=EXACT)
    assert not outcome.out_of_reach and outcome.at_nearest


def test_outcome_of_a_run_that_did_not_settle():
    run = closed_loop_position_control(ROBOT, 0.3, (-1.0, 0.0, 0.0), eta=1.0, max_iterations=50)
    outcome = closed_loop_outcome(ROBOT, run)
    assert not outcome.converged and not outcome.at_nearest and not outcome.out_of_reach


@pytest.mark.parametrize("speeds, floor, expected", [
    ([100.0, 90.0, 1000.5, 20.0], 0.0, 2),   # just beyond 10 times the first step's
    ([100.0, 999.0, 1000.0], 0.0, None),     # 10 times exactly is not beyond
    ([0.0, 0.0, 5.0], 0.0, None),            # no first speed to compare with
    ([0.0, 0.0, 5.0], 0.4, 2),               # ... but a floor
    ([1.0, 50.0], 0.0, 1),                   # a slow start, against itself
    ([1.0, 50.0], 10.0, None),               # ... and against a floor of 10 rad/s
    ([100.0, 120.0, math.inf, math.nan], 0.0, 2),  # the run diverged at step 2
    ([300.0], 0.0, None),
])
def test_speed_blow_up(speeds, floor, expected):
    assert SPEED_GROWTH == 10.0
    assert speed_blow_up(speeds, floor=floor) == expected
    assert speed_blow_up(np.array(speeds), floor) == expected


@pytest.mark.parametrize("speeds, floor, error, words", [
    ([1.0, 2.0], -1.0, ValueError, "floor"),
    ([1.0, 2.0], math.nan, ValueError, "floor"),
    ([[1.0, 2.0]], 0.0, ValueError, "shape (1, 2)"),
    ([], 0.0, ValueError, "N >= 1"),
    ([1.0, -2.0], 0.0, ValueError, "negative"),
    (["fast"], 0.0, TypeError, "speeds must be numbers"),
    ([1.0, 2.0], "0", TypeError, "floor"),
])
def test_speed_blow_up_refuses_bad_input(speeds, floor, error, words):
    with pytest.raises(error, match=re.escape(words)):
        speed_blow_up(speeds, floor)


def test_outcome_of_a_run_whose_joint_speeds_blew_up():
    # 0.5 m beyond the reach, the plain pseudo-inverse: the speeds pass 10 times the first step's
    # some 35 steps in, on every machine; what follows is chaos (rounding decides whether and
    # where it stops), so the outcome must not call it settled, whatever it ends like
    beyond = (0.0, 2.5, 0.0)
    for steps in (100, 300):
        run = closed_loop_position_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, beyond, max_iterations=steps)
        outcome = closed_loop_outcome(HOMEWORK_ROBOT, run)
        first = np.linalg.norm(run.theta_dot[0])
        assert outcome.blew_up and outcome.peak_speed > SPEED_GROWTH * first
        assert outcome.peak_speed == np.linalg.norm(run.theta_dot, axis=1).max()
        assert outcome.out_of_reach and not outcome.at_nearest and not outcome.equilibrium
    # a run that met the stopping rule but blew up on the way: converged, not settled anywhere
    stopped = dataclasses.replace(run, converged=True)
    outcome = closed_loop_outcome(HOMEWORK_ROBOT, stopped)
    assert outcome.converged and outcome.blew_up and not outcome.at_nearest and not outcome.equilibrium
    damped = closed_loop_position_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, beyond, damping=0.3)
    outcome = closed_loop_outcome(HOMEWORK_ROBOT, damped)
    assert not outcome.blew_up and outcome.at_nearest and outcome.converged


def test_a_slow_start_that_speeds_up_has_not_blown_up():
    # 0.05 rad from the farthest point the first step is slow (|sin 0.05| of the speed to come):
    # against the first step alone it would count as blowing up, against η|t̃_0|/reach it does not
    td = (0.8, 0.0, 0.0)
    run = closed_loop_position_control(ROBOT, math.pi - 0.05, td)
    speeds = np.linalg.norm(run.theta_dot, axis=1)
    assert speed_blow_up(speeds) is not None
    outcome = closed_loop_outcome(ROBOT, run)
    assert not outcome.blew_up and outcome.at_nearest and outcome.peak_speed <= lesson.ETA * 0.8 / lesson.L1


# ---------------------------------------------------------------------- stopping, stability
def test_unstable_gain_warns_and_never_hangs():
    max_iterations = 500
    with pytest.warns(StabilityWarning, match=r"ητ‖t_d‖/l1 = 2.3 > 2: the discrete closed loop is unstable"):
        run = closed_loop_position_control(ROBOT, 0.3, [-1, 0.3, 0], eta=2200, max_iterations=max_iterations)
    assert not run.converged and run.iterations == max_iterations
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        closed_loop_position_control(ROBOT, 0.3, [0.5, 0.5, 0], eta=1900)


def test_bounded_run_reports_not_converged():
    run = closed_loop_position_control(ROBOT, 0.3, [-1, 0, 0], eta=1, max_iterations=50)
    assert run.iterations == 50 and not run.converged


# ---------------------------------------------------------------------- damped pseudo-inverse
def numpy_damped_loop(robot, theta, td, damping, eta=lesson.ETA, tau=lesson.TAU, steps=30):
    """The damped closed loop written with numpy: J^T (J J^T + λ² I)^-1, the 3×3 identity."""
    thetas, td = [], np.asarray(td, dtype=float)
    theta = np.atleast_1d(np.asarray(theta, dtype=float))
    for _ in range(steps):
        J = robot.translation_jacobian(list(theta))
        damped = J.T @ np.linalg.inv(J @ J.T + damping ** 2 * np.eye(3))
        thetas.append(theta)
        theta = theta + tau * (-eta * damped @ (vec3(robot.fkm(list(theta))) - td))
    return np.array(thetas)


@pytest.mark.parametrize("td", [lesson.HOMEWORK_TD, [0.9, 0.6, 0], [0, 2.5, 0]])
def test_zero_damping_is_the_moore_penrose_run_exactly(td, same_run):
    plain = closed_loop_position_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, td, max_iterations=3000)
    zero = closed_loop_position_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, td, max_iterations=3000, damping=0.0)
    same_run(zero, plain)
    assert zero.damping == 0.0


@pytest.mark.parametrize("robot,theta0,td", [(ROBOT, CLOSED_THETA0, TD), (HOMEWORK_ROBOT, *HOMEWORK.values())],
                         ids=["lesson", "homework"])
@pytest.mark.parametrize("damping", [1e-8, 1e-12])
def test_tiny_damping_gives_the_undamped_run(robot, theta0, td, damping):
    plain = closed_loop_position_control(robot, theta0, td)
    run = closed_loop_position_control(robot, theta0, td, damping=damping)
    assert run.iterations == plain.iterations and run.converged == plain.converged
    for field in ("theta", "theta_dot", "t", "error"):
        np.testing.assert_allclose(getattr(run, field), getattr(plain, field), rtol=0, atol=TINY_DAMPING,
                                   err_msg=field)


@pytest.mark.parametrize("robot,theta0,td,damping", [
    (TwoDofPlanarRobot(1, 1), lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD, 0.1),
    (TwoDofPlanarRobot(1, 0.5), [0.3, -1.2], [0.9, 0.6, 0.2], 0.05),
    (PlanarRobot([0.5, 0.4, 0.3]), [0.1, 0.2, 0.3], [0.2, 0.7, 0], 0.3),
    (OneDofPlanarRobot(1), 0.3, [-0.5, 0.2, 0.1], 0.2),
])
def test_damped_run_matches_the_numpy_formula(robot, theta0, td, damping):
    steps, never = 30, 1e-12  # a threshold the first 30 steps do not meet
    expected = numpy_damped_loop(robot, theta0, td, damping, steps=steps)
    for kinematics in ("compiled", "methods"):
        run = closed_loop_position_control(robot, theta0, td, damping=damping, max_iterations=steps,
                                           threshold=never, kinematics=kinematics)
        np.testing.assert_allclose(run.theta, expected, atol=EXACT, err_msg=kinematics)
        jacobians = np.array([robot.translation_jacobian(list(q)) for q in run.theta])
        np.testing.assert_allclose(run.t_dot, np.einsum("kij,kj->ki", jacobians, run.theta_dot), atol=EXACT)
        assert run.damping == damping


def test_damping_keeps_joint_speeds_bounded_where_the_arm_is_stretched():
    # 0.5 m beyond the reach: the Moore–Penrose inverse blows up near the stretched arm
    td = [0, 2.5, 0]
    plain = closed_loop_position_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, td)
    # (where the undamped run then ends is chaos: rounding decides whether it ever stops)
    assert np.abs(plain.theta_dot).max() > BLOWN_UP
    for damping in (0.2, 0.3, 0.5):
        run = closed_loop_position_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, td, damping=damping)
        speeds = np.linalg.norm(run.theta_dot, axis=1)
        # |J^T (J J^T + λ² I)^-1| <= 1 / (2 λ): the joint speed is at most η |error| / (2 λ)
        assert np.all(speeds <= lesson.ETA * run.error_norm / (2 * damping) + EXACT)
        assert run.converged
        # it settles at the nearest reachable point, the arm stretched towards the target
        np.testing.assert_allclose(run.t[-1], lesson.HOMEWORK_TD, atol=REACHED)


def test_damped_open_loop_matches_numpy():
    robot, theta, v, damping = TwoDofPlanarRobot(1, 0.5), np.array([0.3, -1.2]), np.array([0.3, -0.2, 0.1]), 0.1
    run = open_loop_velocity_control(robot, theta, v, t_final=0.02, damping=damping)
    for k in range(run.iterations):
        J = robot.translation_jacobian(list(theta))
        np.testing.assert_allclose(run.theta[k], theta, atol=EXACT)
        theta = theta + lesson.TAU * J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(3), v)
    np.testing.assert_allclose(run.final_theta, theta, atol=EXACT)


#: Damping from none through the float's extremes: every finite λ >= 0 must give a finite run.
EXTREME_DAMPINGS = [0.0, 1e-300, 1e-160, 1e-12, 1e-3, 1.0, 1e150, 1e154, 1e200, 1e308]
#: (robot, theta0, td) of the closed loops: the lesson's, the homework's and the singular start.
CLOSED_LOOPS = [(ROBOT, CLOSED_THETA0, TD), (HOMEWORK_ROBOT, *HOMEWORK.values()),
                (HOMEWORK_ROBOT, *SINGULAR_START.values())]
CLOSED_LOOP_IDS = ["lesson", "homework", "singular-start"]


def assert_finite_run(run, damping):
    """Every sample finite, and each joint speed within the damped bound |v| / (2 λ)."""
    for field in ("theta", "theta_dot", "t", "t_dot", "final_theta"):
        assert np.all(np.isfinite(getattr(run, field))), field
    if damping:
        requested = run.td_dot if run.error is None else -lesson.ETA * run.error
        with np.errstate(over="ignore"):  # λ = 1e-300 bounds nothing (the bound may overflow to inf)
            bound = np.linalg.norm(requested, axis=1) / (2 * damping)
        assert np.all(np.linalg.norm(run.theta_dot, axis=1) <= bound * (1 + EXACT))


@pytest.mark.parametrize("damping", EXTREME_DAMPINGS)
@pytest.mark.parametrize("robot,theta0,td", CLOSED_LOOPS, ids=CLOSED_LOOP_IDS)
def test_every_finite_damping_gives_a_finite_closed_loop(robot, theta0, td, damping):
    assert_finite_run(closed_loop_position_control(robot, theta0, td, damping=damping, max_iterations=1000), damping)


@pytest.mark.parametrize("damping", EXTREME_DAMPINGS)
@pytest.mark.parametrize("robot,theta0", [(ROBOT, OPEN_THETA0), (HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0),
                                          (HOMEWORK_ROBOT, SINGULAR_START["theta0"])], ids=CLOSED_LOOP_IDS)
def test_every_finite_damping_gives_a_finite_open_loop(robot, theta0, damping):
    assert_finite_run(open_loop_velocity_control(robot, theta0, TD_DOT, damping=damping), damping)


@pytest.mark.parametrize("damping", [-0.1, math.nan, math.inf, -math.inf])
def test_bad_damping_is_refused(damping):
    match = re.escape("damping (λ of the damped pseudo-inverse, in m) must be a finite number of at least 0")
    with pytest.raises(ValueError, match=match):
        closed_loop_position_control(ROBOT, 0.3, [0.5, 0.5, 0], damping=damping)
    with pytest.raises(ValueError, match=match):
        open_loop_velocity_control(ROBOT, 0.3, [0.5, 0.5, 0], damping=damping)


@pytest.mark.parametrize("damping", ["0.1", True, None])
def test_damping_that_is_not_a_number_is_a_type_error(damping):
    match = re.escape("damping (λ of the damped pseudo-inverse, in m) must be a real number")
    with pytest.raises(TypeError, match=match):
        closed_loop_position_control(ROBOT, 0.3, [0.5, 0.5, 0], damping=damping)
    with pytest.raises(TypeError, match=match):
        open_loop_velocity_control(ROBOT, 0.3, [0.5, 0.5, 0], damping=damping)


# ---------------------------------------------------------------------- robots users write
class RaisingFkm(OneDofPlanarRobot):
    def fkm(self, theta):
        raise RuntimeError("my fkm is broken")


class DoubledKinematics(OneDofPlanarRobot):
    """The lesson's robot with FKM and Jacobian scaled by 2: the kinematics of a 2l1 link."""

    def fkm(self, theta):
        return 2 * super().fkm(theta)

    def translation_jacobian(self, theta):
        return 2 * super().translation_jacobian(theta)


class StatedDof:
    """A 1-joint robot that states no number of joints: the controller counts theta0."""

    def fkm(self, theta):
        return [math.cos(theta), math.sin(theta), 0.0]

    def translation_jacobian(self, theta):
        return [[-math.sin(theta)], [math.cos(theta)], [0.0]]


class PoseRobot:
    """A robot named as DQ Robotics names its robots: fkm is the pose, pose_jacobian 8×n."""

    def get_dim_configuration_space(self):
        return 1

    def fkm(self, theta):
        return DQ([1.0])

    def pose_jacobian(self, theta):
        return np.zeros((8, 1))


def test_a_raising_method_is_named_with_the_step_and_theta():
    message = f"RaisingFkm.fkm(theta) at step 0 (theta = [{CLOSED_THETA0!r}]) raised RuntimeError: my fkm is broken"
    with pytest.raises(RobotMethodError, match=re.escape(message)) as info:
        closed_loop_position_control(RaisingFkm(lesson.L1), CLOSED_THETA0, TD)
    assert isinstance(info.value.__cause__, RuntimeError)


def test_a_subclass_with_its_own_kinematics_runs_them(same_run):
    robot = DoubledKinematics(lesson.L1)
    run = closed_loop_position_control(robot, CLOSED_THETA0, TD)
    same_run(run, closed_loop_position_control(robot, CLOSED_THETA0, TD, kinematics="methods"))
    # its own answer: the run of a link twice as long, not the base class's run
    same_run(run, closed_loop_position_control(OneDofPlanarRobot(2 * lesson.L1), CLOSED_THETA0, TD), atol=PATHS)
    base = closed_loop_position_control(OneDofPlanarRobot(lesson.L1), CLOSED_THETA0, TD)
    assert run.iterations != base.iterations
    assert np.linalg.norm(run.t[-1] - base.t[-1]) > lesson.L1 / 2


def test_a_subclass_that_changes_nothing_gives_the_fast_paths_run(same_run):
    class Renamed(OneDofPlanarRobot):
        pass

    same_run(closed_loop_position_control(Renamed(lesson.L1), CLOSED_THETA0, TD),
             closed_loop_position_control(ROBOT, CLOSED_THETA0, TD), atol=PATHS)


def test_a_duck_typed_robot_runs_like_the_two_dof_robot(user_robot, same_run):
    same_run(closed_loop_position_control(user_robot, **HOMEWORK),
             closed_loop_position_control(HOMEWORK_ROBOT, **HOMEWORK), atol=PATHS)
    velocity, t_final = [0.3, -0.2, 0.1], 0.05
    same_run(open_loop_velocity_control(user_robot, lesson.HOMEWORK_THETA0, velocity, t_final=t_final),
             open_loop_velocity_control(HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, velocity, t_final=t_final), atol=PATHS)


def test_a_robot_without_dof_is_counted_by_theta0_and_dq_robotics_robots_are_told_why(same_run):
    same_run(closed_loop_position_control(StatedDof(), 0.3, (0.5, 0.5, 0.0)),
             closed_loop_position_control(ROBOT, 0.3, (0.5, 0.5, 0.0)), atol=PATHS)
    with pytest.raises(TypeError, match=re.escape("has no translation_jacobian (DQ Robotics' robots name the pose "
                                                  "fkm and its 8×n Jacobian pose_jacobian")):
        closed_loop_position_control(PoseRobot(), 0.3, (0.5, 0.5, 0.0))


#: (method, what it returns from step AT on, what the error names about it).
BAD_ANSWERS = [
    ("fkm", np.array([math.nan, 0.0, 0.0]), "array([nan,  0.,  0.]), which is not finite"),
    ("translation_jacobian", [[math.inf, 0.0], [0.0, 1.0], [0.0, 0.0]],
     "[[inf, 0.0], [0.0, 1.0], [0.0, 0.0]], which is not finite"),
    ("translation_jacobian", np.zeros((2, 3)), "shape (2, 3): expected (3, 2)"),
    ("fkm", np.zeros(2), "shape (2,): expected (3,)"),
    ("fkm", DQ([1, 1, 0, 0]), "1 + i: expected a pure quaternion"),
    ("fkm", i_ + E_ * j_, "i + E*(j): expected a pure quaternion"),
    ("fkm", "abc", "'abc': expected numbers of shape (3,)"),
]
AT = 2


@pytest.mark.parametrize("method,value,named", BAD_ANSWERS)
def test_an_unusable_answer_is_named_with_the_method_the_step_and_the_value(faulty_robot, method, value, named):
    reference = closed_loop_position_control(HOMEWORK_ROBOT, **HOMEWORK, max_iterations=AT + 1, kinematics="methods")
    theta = [float(v) for v in reference.theta[AT]]
    where = f"_FaultyRobot.{method}(theta) at step {AT} (theta = {theta!r}) returned "
    with pytest.raises(RobotMethodError, match=re.escape(where + named)):
        closed_loop_position_control(faulty_robot(method, value, AT), **HOMEWORK)


def test_an_object_without_fkm_is_a_type_error():
    class JacobianOnly:
        def translation_jacobian(self, theta):
            return [[0.0], [1.0], [0.0]]

    class FkmOnly:
        fkm = StatedDof.fkm
        translation_jacobian = "not a method"

    methods = re.escape("robot must have the methods fkm(theta) and translation_jacobian(theta); ")
    with pytest.raises(TypeError, match=methods + ".*JacobianOnly.* has no fkm$"):
        closed_loop_position_control(JacobianOnly(), 0.3, TD)
    with pytest.raises(TypeError, match="FkmOnly.* has no translation_jacobian$"):
        open_loop_velocity_control(FkmOnly(), 0.3, TD_DOT)


def test_kinematics_names_a_path():
    with pytest.raises(ValueError, match=re.escape("kinematics must be 'auto', 'compiled' or 'methods', got 'dq'")):
        closed_loop_position_control(ROBOT, 0.3, TD, kinematics="dq")
    with pytest.raises(ValueError, match="kinematics='compiled' needs a numeric dqlesson PlanarRobot"):
        closed_loop_position_control(StatedDof(), 0.3, TD, kinematics="compiled")
    for kinematics in ("auto", "compiled", "methods"):
        with pytest.raises(TypeError, match=re.escape("OneDofPlanarRobot(l) has symbolic lengths; a controller needs numbers")):
            closed_loop_position_control(OneDofPlanarRobot(sympy.Symbol("l", positive=True)), 0.3, TD,
                                         kinematics=kinematics)


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs,match", [
    (dict(tau=0), "tau (sampling time in s) must be a positive"), (dict(tau=-1e-3), "tau (sampling time in s)"),
    (dict(tau=math.nan), "tau (sampling time in s)"),
    (dict(eta=0), "eta (control gain in 1/s) must be a positive"), (dict(eta=-5), "eta (control gain in 1/s)"),
    (dict(eta=math.inf), "eta (control gain in 1/s)"),
    (dict(td=[math.nan, 0, 0]), "td must be finite"), (dict(td=[1, 2]), "td must have 3 value(s) in m"),
    (dict(td=DQ([1, 0, 0, 0])), "td must be a pure quaternion"),
    (dict(theta0=[1, 2]), "theta0 must have 1 value(s) in radians"),
    (dict(theta0=math.inf), "theta0 must be finite"), (dict(threshold=0), "threshold (stopping threshold in m/s)"),
    (dict(max_iterations=0), f"max_iterations must be a whole number in [1, {MAX_SAMPLES}]"),
    (dict(max_iterations=MAX_SAMPLES + 1), "max_iterations must be a whole number"),
    (dict(max_iterations=2.0), "max_iterations must be a whole number"),
])
def test_closed_loop_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=re.escape(match)):
        closed_loop_position_control(ROBOT, **(dict(theta0=0.3, td=[0.5, 0.5, 0]) | kwargs))


@pytest.mark.parametrize("kwargs,match", [
    (dict(tau=0), "tau (sampling time in s) must be a positive"), (dict(t_final=-1), "t_final (final time in s)"),
    (dict(t_final=math.inf), "t_final (final time in s)"),
    (dict(t_final=1e9), f"at most {MAX_SAMPLES} are allowed"),
    (dict(t_final=1e308), f"at most {MAX_SAMPLES} are allowed"),
    (dict(t_final=1e308, tau=1e-300), f"at most {MAX_SAMPLES} are allowed"),
    (dict(td_dot=[1, math.inf, 0]), "td_dot must be finite"), (dict(theta0=[0, 0]), "theta0 must have 1 value(s)"),
])
def test_open_loop_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=re.escape(match)):
        open_loop_velocity_control(ROBOT, **(dict(theta0=0.3, td_dot=[0.5, 0.5, 0]) | kwargs))


@pytest.mark.parametrize("kwargs,match", [
    (dict(theta0="1.0"), "theta0 must be real number(s) in radians, got the text '1.0'"),
    (dict(theta0=True), "theta0 must be real number(s) in radians, got True"),
    (dict(theta0=[True]), "theta0 must be real number(s) in radians"),
    (dict(theta0=None), "theta0 must be a real number, got None"),
    (dict(td="0, 1, 0"), "td must be real number(s) in m, got the text"),
    (dict(td=DQ([0, sympy.Symbol("x"), 0, 0])), "td must be numeric"),
    (dict(eta="200"), "eta (control gain in 1/s) must be a real number"),
    (dict(tau=True), "tau (sampling time in s) must be a real number"),
])
def test_closed_loop_input_that_is_not_a_number(kwargs, match):
    with pytest.raises(TypeError, match=re.escape(match)):
        closed_loop_position_control(ROBOT, **(dict(theta0=0.3, td=[0.5, 0.5, 0]) | kwargs))


@pytest.mark.parametrize("kwargs,match", [
    (dict(theta0="1.0"), "theta0 must be real number(s) in radians, got the text '1.0'"),
    (dict(theta0=True), "theta0 must be real number(s) in radians, got True"),
    (dict(t_final="0.25"), "t_final (final time in s) must be a real number"),
])
def test_open_loop_input_that_is_not_a_number(kwargs, match):
    with pytest.raises(TypeError, match=re.escape(match)):
        open_loop_velocity_control(ROBOT, **(dict(theta0=0.3, td_dot=[0.5, 0.5, 0]) | kwargs))


def test_trajectory_is_frozen(open_run):
    with pytest.raises(dataclasses.FrozenInstanceError):
        open_run.theta = None


# ---------------------------------------------------------------------- memory, before anything runs
def test_runs_that_could_not_be_recorded_are_refused_before_they_start(monkeypatch):
    from dqlesson import control, control_core

    many = PlanarRobot([0.1] * 64)  # its kinematics are never derived: the refusal comes first
    with pytest.raises(ValueError, match=r"max_iterations = 1000000 steps of a 64-joint robot could need \d+ MB"):
        closed_loop_position_control(many, [0.1] * 64, (0.5, 0.5, 0), max_iterations=MAX_SAMPLES)
    monkeypatch.setattr(control_core, "MEMORY_LIMIT", control.run_bytes(1000, 1))
    closed_loop_position_control(ROBOT, 0.3, (-1, 0, 0), eta=1.0, max_iterations=1000)  # just fits
    with pytest.raises(ValueError, match=r"use at most 1000 steps"):
        closed_loop_position_control(ROBOT, 0.3, (-1, 0, 0), max_iterations=1001)
    with pytest.raises(ValueError, match=r"t_final / tau = 1001 steps"):
        open_loop_velocity_control(ROBOT, 0.3, TD_DOT, t_final=1.0)


@pytest.mark.parametrize("robot, theta0", [(ROBOT, 0.3), (PlanarRobot([1.0, 0.7, 0.5]), [0.3, 0.6, 0.9])],
                         ids=["1-dof", "3-dof"])
def test_the_memory_estimate_bounds_what_a_run_takes(robot, theta0):
    import tracemalloc

    from dqlesson.control import run_bytes

    steps = 20_000
    closed_loop_position_control(robot, theta0, (5, 5, 0), max_iterations=2)  # compiled before measuring
    tracemalloc.start()
    try:
        with pytest.warns(StabilityWarning):
            run = closed_loop_position_control(robot, theta0, (5, 5, 0), eta=2200.0, max_iterations=steps)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert run.iterations == steps  # unstable: it never settles, every step is recorded
    assert peak <= run_bytes(steps, robot.dof)


# ---------------------------------------------------------------------- how a run ended, in numbers
def test_approach_rate_is_the_rate_that_applies():
    from dqlesson.control import approach_rate

    assert approach_rate(ROBOT, TD, 200.0) == pytest.approx((200.0 * math.hypot(*TD[:2]) / lesson.L1, lesson.L1))
    assert approach_rate(HOMEWORK_ROBOT, (0.5, 0.9, 0), 200.0) == (200.0, None)  # inside: J J+ = I
    assert approach_rate(HOMEWORK_ROBOT, (0, 3, 0), 200.0) == pytest.approx((300.0, 2.0))  # stretched: turns as one
    assert approach_rate(object(), TD, 200.0) == (200.0, None)  # a robot of one's own: J J+ = I assumed
    with pytest.raises(ValueError, match="eta"):
        approach_rate(ROBOT, TD, -1.0)


@pytest.mark.parametrize("robot, theta0, td, moved, equilibrium, equidistant", [
    (ROBOT, CLOSED_THETA0, (0, 0, 0), False, True, True),
    (ROBOT, math.pi, (1, 0, 0), False, True, False),
    (HOMEWORK_ROBOT, (0.0, 0.0), (-2, 0, 0), False, True, False),
    (HOMEWORK_ROBOT, (0.0, math.pi), (1, 0, 0), False, True, False),
    (ROBOT, CLOSED_THETA0, TD, True, False, False),
], ids=["centre", "1-dof-away", "stretched-away", "folded", "lesson"])
def test_outcome_says_whether_the_robot_moved_and_where_it_stopped(robot, theta0, td, moved, equilibrium,
                                                                   equidistant):
    outcome = closed_loop_outcome(robot, closed_loop_position_control(robot, theta0, td))
    assert (outcome.moved, outcome.equidistant, outcome.converged) == (moved, equidistant, True)
    assert outcome.equilibrium == (equilibrium and not equidistant)
    assert not outcome.started_on_target
    if equidistant:  # every point of the circle is nearest: the one it is at
        assert outcome.at_nearest and np.allclose(outcome.nearest, outcome.final_t)


def test_outcome_of_a_start_on_the_target_and_its_times():
    on = (math.cos(0.5), math.sin(0.5), 0.0)
    run = closed_loop_position_control(ROBOT, 0.5, on)
    outcome = closed_loop_outcome(ROBOT, run)
    assert outcome.started_on_target and outcome.distance == pytest.approx(0, abs=EXACT)
    assert outcome.last_time == run.time[-1] == (run.iterations - 1) * lesson.TAU


# ---------------------------------------------------------------------- the stability limit, out of reach, the summary
def test_the_1dof_limit_warns_for_the_lesson_panel_at_eta_1000_towards_2_2():
    """Issue 18: η = 1000 1/s, τ = 1 ms, t_d = (2, 2): ητ = 1 < 2, yet ητ‖t_d‖/l1 = 2√2 ≈ 2.83 > 2 (section 8)."""
    with pytest.warns(StabilityWarning, match=re.escape("ητ‖t_d‖/l1 = 2.83 > 2")):
        closed_loop_position_control(OneDofPlanarRobot(1.0), CLOSED_THETA0, (2.0, 2.0, 0.0), eta=1000, tau=0.001,
                                     max_iterations=50)


def test_the_stability_limit_is_the_robots_and_the_targets():
    from dqlesson.control import stability_limit

    one, two = OneDofPlanarRobot(1.0), TwoDofPlanarRobot(1.0, 1.0)
    assert stability_limit(one, (2.0, 2.0, 0.0)) == pytest.approx(2 / math.hypot(2, 2))   # 2 l1 / ‖t_d‖
    assert stability_limit(one, (0.5, 0.0, 0.0)) == pytest.approx(4.0)                    # inside the circle
    assert stability_limit(two, (0.5, 0.5, 0.0)) == 2.0                                   # J J⁺ = I
    assert stability_limit(two, (0.0, 3.0, 0.0)) == pytest.approx(2 * 2 / 3)              # stretched: 2 r / ‖t_d‖
    assert stability_limit(TwoDofPlanarRobot(1.0, 0.5), (0.1, 0.0, 0.0)) == 2.0            # in the hole: still 2
    assert stability_limit(one, (0.0, 0.0, 0.0)) == math.inf                              # the centre: nothing moves


@pytest.mark.parametrize("eta,warns", [(600.0, False), (700.0, True)])
def test_a_2dof_target_beyond_reach_warns_on_its_own_limit(eta, warns):
    """t_d = 3ĵ, reach 2 m: the limit is ητ < 2·2/3 ≈ 1.33, so η = 700 warns and η = 600 does not (ητ < 2 for both)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        closed_loop_position_control(TwoDofPlanarRobot(1.0, 1.0), (0.3, 0.5), (0.0, 3.0, 0.0), eta=eta, tau=0.002,
                                     max_iterations=20, damping=0.1)
    stability = [w for w in caught if issubclass(w.category, StabilityWarning)]
    assert bool(stability) == warns
    if warns:
        assert "ητ‖t_d‖/r = 2.1 > 2" in str(stability[0].message)


@pytest.mark.parametrize("kinematics", ["auto", "methods"])
def test_a_diverging_run_emits_no_numpy_warning(kinematics):
    """A first command that overflows on any CPU (numpy's matmul would warn on the methods path): the run
    ends with speeds that are not finite, and the only warning is the StabilityWarning.

    At θ = (0.3, 1e-9) the arm is stretched to within 1e-9 rad of its singularity (det J = sin θ₂), so
    J⁺t̃ toward (0, 2.5, 0) is about 1e9 rad per m of gain, and with η = 1e307 the exact first speed is
    (1.26e316, −2.52e316) rad/s: 1e8 times the largest float, whatever the order in which a BLAS or a CPU
    sums the product (a speed near 1e308, as with a posture far from the singularity, stays finite on
    some CPUs)."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        warnings.simplefilter("ignore", StabilityWarning)
        run = closed_loop_position_control(HOMEWORK_ROBOT, (0.3, 1e-9), (0.0, 2.5, 0.0), eta=1e307, tau=1.0,
                                           max_iterations=50, kinematics=kinematics)
        assert closed_loop_outcome(HOMEWORK_ROBOT, run).blew_up
    assert not np.isfinite(run.theta_dot[0]).any()


def test_out_of_reach_is_decided_once_with_one_tolerance():
    from dqlesson.control import REACH_TOLERANCE, out_of_reach

    two = TwoDofPlanarRobot(1.0, 1.0)                # reach 2 m: the tolerance is 2 mm
    assert not out_of_reach(two, (0.0, 2.0 + 0.9 * 2 * REACH_TOLERANCE, 0.0))[0]
    beyond, nearest, gap = out_of_reach(two, (0.0, 2.0 + 1.1 * 2 * REACH_TOLERANCE, 0.0))
    assert beyond and np.allclose(nearest, (0.0, 2.0, 0.0)) and gap == pytest.approx(2.2 * REACH_TOLERANCE)


def test_the_summary_says_stopped_and_what_happened_never_converged():
    one = OneDofPlanarRobot(1.0)
    ends = {}
    for name, theta0, td in (("arrived", 0.3, (0.6, 0.8, 0.0)), ("out of reach", CLOSED_THETA0, TD),
                             ("equilibrium", math.pi, (0.8, 0.0, 0.0))):
        ends[name] = closed_loop_outcome(one, closed_loop_position_control(one, theta0, td)).summary
    assert ends["arrived"].startswith("arrived: stopped at the target")
    assert "stopped" in ends["out of reach"] and "nearest to the target, which is out of reach" in ends["out of reach"]
    assert "stopped" in ends["equilibrium"] and "equilibrium" in ends["equilibrium"]
    short = closed_loop_outcome(one, closed_loop_position_control(one, 0.3, TD, max_iterations=5)).summary
    assert short.startswith("did not stop within 5 steps")
    assert not any("converged" in text for text in [*ends.values(), short])
