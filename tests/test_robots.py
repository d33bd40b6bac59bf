"""Planar robots: FKM through the DQ product, IK branches, Jacobians, bad input."""
import math

import numpy as np
import pytest
import sympy

from dqlesson import E_, i_, j_, k_, translation, vec3
from dqlesson.robots import OneDofPlanarRobot, PlanarRobot, TwoDofPlanarRobot, derive_kinematics
from dqlesson.symbolic import finite_difference_jacobian, joint_symbols, length_symbols

ANGLES = np.random.default_rng(7).uniform(-8, 8, size=(25, 4))


def test_one_dof_fkm_is_the_lessons_pose_product():
    robot = OneDofPlanarRobot(1.3)
    for theta1 in ANGLES[:, 0]:
        x = (math.cos(theta1 / 2) + k_ * math.sin(theta1 / 2)) * (1 + 0.5 * E_ * i_ * 1.3)
        assert robot.fkm(theta1) == translation(x)
        np.testing.assert_allclose(vec3(robot.fkm(theta1)), [1.3 * math.cos(theta1), 1.3 * math.sin(theta1), 0], atol=1e-14)


def test_one_dof_symbolic_fkm_and_jacobian():
    theta1, l1 = sympy.Symbol("theta1", real=True), sympy.Symbol("l1", positive=True)
    robot = OneDofPlanarRobot(l1)
    assert robot.fkm(theta1) == l1 * sympy.cos(theta1) * i_ + l1 * sympy.sin(theta1) * j_
    J = robot.translation_jacobian(theta1)
    assert J == sympy.Matrix([-l1 * sympy.sin(theta1), l1 * sympy.cos(theta1), 0])
    # hand-derived (the lesson's) = differentiated (the general chain's)
    assert sympy.simplify(J - PlanarRobot([l1]).translation_jacobian(theta1)) == sympy.zeros(3, 1)


def test_symbolic_equals_numeric_after_substitution():
    for robot_n, robot_s, q in [
        (TwoDofPlanarRobot(1.0, 0.5), TwoDofPlanarRobot(*length_symbols(2)), joint_symbols(2)),
        (PlanarRobot([0.4, 0.3, 0.2]), PlanarRobot(length_symbols(3)), joint_symbols(3)),
    ]:
        for theta in ANGLES[:5, :robot_n.dof]:
            values = {**dict(zip(q, theta)), **dict(zip(robot_s.lengths, robot_n.lengths))}
            assert robot_s.fkm(q).subs(values) == robot_n.fkm(theta)
            J = np.array(robot_s.translation_jacobian(q).subs(values), dtype=float)
            np.testing.assert_allclose(J, robot_n.translation_jacobian(theta), atol=1e-12)


@pytest.mark.parametrize("robot", [OneDofPlanarRobot(1.0), TwoDofPlanarRobot(1.0, 0.5), PlanarRobot([0.5, 0.4, 0.3, 0.2])])
def test_jacobian_equals_finite_differences(robot):
    for theta in ANGLES[:10]:
        theta = theta[:robot.dof]
        fd = finite_difference_jacobian(lambda q: vec3(robot.fkm(list(q))), theta)
        np.testing.assert_allclose(robot.translation_jacobian(theta), fd, atol=1e-8)
        np.testing.assert_allclose(robot.kinematics.jacobian(theta), fd, atol=1e-8)


def test_two_dof_closed_form():
    robot = TwoDofPlanarRobot(1.0, 0.5)
    for a, b, *_ in ANGLES:
        expected = [math.cos(a) + 0.5 * math.cos(a + b), math.sin(a) + 0.5 * math.sin(a + b), 0]
        np.testing.assert_allclose(vec3(robot.fkm([a, b])), expected, atol=1e-14)
        np.testing.assert_allclose(robot.joint_positions([a, b])[1], [math.cos(a), math.sin(a), 0], atol=1e-14)


