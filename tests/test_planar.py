"""Planar robots: FKM through the DQ product, IK branches, Jacobians, the workspace, checked input."""
import math
import re

import numpy as np
import pytest
import sympy

from dqlesson import E_, drawing, i_, j_, k_, translation, vec3
from dqlesson.kinematics import link_poses
from dqlesson.planar import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot
from dqlesson.symbolic import finite_difference_jacobian, joint_symbols, length_symbols

ANGLES = np.random.default_rng(7).uniform(-8, 8, size=(25, 4))
#: Rounding of a few float operations on numbers of order one.
EXACT = 1e-12
#: Central differences (h = 1e-6) against an analytic derivative.
FD_TOLERANCE = 1e-8
#: Not numbers: refused with a TypeError wherever a joint value or a length is expected.
NOT_NUMBERS = ["1.0", True, np.bool_(False), None]


def fkm_vector(robot):
    """The robot's FKM as a function R^n -> R^3 (for finite differences)."""
    return lambda q: vec3(robot.fkm(list(q)))


# ---------------------------------------------------------------------- kinematics
def test_one_dof_fkm_is_the_lessons_pose_product():
    l1 = 1.3
    robot = OneDofPlanarRobot(l1)
    for theta1 in ANGLES[:, 0]:
        x = (math.cos(theta1 / 2) + k_ * math.sin(theta1 / 2)) * (1 + 0.5 * E_ * i_ * l1)
        assert robot.fkm(theta1) == translation(x)
        assert robot.pose(theta1) == x
        np.testing.assert_allclose(vec3(robot.fkm(theta1)), [l1 * math.cos(theta1), l1 * math.sin(theta1), 0],
                                   atol=EXACT)


def test_one_dof_symbolic_fkm_and_jacobian():
    theta1, l1 = sympy.Symbol("theta1", real=True), sympy.Symbol("l1", positive=True)
    robot = OneDofPlanarRobot(l1)
    assert robot.fkm(theta1) == l1 * sympy.cos(theta1) * i_ + l1 * sympy.sin(theta1) * j_
    J = robot.translation_jacobian(theta1)
    assert J == sympy.Matrix([-l1 * sympy.sin(theta1), l1 * sympy.cos(theta1), 0])
    # hand-derived (the lesson's) = differentiated (the general chain's)
    assert sympy.simplify(J - PlanarRobot([l1]).translation_jacobian(theta1)) == sympy.zeros(3, 1)


def test_one_dof_hand_derived_jacobian_equals_the_compiled_one():
    robot = OneDofPlanarRobot(0.7)
    for theta1 in ANGLES[:, 0]:
        np.testing.assert_allclose(robot.translation_jacobian(theta1), robot.chain.jacobian([theta1]), atol=EXACT)


def test_symbolic_equals_numeric_after_substitution():
    for robot_n, robot_s, q in [
        (TwoDofPlanarRobot(1.0, 0.5), TwoDofPlanarRobot(*length_symbols(2)), joint_symbols(2)),
        (PlanarRobot([0.4, 0.3, 0.2]), PlanarRobot(length_symbols(3)), joint_symbols(3)),
    ]:
        for theta in ANGLES[:5, :robot_n.dof]:
            values = {**dict(zip(q, theta)), **dict(zip(robot_s.lengths, robot_n.lengths))}
            assert robot_s.fkm(q).subs(values) == robot_n.fkm(theta)
            J = np.array(robot_s.translation_jacobian(q).subs(values), dtype=float)
            np.testing.assert_allclose(J, robot_n.translation_jacobian(theta), atol=EXACT)


def test_symbolic_jacobian_at_given_values_is_substituted_and_simplified():
    robot, a = TwoDofPlanarRobot(*length_symbols(2)), sympy.Symbol("a", real=True)
    l1, l2 = robot.lengths
    assert robot.translation_jacobian([a, 0]) == sympy.Matrix([[-(l1 + l2) * sympy.sin(a), -l2 * sympy.sin(a)],
                                                               [(l1 + l2) * sympy.cos(a), l2 * sympy.cos(a)], [0, 0]])


@pytest.mark.parametrize("robot", [OneDofPlanarRobot(1.0), TwoDofPlanarRobot(1.0, 0.5),
                                   PlanarRobot([0.5, 0.4, 0.3, 0.2])])
def test_jacobian_equals_finite_differences(robot):
    for theta in ANGLES[:10, :robot.dof]:
        fd = finite_difference_jacobian(fkm_vector(robot), theta)
        np.testing.assert_allclose(robot.translation_jacobian(theta), fd, atol=FD_TOLERANCE)


