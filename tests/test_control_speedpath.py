"""The compiled loop (the step written inline, joint-free statements before the loop) gives the
runs of the step-by-step loop bit for bit, and the cheap input checks refuse what the full ones do."""
import math
import warnings

import numpy as np
import pytest

from dqlesson import control_core
from dqlesson.control import closed_loop_position_control
from dqlesson.planar import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot

ROBOTS = [OneDofPlanarRobot(1.0), TwoDofPlanarRobot(1.0, 1.0), TwoDofPlanarRobot(0.8, 0.5), PlanarRobot([1.0, 0.5, 0.3])]


def _step_by_step(robot, theta, td, td_dot, eta, damping, tau, n_steps, threshold):
    """The same run through run_steps and the compiled step called once per step (the path before the inline loop)."""
    source = control_core._FastPath(robot)
    with np.errstate(all="ignore"):
        return control_core.run_steps(source.stepper(td, td_dot, eta, damping), theta, tau, n_steps, robot.dof, threshold)


def _cases():
    rng = np.random.default_rng(27)
    for robot in ROBOTS:
        for _ in range(12):
            theta = [float(v) for v in rng.uniform(-3, 3, robot.dof)]
            td = (*map(float, rng.uniform(-2.5, 2.5, 2)), float(rng.choice([0.0, 0.2])))
            eta, damping = float(rng.choice([50.0, 200.0, 3000.0])), float(rng.choice([0.0, 0.01, 0.5]))
            yield robot, theta, td, (0.0, 0.0, 0.0), eta, damping, 0.001, 2000, 0.001
            yield robot, theta, (0.0, 0.0, 0.0), (1.0, -0.5, 0.3), 0.0, damping, 0.001, 300, None   # open loop
    for robot in ROBOTS[1:]:  # starts on the singularity (stretched): the SVD steps in
        yield robot, [0.0] * robot.dof, (0.0, float(robot.reach) + 0.5, 0.0), (0.0, 0.0, 0.0), 200.0, 0.0, 0.001, 500, 0.001
    yield ROBOTS[0], [1.0], (2.0, 2.0, 0.0), (0.0, 0.0, 0.0), 1e300, 0.0, 0.001, 50, 0.001   # blows up, stops at inf


@pytest.mark.parametrize("case", list(_cases()), ids=lambda c: f"{c[0]!r}-{c[5]}")
def test_the_inline_loop_gives_the_step_by_step_run_bit_for_bit(case):
    robot, theta, td, td_dot, eta, damping, tau, n_steps, threshold = case
    rows, thetas, stopped = control_core._FastPath(robot).loop(list(theta), td, td_dot, eta, damping, tau, n_steps, threshold)
    expected_rows, expected_thetas, expected_stopped = _step_by_step(robot, list(theta), td, td_dot, eta, damping, tau,
                                                                     n_steps, threshold)
    assert stopped == expected_stopped
    assert np.array_equal(np.asarray(rows), np.asarray(expected_rows), equal_nan=True)
    assert np.array_equal(np.asarray(thetas), np.asarray(expected_thetas))


def test_the_singular_start_took_the_svd_and_the_blow_up_ended_the_run():
    robot = ROBOTS[1]
    rows, _, _ = control_core._FastPath(robot).loop([0.0, 0.0], (0.0, 2.5, 0.0), (0.0, 0.0, 0.0), 200.0, 0.0, 0.001, 5, 0.001)
    assert math.isnan(rows[control_core.row_layout(2).det])          # the first row's determinant: NaN marks the SVD
    # an infinite gain makes the first step's speed infinite or NaN on any machine: the run ends after it
    _, thetas, stopped = control_core._FastPath(ROBOTS[0]).loop([1.0], (2.0, 2.0, 0.0), (0.0, 0.0, 0.0), math.inf, 0.0, 0.001,
                                                          50, 0.001)
    assert len(thetas) == 1 and not stopped


def test_the_run_is_the_lessons_whatever_the_form_of_the_inputs():
    """Plain floats take the cheap checks, everything else the full ones: the same run either way."""
    robot = OneDofPlanarRobot(1.0)
    plain = closed_loop_position_control(robot, 1.38841, (0.16, -0.78, 0.0), eta=200.0, tau=0.001)
    for theta0, td, eta in [(np.float64(1.38841), [0.16, -0.78, 0], 200), ([1.38841], np.array([0.16, -0.78, 0.0]),
                                                                            np.float64(200.0))]:
        other = closed_loop_position_control(robot, theta0, td, eta=eta, tau=0.001)
        assert np.array_equal(other.theta, plain.theta) and other.iterations == plain.iterations == 73


@pytest.mark.parametrize("kwargs, message", [
    (dict(theta0=math.nan), "theta0"), (dict(theta0=[0.1, 0.2]), "theta0"), (dict(td=(0.1, math.inf, 0.0)), "td"),
    (dict(td=(0.1, 0.2)), "td"), (dict(eta=-1.0), "eta"), (dict(eta=math.inf), "eta"),
    (dict(tau=0.0), "tau"), (dict(threshold=math.nan), "threshold"), (dict(max_iterations=0), "max_iterations"),
    (dict(max_iterations=True), "max_iterations"), (dict(damping=-0.5), "damping"), (dict(damping=math.inf), "damping"),
])
def test_the_cheap_checks_refuse_what_the_full_ones_refuse(kwargs, message):
    arguments = dict(theta0=0.3, td=(0.5, 0.5, 0.0)) | kwargs
    with pytest.raises((TypeError, ValueError), match=message):
        closed_loop_position_control(OneDofPlanarRobot(1.0), **arguments)


def test_a_stable_run_skips_the_stability_check_only_when_it_is_stable():
    robot = OneDofPlanarRobot(1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        closed_loop_position_control(robot, 0.3, (2.0, 2.0, 0.0), eta=200.0)  # ητ‖t_d‖/l1 = 0.57: no warning
    for _ in range(2):  # the second time from the cache of limits
        with pytest.warns(control_core.StabilityWarning, match="2.83"):
            closed_loop_position_control(robot, 0.3, (2.0, 2.0, 0.0), eta=1000.0, max_iterations=10)


def test_the_fast_path_is_kept_per_lengths_and_refuses_symbolic_lengths():
    import sympy
    assert control_core.kinematics_source(TwoDofPlanarRobot(1.0, 1.0), "auto", 2) is \
        control_core.kinematics_source(TwoDofPlanarRobot(1.0, 1.0), "auto", 2)
    with pytest.raises(TypeError, match="symbolic"):
        closed_loop_position_control(OneDofPlanarRobot(sympy.Symbol("l1", positive=True)), 0.3, (0.5, 0.5, 0.0))
