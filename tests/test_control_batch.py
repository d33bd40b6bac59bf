"""Batched controllers: run b of a batch is the one-at-a-time run, stop rule and all."""
import math
import re
import warnings

import numpy as np
import pytest

from dqlesson import vec3
from dqlesson.lessons import part1 as lesson
from dqlesson.control import (RobotMethodError, StabilityWarning, closed_loop_position_control,
                              closed_loop_position_control_batch, open_loop_velocity_control,
                              open_loop_velocity_control_batch)
from dqlesson.planar import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

RNG = np.random.default_rng(2024)
ROBOT = OneDofPlanarRobot(lesson.L1)
HOMEWORK_ROBOT = TwoDofPlanarRobot(*lesson.HOMEWORK_LENGTHS)
OPEN_THETA0, TD_DOT = lesson.OPEN_LOOP_THETA0_SLIDER.value, lesson.OPEN_LOOP_VELOCITY
CLOSED_THETA0, TD = lesson.CLOSED_LOOP_THETA0_SLIDER.value, lesson.CLOSED_LOOP_TD
#: (robot, theta0, td): the lesson's closed loop, the homework's, and the stretched arm's singular start.
CLOSED_LOOPS = [(ROBOT, CLOSED_THETA0, TD), (HOMEWORK_ROBOT, lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD),
                (HOMEWORK_ROBOT, (0.0, 0.0), (0.0, 1.0, 0.0))]
CLOSED_LOOP_IDS = ["lesson", "homework", "singular-start"]
#: Rounding of a few float operations on numbers of order one.
EXACT = 1e-12
#: The fast path against the robot's own methods, over a whole run.
PATHS = 1e-9
#: The damped formula written with numpy against the controller, over a whole run.
FORMULA = 1e-9
#: A bound on the runs that never settle.
MAX_ITERATIONS = 3000


def random_targets(B, radius):
    """Targets in the plane up to ``radius`` (beyond the reach too) with some z."""
    return np.c_[RNG.uniform(-radius, radius, (B, 2)), RNG.uniform(-0.3, 0.3, B)]


# ---------------------------------------------------------------------- run b is the single run
@pytest.mark.parametrize("robot", [OneDofPlanarRobot(1.0), OneDofPlanarRobot(0.7), TwoDofPlanarRobot(1.0, 0.5),
                                   TwoDofPlanarRobot(1.0, 1.0), PlanarRobot([0.5, 0.4, 0.3])])
def test_closed_loop_batch_equals_one_at_a_time(robot, same_run):
    B, max_iterations = 12, 1000
    theta0 = RNG.uniform(-math.pi, math.pi, (B, robot.dof))
    td = random_targets(B, 1.3 * robot.reach)  # about a third beyond the reach
    batch = closed_loop_position_control_batch(robot, theta0, td, max_iterations=max_iterations)
    assert batch.size == B and batch.dof == robot.dof and batch.final_theta.shape == (B, robot.dof)
    reachable = 0
    for b in range(B):
        single = closed_loop_position_control(robot, theta0[b], td[b], max_iterations=max_iterations)
        same_run(batch.run(b), single)
        assert batch.iterations[b] == single.iterations and batch.converged[b] == single.converged
        reachable += np.hypot(*td[b, :2]) < robot.reach
    assert 0 < reachable < B


def test_batch_over_gains_and_sampling_times_including_unstable(same_run):
    eta = np.array([50.0, lesson.ETA, 1000.0, 2400.0, 3000.0])
    tau = np.array([lesson.TAU, lesson.TAU, 0.0015, lesson.TAU, lesson.TAU])
    max_iterations = 2000
    # only η = 3000 passes this target's limit ητ|t_d|/l1 < 2 (|t_d| = 0.796 m): 3000·0.001·0.796 = 2.39
    with pytest.warns(StabilityWarning, match=re.escape("1 of 5 runs are at or beyond the limit (the first: "
                                                        "ητ‖t_d‖/l1 = 2.39 > 2)")):
        batch = closed_loop_position_control_batch(ROBOT, CLOSED_THETA0, TD, eta=eta, tau=tau,
                                                   max_iterations=max_iterations)
    for b in range(5):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", StabilityWarning)
            single = closed_loop_position_control(ROBOT, CLOSED_THETA0, TD, eta=eta[b], tau=tau[b],
                                                  max_iterations=max_iterations)
        same_run(batch.run(b), single)
    # eta tau = 2.4 still converges for this target inside the circle (effective gain 2.4 |td| / l1 < 2)
    assert batch.converged.tolist() == [True, True, True, True, False]