def test_two_dof_closed_form():
    l1, l2 = 1.0, 0.5
    robot = TwoDofPlanarRobot(l1, l2)
    for a, b, *_ in ANGLES:
        expected = [l1 * math.cos(a) + l2 * math.cos(a + b), l1 * math.sin(a) + l2 * math.sin(a + b), 0]
        np.testing.assert_allclose(vec3(robot.fkm([a, b])), expected, atol=EXACT)
        np.testing.assert_allclose(robot.joint_positions([a, b]),
                                   [[0, 0, 0], [l1 * math.cos(a), l1 * math.sin(a), 0], expected], atol=EXACT)


def test_longer_chain_symbolic_equals_numeric_and_finite_differences():
    lengths = [0.5, 0.45, 0.4, 0.35]
    q, l = joint_symbols(4), length_symbols(4)
    symbolic_robot, robot = PlanarRobot(l), PlanarRobot(lengths)
    t, J = vec3(symbolic_robot.fkm(q)), symbolic_robot.translation_jacobian(q)
    theta = np.random.default_rng(77).uniform(-math.pi, math.pi, 4)
    values = {**dict(zip(q, theta)), **dict(zip(l, lengths))}
    # against the joint positions summed by hand: the end effector is sum_i l_i (cos, sin)(theta_1 + ... + theta_i)
    phi = np.cumsum(theta)
    by_hand = [np.dot(lengths, np.cos(phi)), np.dot(lengths, np.sin(phi)), 0.0]
    np.testing.assert_allclose(np.array(t.subs(values), dtype=float).ravel(), by_hand, atol=EXACT)
    np.testing.assert_allclose(vec3(robot.fkm(theta)), by_hand, atol=EXACT)
    np.testing.assert_allclose(np.array(J.subs(values), dtype=float), robot.translation_jacobian(theta), atol=EXACT)
    np.testing.assert_allclose(robot.translation_jacobian(theta), finite_difference_jacobian(fkm_vector(robot), theta),
                               atol=FD_TOLERANCE)


def test_pose_and_joint_positions_are_the_link_poses():
    robot = PlanarRobot([0.5, 0.4, 0.3])
    for theta in ANGLES[:5, :3]:
        poses = link_poses(theta, robot.lengths)
        assert robot.pose(theta) == poses[-1]
        np.testing.assert_allclose(robot.joint_positions(theta), [vec3(translation(x)) for x in poses], atol=EXACT)


# ---------------------------------------------------------------------- inverse kinematics
def test_ikm_branches_and_round_trip():
    l1 = 2.0
    robot = OneDofPlanarRobot(l1)
    for value in np.linspace(-l1, l1, 41):
        theta1, other = robot.ikm_branches("tx", value)
        assert theta1 == robot.ikm_tx(value) and other == -theta1 and 0 <= theta1 <= math.pi
        for solution in (theta1, other):
            assert abs(vec3(robot.fkm(solution))[0] - value) < EXACT
        theta1, other = robot.ikm_branches("ty", value)
        assert theta1 == robot.ikm_ty(value) and other == math.pi - theta1 and -math.pi / 2 <= theta1 <= math.pi / 2
        for solution in (theta1, other):
            assert abs(vec3(robot.fkm(solution))[1] - value) < EXACT
    # the companion coordinate of ikm_ty is t_x = l1 cos(asin(ty / l1)) (the lesson's slip corrected)
    ty = -0.32
    np.testing.assert_allclose(vec3(robot.fkm(robot.ikm_ty(ty)))[0], l1 * math.cos(math.asin(ty / l1)))


def test_symbolic_ikm_branches():
    l1, y = sympy.Symbol("l1", positive=True), sympy.Symbol("y", real=True)
    assert OneDofPlanarRobot(l1).ikm_branches("ty", y) == (sympy.asin(y / l1), sympy.pi - sympy.asin(y / l1))
    assert OneDofPlanarRobot(l1).ikm_branches("tx", y) == (sympy.acos(y / l1), -sympy.acos(y / l1))


def test_ikm_branches_refuses_other_coordinates():
    with pytest.raises(ValueError, match=re.escape("coordinate must be 'tx' or 'ty', got 'tz'")):
        OneDofPlanarRobot(1).ikm_branches("tz", 0.5)