def test_compiled_pinv_matches_numpy_pinv():
    for robot in (OneDofPlanarRobot(0.7), TwoDofPlanarRobot(1.0, 0.5), PlanarRobot([0.5, 0.4, 0.3])):
        J_pinv = derive_kinematics(robot.dof)[4]
        theta_s, lengths_s = derive_kinematics(robot.dof)[:2]
        for theta in ANGLES[:5, :robot.dof]:
            values = {**dict(zip(theta_s, theta)), **dict(zip(lengths_s, robot.lengths))}
            ours = np.array(J_pinv.subs(values), dtype=float)
            np.testing.assert_allclose(ours, np.linalg.pinv(robot.translation_jacobian(theta)), atol=1e-10)


def test_ikm_branches_and_round_trip():
    robot = OneDofPlanarRobot(2.0)
    for tx in np.linspace(-2, 2, 41):
        theta1 = robot.ikm_tx(tx)
        assert 0 <= theta1 <= math.pi
        assert abs(vec3(robot.fkm(theta1))[0] - tx) < 1e-12
        assert abs(vec3(robot.fkm(-theta1))[0] - tx) < 1e-12  # the other solution
        theta1 = robot.ikm_ty(tx)
        assert -math.pi / 2 <= theta1 <= math.pi / 2
        assert abs(vec3(robot.fkm(theta1))[1] - tx) < 1e-12
        assert abs(vec3(robot.fkm(math.pi - theta1))[1] - tx) < 1e-12
    # the companion coordinate of ikm_ty is t_x = l1 cos(asin(ty / l1)) (the lesson's slip corrected)
    ty = -0.16 * 2
    np.testing.assert_allclose(vec3(robot.fkm(robot.ikm_ty(ty)))[0], 2 * math.cos(math.asin(ty / 2)))


@pytest.mark.parametrize("method,value", [("ikm_tx", 1.01), ("ikm_tx", -3), ("ikm_ty", 1.5), ("ikm_ty", float("nan"))])
def test_ikm_out_of_reach_names_value_and_range(method, value):
    with pytest.raises(ValueError, match=r"(out of reach.*\[-1, 1\])|finite"):
        getattr(OneDofPlanarRobot(1), method)(value)


@pytest.mark.parametrize("length", [0, -1, float("nan"), float("inf")])
def test_bad_lengths(length):
    with pytest.raises(ValueError, match="l1 must be a positive, finite length"):
        OneDofPlanarRobot(length)
    with pytest.raises(ValueError, match="l2 must be a positive, finite length"):
        TwoDofPlanarRobot(1, length)


def test_bad_theta():
    with pytest.raises(ValueError, match="theta must have 2 joint value"):
        TwoDofPlanarRobot(1, 1).fkm([0.1])
    with pytest.raises(ValueError, match="theta must have 1 joint value"):
        OneDofPlanarRobot(1).fkm([0.1, 0.2])
    with pytest.raises(ValueError, match="finite"):
        OneDofPlanarRobot(1).translation_jacobian(float("nan"))
    with pytest.raises(TypeError, match="positive real number"):
        OneDofPlanarRobot("1")


def test_manipulability_is_l1_l2_sin_theta2_and_zero_when_stretched():
    from dqlesson.robots import manipulability

    for l1, l2 in [(1, 1), (1, 0.5), (0.7, 1.3)]:
        robot = TwoDofPlanarRobot(l1, l2)
        for a, b in ANGLES[:8, :2]:
            J = robot.translation_jacobian([a, b])
            assert manipulability(J) == pytest.approx(l1 * l2 * abs(math.sin(b)), abs=1e-12)
            assert manipulability(J[:2]) == manipulability(J)
        assert manipulability(robot.translation_jacobian([0.4, 0.0])) == pytest.approx(0, abs=1e-7)
    assert manipulability(OneDofPlanarRobot(1).translation_jacobian(0.3)) == pytest.approx(0, abs=1e-7)
    robot = TwoDofPlanarRobot(1, 0.5)
    stack = np.array([robot.translation_jacobian(q) for q in ANGLES[:5, :2]])
    np.testing.assert_allclose(manipulability(stack), 0.5 * np.abs(np.sin(ANGLES[:5, 1])), atol=1e-12)
    with pytest.raises(ValueError, match=r"shape \(3, n\) or \(2, n\), or a stack \(k, 3, n\), got shape \(4,\)"):
        manipulability(np.ones(4))