def test_exactly_singular_and_antipodal_starts(same_run):
    theta0 = np.array([[0.0, 0.0], [0.3, math.pi], [0.0, math.pi / 2], [1.0, 1e-12]])
    td = np.array([[0.0, 1.0, 0.0], [1.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0, 2.5, 0.0]])
    max_iterations = 500
    batch = closed_loop_position_control_batch(HOMEWORK_ROBOT, theta0, td, max_iterations=max_iterations)
    for b in range(len(td)):
        same_run(batch.run(b), closed_loop_position_control(HOMEWORK_ROBOT, theta0[b], td[b],
                                                            max_iterations=max_iterations))
    # the 1-DoF robot started exactly opposite its target: J+ (t - td) = 0, the rule stops at once
    batch = closed_loop_position_control_batch(ROBOT, [math.pi, 0.0], [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert batch.iterations.tolist()[0] == 2 and batch.converged.all()
    np.testing.assert_allclose(batch.final_theta[0], [math.pi], atol=EXACT)  # stuck at the farthest point


@pytest.mark.parametrize("robot", [OneDofPlanarRobot(1.0), TwoDofPlanarRobot(1.0, 0.5)])
def test_open_loop_batch_equals_one_at_a_time(robot, same_run):
    B, t_final = 6, 0.1
    theta0 = RNG.uniform(-3, 3, (B, robot.dof))
    td_dot = RNG.uniform(-4, 4, (B, 3))
    batch = open_loop_velocity_control_batch(robot, theta0, td_dot, t_final=t_final)
    assert batch.converged.all() and batch.error is None
    for b in range(B):
        same_run(batch.run(b), open_loop_velocity_control(robot, theta0[b], td_dot[b], t_final=t_final))


# ---------------------------------------------------------------------- damping
#: The dampings of the single = batched comparison, from none to strong.
DAMPINGS = [0.0, 1e-160, 1e-12, 1e-9, 1e-8, 1e-3, 0.1, 1.0]
#: Damping through the float's extremes: every finite λ >= 0 must give a finite run.
EXTREME_DAMPINGS = [0.0, 1e-300, 1e-160, 1e-12, 1e-3, 1.0, 1e150, 1e154, 1e200, 1e308]


@pytest.mark.parametrize("damping", DAMPINGS)
@pytest.mark.parametrize("robot,theta0,td", CLOSED_LOOPS, ids=CLOSED_LOOP_IDS)
def test_damped_closed_loop_single_equals_batched_exactly(robot, theta0, td, damping, same_run):
    batch = closed_loop_position_control_batch(robot, theta0, td, damping=damping, max_iterations=MAX_ITERATIONS)
    same_run(batch.run(0), closed_loop_position_control(robot, theta0, td, damping=damping,
                                                        max_iterations=MAX_ITERATIONS))


@pytest.mark.parametrize("damping", DAMPINGS)
@pytest.mark.parametrize("robot,theta0", [(ROBOT, OPEN_THETA0), (HOMEWORK_ROBOT, (0.0, 0.0))],
                         ids=["lesson", "singular-start"])
def test_damped_open_loop_single_equals_batched_exactly(robot, theta0, damping, same_run):
    same_run(open_loop_velocity_control_batch(robot, theta0, TD_DOT, damping=damping).run(0),
             open_loop_velocity_control(robot, theta0, TD_DOT, damping=damping))


def test_one_damping_per_run(same_run):
    theta0 = [[0.0, math.pi / 2], [0.3, 1.0], [-1.0, 2.0]]
    td = [lesson.HOMEWORK_TD, [0, 2.5, 0], [1.0, 0.5, 0]]
    damping = [0.0, 0.3, 0.1]
    batch = closed_loop_position_control_batch(HOMEWORK_ROBOT, theta0, td, damping=damping)
    np.testing.assert_array_equal(batch.damping, damping)
    for b in range(3):
        same_run(batch.run(b), closed_loop_position_control(HOMEWORK_ROBOT, theta0[b], td[b], damping=damping[b]))


def test_damped_batch_follows_the_damped_formula():
    damping, steps = 0.1, 400
    theta0, td = np.array(lesson.HOMEWORK_THETA0), np.array([0.0, 2.2, 0.0])  # beyond the reach
    batch = closed_loop_position_control_batch(HOMEWORK_ROBOT, theta0, td, damping=[0.0, damping],
                                               max_iterations=steps)
    theta, thetas = theta0.copy(), []
    for _ in range(batch.iterations[1]):
        J = HOMEWORK_ROBOT.translation_jacobian(theta)
        error = vec3(HOMEWORK_ROBOT.fkm(theta)) - td
        thetas.append(theta)
        theta = theta + lesson.TAU * (J.T @ np.linalg.solve(J @ J.T + damping ** 2 * np.eye(3), -lesson.ETA * error))
    np.testing.assert_allclose(batch.run(1).theta, thetas, atol=FORMULA)
    # damping bounds the joint speeds the plain pseudo-inverse lets grow at the stretched arm
    speeds, at_least = np.abs(batch.theta_dot).max(axis=(0, 2)), 10
    assert speeds[1] < speeds[0] / at_least


def assert_finite_batch(batch):
    for field in ("theta", "theta_dot", "t", "t_dot", "final_theta"):
        assert np.all(np.isfinite(getattr(batch, field))), field


@pytest.mark.parametrize("damping", EXTREME_DAMPINGS)
@pytest.mark.parametrize("robot,theta0,td", CLOSED_LOOPS, ids=CLOSED_LOOP_IDS)
def test_every_finite_damping_gives_finite_batched_runs_and_no_runtime_warning(robot, theta0, td, damping):
    # the batched law computes with numpy under errstate: overflow or 0/0 must not reach the student
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        assert_finite_batch(closed_loop_position_control_batch(robot, theta0, td, damping=damping, max_iterations=1000))
        assert_finite_batch(open_loop_velocity_control_batch(robot, theta0, TD_DOT, damping=damping))


# ---------------------------------------------------------------------- robots users write
def test_a_duck_typed_robot_runs_batched(user_robot, same_run):
    theta0 = [lesson.HOMEWORK_THETA0, (0.3, 1.0)]
    td = [lesson.HOMEWORK_TD, (0.5, 0.9, 0.0)]
    batch = closed_loop_position_control_batch(user_robot, theta0, td)
    for b in range(2):
        same_run(batch.run(b), closed_loop_position_control(user_robot, theta0[b], td[b]))
        same_run(batch.run(b), closed_loop_position_control(HOMEWORK_ROBOT, theta0[b], td[b]), atol=PATHS)
    velocity, t_final = (0.3, -0.2, 0.1), 0.05
    same_run(open_loop_velocity_control_batch(user_robot, theta0[0], velocity, t_final=t_final).run(0),
             open_loop_velocity_control(HOMEWORK_ROBOT, theta0[0], velocity, t_final=t_final), atol=PATHS)


def test_an_unusable_answer_in_a_batch_names_the_method_and_the_step(faulty_robot):
    at = 2
    with pytest.raises(RobotMethodError, match=re.escape(f"_FaultyRobot.translation_jacobian(theta) at step {at} ")
                       + ".*returned shape \\(2, 3\\)"):
        closed_loop_position_control_batch(faulty_robot("translation_jacobian", np.zeros((2, 3)), at),
                                           lesson.HOMEWORK_THETA0, lesson.HOMEWORK_TD)


# ---------------------------------------------------------------------- histories, inputs
def test_histories_are_frozen_after_each_run_stops():
    batch = closed_loop_position_control_batch(ROBOT, [0.0, 0.0], [[0.0, 1.0, 0.0], [0.0, 0.05, 0.0]])
    K = batch.iterations.max()
    short = int(np.argmin(batch.iterations))
    n = batch.iterations[short]
    assert batch.theta.shape == (K, 2, 1) and batch.error.shape == (K, 2, 3) and batch.time.shape == (K, 2)
    np.testing.assert_array_equal(batch.theta[n:, short], np.broadcast_to(batch.theta[n - 1, short], (K - n, 1)))
    np.testing.assert_array_equal(batch.error_norm[:n, short], batch.run(short).error_norm)
    assert batch.time[-1, short] == (n - 1) * lesson.TAU


def test_shared_inputs_broadcast():
    robot = TwoDofPlanarRobot(1.0, 0.5)
    batch = closed_loop_position_control_batch(robot, [0.2, 0.4], [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0]])
    assert batch.size == 2 and batch.theta.shape[1:] == (2, 2)
    one = closed_loop_position_control_batch(ROBOT, [0.1, 0.2, 0.3], (0.0, 1.0, 0.0))
    assert one.size == 3 and one.final_theta.shape == (3, 1)


@pytest.mark.parametrize("kwargs,match", [
    (dict(theta0=[[0.1, 0.2, 0.3]]), "theta0 must have shape (2,) or (B, 2) in radians"),
    (dict(td=[1, 2]), "td must have shape (3,) or (B, 3) in m"), (dict(td=[[0, 0, math.nan]]), "td must be finite"),
    (dict(eta=[200, -1]), "eta must be finite numbers with 0 < eta (control gain in 1/s)"),
    (dict(tau=0), "tau must be finite numbers with 0 < tau (sampling time in s)"),
    (dict(damping=-0.1), "damping must be finite numbers with 0 <= damping"),
    (dict(eta=[[1.0]]), "eta must be one number or one per run"),
    (dict(theta0=np.zeros((3, 2)), td=np.zeros((2, 3))), "1 or the same number B of runs"),
    (dict(max_iterations=0), "max_iterations must be a whole number"),
])
def test_batch_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=re.escape(match)):
        closed_loop_position_control_batch(HOMEWORK_ROBOT, **(dict(theta0=[0.1, 0.2], td=[0.5, 0.5, 0]) | kwargs))