@pytest.mark.parametrize("method,value", [("ikm_tx", 1.01), ("ikm_tx", -3), ("ikm_ty", 1.5)])
def test_ikm_out_of_reach_names_value_and_range(method, value):
    name = method[-2:]
    with pytest.raises(ValueError, match=re.escape(f"{name} = {float(value)!r} m is out of reach") + ".*"
                       + re.escape(f"{name} in [-1.0, 1.0]")):
        getattr(OneDofPlanarRobot(1), method)(value)


@pytest.mark.parametrize("method", ["ikm_tx", "ikm_ty"])
def test_ikm_refuses_nan_and_non_numbers(method):
    name = method[-2:]
    with pytest.raises(ValueError, match=rf"^{name} \(a coordinate in m\) must be a finite number"):
        getattr(OneDofPlanarRobot(1), method)(math.nan)
    for value in NOT_NUMBERS:
        with pytest.raises(TypeError, match=rf"^{name} \(a coordinate in m\) must be a real number"):
            getattr(OneDofPlanarRobot(1), method)(value)


# ---------------------------------------------------------------------- the workspace
def test_nearest_reachable_point_of_the_one_link_circle():
    robot = OneDofPlanarRobot(1.0)
    np.testing.assert_allclose(robot.nearest_reachable_point([0.0, -2.0, 0.5]), [0, -1, 0], atol=EXACT)
    np.testing.assert_allclose(robot.nearest_reachable_point([0.16, -0.78, 0]),
                               np.array([0.16, -0.78, 0]) / math.hypot(0.16, -0.78), atol=EXACT)
    np.testing.assert_array_equal(robot.nearest_reachable_point([0, 0, 1]), [1, 0, 0])  # every point is nearest


def test_nearest_reachable_point_of_the_two_link_annulus():
    robot = TwoDofPlanarRobot(1.0, 0.4)  # reaches 0.6 <= |t| <= 1.4
    np.testing.assert_allclose(robot.nearest_reachable_point([0.0, 0.3, 0.0]), [0, 0.6, 0], atol=EXACT)
    np.testing.assert_allclose(robot.nearest_reachable_point([0.0, 2.0, 0.0]), [0, 1.4, 0], atol=EXACT)
    np.testing.assert_array_equal(robot.nearest_reachable_point([0.5, 0.5, 0.0]), [0.5, 0.5, 0.0])
    np.testing.assert_array_equal(TwoDofPlanarRobot(1, 1).nearest_reachable_point([0, 0, 0]), [0, 0, 0])


@pytest.mark.parametrize("point,error,match", [
    ([math.nan, 0, 0], ValueError, "point must be finite"), ([math.inf, 0, 0], ValueError, "point must be finite"),
    ([1, 0], ValueError, "point must have 3 value(s) in m"), ("abc", TypeError, "point must be real number(s) in m"),
])
def test_nearest_reachable_point_refuses_bad_points(point, error, match):
    with pytest.raises(error, match=re.escape(match)):
        OneDofPlanarRobot(1).nearest_reachable_point(point)


# ---------------------------------------------------------------------- lengths and joint values
def test_lengths_reach_and_repr():
    robot = PlanarRobot([1, 0.5, np.float64(0.25)])
    assert robot.lengths == (1, 0.5, 0.25) and type(robot.lengths[0]) is int and type(robot.lengths[2]) is float
    assert robot.dof == 3 and robot.reach == 1.75 and repr(robot) == "PlanarRobot(1, 0.5, 0.25)"
    assert (OneDofPlanarRobot(2).l1, TwoDofPlanarRobot(1, 0.5).l2) == (2, 0.5)
    assert repr(TwoDofPlanarRobot(1, 1)) == "TwoDofPlanarRobot(1, 1)"
    assert PlanarRobot(0.5).lengths == (0.5,) and not robot.is_symbolic


@pytest.mark.parametrize("length", [0, -1, math.nan, math.inf])
def test_bad_lengths(length):
    with pytest.raises(ValueError, match=re.escape("l1 (a link length in metres) must be a positive, finite number")):
        OneDofPlanarRobot(length)
    with pytest.raises(ValueError, match=re.escape("l2 (a link length in metres) must be a positive, finite number")):
        TwoDofPlanarRobot(1, length)


@pytest.mark.parametrize("length", NOT_NUMBERS)
def test_lengths_that_are_not_numbers(length):
    with pytest.raises(TypeError, match=re.escape("l1 (a link length in metres) must be a real number")):
        OneDofPlanarRobot(length)
    with pytest.raises(TypeError, match=re.escape("l2 (a link length in metres) must be a real number")):
        TwoDofPlanarRobot(1, length)