def test_seven_link_chain_symbolic_equals_numeric_and_finite_differences():
    lengths = [0.5, 0.45, 0.4, 0.35, 0.3, 0.25, 0.2]
    q, l = joint_symbols(7), length_symbols(7)
    symbolic_robot, robot = PlanarRobot(l), PlanarRobot(lengths)
    t, J = vec3(symbolic_robot.fkm(q)), symbolic_robot.translation_jacobian(q)
    theta = np.random.default_rng(77).uniform(-math.pi, math.pi, 7)
    values = {**dict(zip(q, theta)), **dict(zip(l, lengths))}
    # against the joint positions summed by hand: the end effector is sum_i l_i (cos, sin)(theta_1 + ... + theta_i)
    phi = np.cumsum(theta)
    by_hand = [np.dot(lengths, np.cos(phi)), np.dot(lengths, np.sin(phi)), 0.0]
    np.testing.assert_allclose(np.array(t.subs(values), dtype=float).ravel(), by_hand, atol=1e-12)
    np.testing.assert_allclose(vec3(robot.fkm(theta)), by_hand, atol=1e-12)
    np.testing.assert_allclose(np.array(J.subs(values), dtype=float), robot.translation_jacobian(theta), atol=1e-12)
    fd = finite_difference_jacobian(lambda x: vec3(robot.fkm(list(x))), theta)
    np.testing.assert_allclose(robot.translation_jacobian(theta), fd, atol=1e-8)


def test_batch_kinematics_equal_the_one_at_a_time_path():
    robot = PlanarRobot([0.5, 0.4, 0.3])
    theta = np.random.default_rng(3).uniform(-4, 4, (2, 5, 3))
    t, J = robot.batch_kinematics.fkm_jacobian(theta)
    assert t.shape == (2, 5, 3) and J.shape == (2, 5, 3, 3)
    for index in np.ndindex(2, 5):
        np.testing.assert_array_equal(t[index], robot.kinematics.fkm(theta[index]))
        np.testing.assert_array_equal(J[index], robot.kinematics.jacobian(theta[index]))
    with pytest.raises(ValueError, match=r"theta must have shape \(\.\.\., 3\)"):
        robot.batch_kinematics.fkm(np.zeros((4, 2)))


@pytest.mark.parametrize("dof", [3, 5, 7])
def test_plot_draws_every_joint_of_longer_chains(dof):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    robot = PlanarRobot([1.5 / dof] * dof)
    theta = np.linspace(0.2, 0.8, dof)
    ax = robot.plot(theta)
    links = ax.lines[0]
    np.testing.assert_allclose(np.c_[links.get_xdata(), links.get_ydata()], robot.joint_positions(theta)[:, :2])
    assert len(ax.lines[1].get_xdata()) == dof - 1  # the joints between base and end effector
    plt.close(ax.figure)


def test_two_dof_compiled_step_at_the_exact_singularity():
    step = TwoDofPlanarRobot(1.0, 1.0).kinematics.stepper((0.0, 1.0, 0.0), (0.0, 0.0, 0.0), 200.0)
    out = step([0.0, 0.0])  # stretched along x: the closed form would divide by zero
    J = np.array([[0.0, 0.0], [2.0, 1.0], [0.0, 0.0]])
    np.testing.assert_allclose(out[6:8], np.linalg.pinv(J) @ (-200 * np.array([2.0, -1.0, 0.0])), atol=1e-12)