@pytest.mark.parametrize("kwargs,match", [
    (dict(theta0="a"), "theta0 must be real number(s) in radians, got the text 'a'"),
    (dict(theta0=[True, False]), "theta0 must be real number(s) in radians"),
    (dict(damping="0.1"), "damping must be real number(s)"),
])
def test_batch_input_that_is_not_a_number(kwargs, match):
    with pytest.raises(TypeError, match=re.escape(match)):
        closed_loop_position_control_batch(HOMEWORK_ROBOT, **(dict(theta0=[0.1, 0.2], td=[0.5, 0.5, 0]) | kwargs))


@pytest.mark.parametrize("kwargs,match", [
    (dict(t_final=1e308), "at most"), (dict(td_dot=[[1, math.inf, 0]]), "td_dot must be finite"),
    (dict(damping=[0.1, -1]), "damping must be finite numbers with 0 <= damping"),
])
def test_open_loop_batch_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=re.escape(match)):
        open_loop_velocity_control_batch(ROBOT, **(dict(theta0=[0.1, 0.2], td_dot=[0.5, 0.5, 0]) | kwargs))


def test_run_index_checked():
    batch = closed_loop_position_control_batch(ROBOT, [0.1, 0.2], (0.0, 1.0, 0.0))
    for b in (2, -3, 1.0, True):
        with pytest.raises(ValueError, match=re.escape(f"run index must be a whole number in [-2, 2), got {b!r}")):
            batch.run(b)
    assert batch.run(-1).iterations == batch.iterations[1]