def test_symbolic_lengths():
    l1 = sympy.Symbol("l1", positive=True)
    robot = TwoDofPlanarRobot(l1, 0.5)
    assert robot.is_symbolic and robot.lengths == (l1, 0.5)
    with pytest.raises(TypeError, match="has symbolic lengths; give numbers"):
        robot.chain
    with pytest.raises(ValueError, match="l1 must be a positive length, got -1"):
        PlanarRobot([sympy.Integer(-1)])
    with pytest.raises(ValueError, match="at least one link length"):
        PlanarRobot([])


def test_check_theta_gives_a_tuple_of_floats_or_of_sympy_values():
    two = TwoDofPlanarRobot(1, 1)
    assert OneDofPlanarRobot(1).check_theta(np.float64(0.3)) == (0.3,)
    assert two.check_theta(np.array([[0.1], [0.2]])) == (0.1, 0.2)
    assert all(type(v) is float for v in two.check_theta([np.int64(1), np.float32(0.5)]))
    a = sympy.Symbol("a", real=True)
    assert two.check_theta(sympy.Matrix([0.25, a])) == (sympy.Float(0.25), a)
    assert two.check_theta([a, 1]) == (a, sympy.Integer(1))


def test_check_theta_names_the_argument_and_the_robot():
    two = TwoDofPlanarRobot(1, 1)
    with pytest.raises(ValueError, match=re.escape("theta0 must have 2 value(s) in radians, got 1: [0.1] "
                                                   "(for TwoDofPlanarRobot(1, 1))")):
        two.check_theta([0.1], name="theta0")
    with pytest.raises(ValueError, match=re.escape("theta must have 2 joint value(s) in radians for "
                                                   "TwoDofPlanarRobot(1, 1), got 1")):
        two.check_theta([sympy.Symbol("a")])
    with pytest.raises(ValueError, match=re.escape("theta must be finite (no NaN or infinity)")):
        two.check_theta([0.1, math.nan])


def test_bad_theta():
    with pytest.raises(ValueError, match=re.escape("theta must have 2 value(s) in radians")):
        TwoDofPlanarRobot(1, 1).fkm([0.1])
    with pytest.raises(ValueError, match=re.escape("theta must have 1 value(s) in radians")):
        OneDofPlanarRobot(1).fkm([0.1, 0.2])
    with pytest.raises(ValueError, match=re.escape("theta must be finite")):
        OneDofPlanarRobot(1).translation_jacobian(math.nan)


@pytest.mark.parametrize("theta", NOT_NUMBERS + [["1.0"], [True]])
@pytest.mark.parametrize("method", ["fkm", "translation_jacobian", "pose", "joint_positions", "check_theta"])
def test_joint_values_that_are_not_numbers_are_a_type_error(method, theta):
    with pytest.raises(TypeError, match="^theta must be (a real number|real number)"):
        getattr(OneDofPlanarRobot(1), method)(theta)


# ---------------------------------------------------------------------- drawing
@pytest.mark.parametrize("dof", [3, 4])
def test_plot_draws_every_joint_of_longer_chains(dof, close_figures):
    robot = PlanarRobot([1.5 / dof] * dof)
    theta = np.linspace(0.2, 0.8, dof)
    ax = drawing.plot_robot(robot, theta)
    links = ax.lines[0]
    np.testing.assert_allclose(np.c_[links.get_xdata(), links.get_ydata()], robot.joint_positions(theta)[:, :2])
    assert len(ax.lines[1].get_xdata()) == dof - 1  # the joints between base and end effector


@pytest.mark.parametrize("robot", [OneDofPlanarRobot(2.0), TwoDofPlanarRobot(1.0, 0.5), PlanarRobot([1.0, 0.7, 0.5])],
                         ids=lambda r: type(r).__name__)
def test_every_robot_takes_theta_by_the_same_name(robot):
    """The 1-DoF robot's own Jacobian keeps the name ``theta``: ``translation_jacobian(theta=…)`` works for all."""
    theta = [0.3] * robot.dof
    numbers = lambda value: value.vec8() if hasattr(value, "vec8") else np.asarray(value)   # noqa: E731
    for name in ("fkm", "pose", "translation_jacobian", "joint_positions"):
        method = getattr(robot, name)
        np.testing.assert_array_equal(numbers(method(theta=theta)), numbers(method(theta)), err_msg=name)