# ---------------------------------------------------------------------- memory
def test_a_batch_stops_recording_before_it_passes_the_memory_limit(monkeypatch):
    from dqlesson import control, control_core

    theta0 = np.linspace(-1, 1, 100)
    monkeypatch.setattr(control_core, "MEMORY_LIMIT", control.run_bytes(500, 1, 100) // 2)  # 500 steps of 100 runs
    unstable = pytest.warns(StabilityWarning)  # so that the runs never settle
    with unstable, pytest.raises(ValueError, match=r"100 runs have recorded 500 steps .* history=False"):
        closed_loop_position_control_batch(ROBOT, theta0, (3, 3, 0), eta=2200.0, max_iterations=2000)
    with pytest.warns(StabilityWarning):
        batch = closed_loop_position_control_batch(ROBOT, theta0, (3, 3, 0), eta=2200.0, max_iterations=2000,
                                                   history=False)
    assert (batch.iterations == 2000).all() and batch.final_theta.shape == (100, 1)
    with pytest.raises(ValueError, match=r"run\(0\) needs the runs' histories"):
        batch.run(0)
    with pytest.raises(ValueError, match="history=False"):
        batch.t
    monkeypatch.setattr(control_core, "MEMORY_LIMIT", 2 ** 10)
    with pytest.raises(ValueError, match="one step = 1 steps for each of 100 runs"):
        closed_loop_position_control_batch(ROBOT, theta0, TD)


def test_histories_are_refused_before_they_would_pass_the_memory_limit(monkeypatch):
    from dqlesson import control_core

    batch = closed_loop_position_control_batch(ROBOT, np.linspace(-1, 1, 50), TD)
    run = batch.run(3)  # one run at a time is always possible
    monkeypatch.setattr(control_core, "MEMORY_LIMIT", 8 * batch.iterations.max() * batch.size * 4)
    assert batch.theta.shape == (batch.iterations.max(), 50, 1)  # (K, B, 1): fits
    with pytest.raises(ValueError, match=r"t of 50 runs over \d+ samples could need .* \.run\(b\)"):
        batch.t
    np.testing.assert_array_equal(batch.run(3).theta, run.theta)
