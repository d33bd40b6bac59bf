"""Kinematics of planar chains: the pose product, the derivation, the compiled chain, the pseudo-inverse."""
import dataclasses
import math
import re

import numpy as np
import pytest
import sympy

from dqlesson import DQ, E_, i_, k_, translation, vec3
from dqlesson.kinematics import (RCOND, Chain, Derivation, derive, derive_from_scratch, link_poses, manipulability,
                                 pseudo_inverse, resolve_velocity, rotation_z, translation_x, wrap_angle)
from dqlesson.symbolic import finite_difference_jacobian

RNG = np.random.default_rng(7)
ANGLES = RNG.uniform(-8, 8, size=(10, 4))
#: Rounding of a few float operations on numbers of order one.
EXACT = 1e-12
#: Central differences (h = 1e-6) against an analytic derivative.
FD_TOLERANCE = 1e-8
#: Chains of 1, 2 and 3 links (3: the Gram matrix of the pseudo-inverse is the 2×2 one).
CHAINS = [(0.7,), (1.0, 0.5), (0.5, 0.4, 0.3)]


def damped_by_formula(J, damping):
    """J^T (J J^T + λ² I)^-1, the textbook damped pseudo-inverse (λ > 0)."""
    return J.T @ np.linalg.inv(J @ J.T + damping ** 2 * np.eye(len(J)))


# ---------------------------------------------------------------------- the pose product
def test_rotation_z_is_the_lessons_quaternion():
    for theta in ANGLES[:, 0]:
        assert rotation_z(theta) == math.cos(theta / 2) + k_ * math.sin(theta / 2)
    assert rotation_z(math.pi) == k_
    theta = sympy.Symbol("theta", real=True)
    assert rotation_z(theta) == sympy.cos(theta / 2) + k_ * sympy.sin(theta / 2)


def test_translation_x_is_the_lessons_translation():
    assert translation_x(2.0) == 1 + E_ * i_
    length = sympy.Symbol("l", positive=True)
    assert translation_x(length) == 1 + E_ * i_ * (length * sympy.Rational(1, 2))


@pytest.mark.parametrize("function,name", [(rotation_z, "theta"), (translation_x, "length")])
def test_pose_factors_refuse_non_finite_and_non_numbers(function, name):
    for value in (math.inf, -math.inf, math.nan):
        with pytest.raises(ValueError, match=rf"^{name} \(.*\) must be a finite number"):
            function(value)
    for value in ("1.0", True, None):
        with pytest.raises(TypeError, match=rf"^{name} \(.*\) must be a real number"):
            function(value)


def test_link_poses_give_base_joints_and_end_effector():
    lengths = (0.5, 0.4, 0.3)
    for theta in ANGLES[:, :3]:
        poses = link_poses(theta, lengths)
        assert len(poses) == 4 and poses[0] == DQ(1)
        phi = np.cumsum(theta)
        points = np.cumsum([[0, 0, 0]] + [[l * math.cos(p), l * math.sin(p), 0] for l, p in zip(lengths, phi)], axis=0)
        np.testing.assert_allclose([vec3(translation(x)) for x in poses], points, atol=EXACT)


# ---------------------------------------------------------------------- the derivation
@pytest.mark.parametrize("dof", [1, 2, 3])
def test_derive_gives_the_translation_as_sums_of_angles_and_its_jacobian(dof):
    d = derive(dof)
    assert isinstance(d, Derivation) and len(d.theta) == len(d.lengths) == dof
    phi = [sum(d.theta[:i + 1]) for i in range(dof)]
    expected = sympy.Matrix([sum(l * sympy.cos(p) for l, p in zip(d.lengths, phi)),
                             sum(l * sympy.sin(p) for l, p in zip(d.lengths, phi)), 0])
    assert d.t == expected
    assert d.J == expected.jacobian(sympy.Matrix(d.theta))
    assert d.J_pinv.shape == (dof, 3) and d.J_pinv[:, 2] == sympy.zeros(dof, 1)


@pytest.mark.parametrize("dof", [1, 2, 3, 4])
def test_the_stored_derivations_are_a_fresh_derivation(dof):
    """derive reads n <= 3 from dqlesson._derivations: each of its expressions is the one sympy derives now, the
    same tree (so the compiled functions are the same); n = 4 is derived. After a change of the derivation,
    ``python tools/write_derivations.py`` writes them anew."""
    from dqlesson import _derivations

    stored, fresh = derive(dof), derive_from_scratch(dof)
    assert (dof in _derivations.SREPR) == (dof <= 3)
    for field in ("theta", "lengths", "damping", "t", "J", "J_pinv", "gram_det"):
        assert getattr(stored, field) == getattr(fresh, field), (
            f"{field} of the {dof}-link chain differs from a fresh derivation: run python tools/write_derivations.py")


def test_derive_is_cached_and_frozen():
    assert derive(2) is derive(2)
    with pytest.raises(dataclasses.FrozenInstanceError):
        derive(2).J = None


@pytest.mark.parametrize("dof,error", [(0, ValueError), (65, ValueError), (2.0, ValueError), (True, TypeError)])
def test_derive_refuses_a_bad_number_of_joints(dof, error):
    with pytest.raises(error, match=re.escape(f"dof must be a whole number in [1, 64], got {dof!r}")):
        derive(dof)


def substitute(d, matrix, theta, lengths, damping):
    values = {**dict(zip(d.theta, theta)), **dict(zip(d.lengths, lengths)), d.damping: damping}
    return np.array(matrix.subs(values), dtype=float)


@pytest.mark.parametrize("lengths", CHAINS)
def test_symbolic_pseudo_inverse_is_numpys_pinv_and_the_damped_formula(lengths):
    d, chain = derive(len(lengths)), Chain(len(lengths), lengths)
    for theta in ANGLES[:3, :len(lengths)]:
        J = chain.jacobian(theta)
        np.testing.assert_allclose(substitute(d, d.J_pinv, theta, lengths, 0), np.linalg.pinv(J), atol=EXACT)
        np.testing.assert_allclose(substitute(d, d.J_pinv, theta, lengths, 0.3), damped_by_formula(J, 0.3), atol=EXACT)
        np.testing.assert_allclose(substitute(d, d.J, theta, lengths, 0), J, atol=EXACT)


# ---------------------------------------------------------------------- the compiled chain
@pytest.mark.parametrize("lengths", CHAINS + [(0.5, 0.45, 0.4, 0.35)])
def test_chain_fkm_is_the_pose_product_and_its_jacobian_the_finite_differences(lengths):
    chain = Chain(len(lengths), lengths)
    for theta in ANGLES[:5, :len(lengths)]:
        np.testing.assert_allclose(chain.fkm(theta), vec3(translation(link_poses(theta, lengths)[-1])), atol=EXACT)
        fd = finite_difference_jacobian(chain.fkm, theta)
        np.testing.assert_allclose(chain.jacobian(theta), fd, atol=FD_TOLERANCE)


def test_chain_batch_equals_one_at_a_time_bitwise():
    chain = Chain(3, (0.5, 0.4, 0.3))
    theta = RNG.uniform(-4, 4, (2, 5, 3))
    t, J = chain.fkm_jacobian(theta)
    assert t.shape == (2, 5, 3) and J.shape == (2, 5, 3, 3)
    for index in np.ndindex(2, 5):
        np.testing.assert_array_equal(t[index], chain.fkm(theta[index]))
        np.testing.assert_array_equal(J[index], chain.jacobian(theta[index]))


def test_chain_batch_refuses_the_wrong_number_of_joints():
    with pytest.raises(ValueError, match=re.escape("theta must have shape (..., 3) in radians, got (4, 2)")):
        Chain(3, (0.5, 0.4, 0.3)).fkm_jacobian(np.zeros((4, 2)))


# ---------------------------------------------------------------------- the pseudo-inverse
#: Shapes (m, n) of random matrices: tall, square, wide, and the planar robots' (3, n).
SHAPES = [(3, 1), (3, 2), (3, 3), (2, 5), (3, 7), (6, 4)]


def rank_deficient(m, n, rank):
    return RNG.normal(size=(m, rank)) @ RNG.normal(size=(rank, n))


@pytest.mark.parametrize("m,n", SHAPES)
def test_undamped_pseudo_inverse_is_numpys_pinv(m, n):
    for J in [*RNG.normal(size=(5, m, n)), rank_deficient(m, n, 1), np.zeros((m, n))]:
        expected = np.linalg.pinv(J)
        np.testing.assert_allclose(pseudo_inverse(J, 0), expected, rtol=0, atol=EXACT * max(np.abs(expected).max(), 1))
        np.testing.assert_array_equal(pseudo_inverse(J), pseudo_inverse(J, 0.0))


def test_undamped_pseudo_inverse_at_the_stretched_two_link_arm():
    J = np.array([[0.0, 0.0], [2.0, 1.0], [0.0, 0.0]])  # l1 = l2 = 1 at θ = (0, 0): rank 1
    np.testing.assert_allclose(pseudo_inverse(J), [[0, 0.4, 0], [0, 0.2, 0]], rtol=0, atol=EXACT)


@pytest.mark.parametrize("m,n", SHAPES)
def test_damped_pseudo_inverse_is_the_formula_where_that_is_well_conditioned(m, n):
    for J, damping in zip(RNG.normal(size=(5, m, n)), (0.05, 0.1, 0.3, 1.0, 3.0)):
        np.testing.assert_allclose(pseudo_inverse(J, damping), damped_by_formula(J, damping), rtol=0, atol=EXACT)


@pytest.mark.parametrize("m,n", SHAPES)
def test_a_stack_gives_what_one_at_a_time_gives_bitwise(m, n):
    J = RNG.normal(size=(2, 4, m, n))
    damping = RNG.uniform(0, 1, (2, 4))
    damping[0, 0] = 0.0
    one_damping, per_matrix = pseudo_inverse(J, 0.2), pseudo_inverse(J, damping)
    assert per_matrix.shape == (2, 4, n, m)
    for index in np.ndindex(2, 4):
        np.testing.assert_array_equal(one_damping[index], pseudo_inverse(J[index], 0.2))
        np.testing.assert_array_equal(per_matrix[index], pseudo_inverse(J[index], damping[index]))


def test_damping_bounds_every_gain_by_one_over_two_lambda():
    for damping in (1e-3, 0.1, 1.0):
        for J in [*RNG.normal(scale=damping * 3, size=(20, 3, 2)), np.diag([damping, 0.1 * damping, 5 * damping])]:
            assert np.linalg.norm(pseudo_inverse(J, damping), 2) <= (1 + EXACT) / (2 * damping)
    # the bound is reached where a singular value equals λ
    damping = 0.3
    J = np.diag([damping, 0.1 * damping, 5 * damping])
    assert np.linalg.norm(pseudo_inverse(J, damping), 2) == pytest.approx(1 / (2 * damping), rel=EXACT)


def test_singular_values_below_the_cut_off_count_as_zero():
    J = np.diag([1.0, RCOND / 10, 0.0])
    np.testing.assert_array_equal(pseudo_inverse(J), np.diag([1.0, 0.0, 0.0]))


def test_resolve_velocity_splits_the_request_into_realised_and_discarded():
    J = Chain(2, (1.0, 0.5)).jacobian((0.3, -1.2))
    v = np.array([0.3, -0.2, 0.1])
    theta_dot, realised, discarded = resolve_velocity(J, v)
    np.testing.assert_allclose(theta_dot, np.linalg.pinv(J) @ v, atol=EXACT)
    np.testing.assert_allclose(realised, J @ theta_dot, atol=EXACT)
    np.testing.assert_allclose(realised + discarded, v, atol=EXACT)
    np.testing.assert_allclose(discarded, [0, 0, 0.1], atol=EXACT)  # the plane is reached, z is not
    damped = resolve_velocity(J, v, damping=0.1)[0]
    np.testing.assert_allclose(damped, damped_by_formula(J, 0.1) @ v, atol=EXACT)


# ---------------------------------------------------------------------- manipulability, angles
def test_manipulability_is_l1_l2_sin_theta2_and_zero_when_stretched():
    for l1, l2 in [(1, 1), (1, 0.5), (0.7, 1.3)]:
        chain = Chain(2, (l1, l2))
        for a, b in ANGLES[:8, :2]:
            J = chain.jacobian([a, b])
            assert manipulability(J) == pytest.approx(l1 * l2 * abs(math.sin(b)), abs=EXACT)
            assert manipulability(J[:2]) == manipulability(J)
        assert manipulability(chain.jacobian([0.4, 0.0])) == pytest.approx(0, abs=EXACT)
    chain = Chain(2, (1, 0.5))
    stack = np.array([chain.jacobian(q) for q in ANGLES[:5, :2]])
    np.testing.assert_allclose(manipulability(stack), 0.5 * np.abs(np.sin(ANGLES[:5, 1])), atol=EXACT)


def test_manipulability_of_one_joint_is_exactly_zero():
    chain = Chain(1, (1.0,))
    for theta in ANGLES[:, :1]:
        assert manipulability(chain.jacobian(theta)) == 0.0
    np.testing.assert_array_equal(manipulability(np.ones((4, 3, 1))), np.zeros(4))


@pytest.mark.parametrize("shape", [(4,), (3,), (4, 2), (2, 4, 2)])
def test_manipulability_refuses_what_is_not_a_translation_jacobian(shape):
    expected = f"shape (3, n) or (2, n), or a stack (..., 3, n), got shape {shape}"
    with pytest.raises(ValueError, match=re.escape(expected)):
        manipulability(np.ones(shape))


def test_wrap_angle_is_in_minus_pi_to_pi():
    assert wrap_angle(3 * math.pi / 2) == -math.pi / 2
    assert wrap_angle(-math.pi) == math.pi and wrap_angle(math.pi) == math.pi
    assert isinstance(wrap_angle(0.5), float)
    angles = ANGLES.ravel() * 10
    wrapped = wrap_angle(angles)
    assert isinstance(wrapped, np.ndarray) and wrapped.shape == angles.shape
    assert np.all((-math.pi < wrapped) & (wrapped <= math.pi))
    turns = (angles - wrapped) / (2 * math.pi)
    np.testing.assert_allclose(turns, np.round(turns), atol=EXACT)


def test_a_derivation_for_many_links_warns_with_its_time_and_shows_progress(monkeypatch, capsys):
    from dqlesson import kinematics

    assert kinematics.expected_derivation_seconds(9) == pytest.approx(1.9 * kinematics.expected_derivation_seconds(8))
    monkeypatch.setattr(kinematics, "SLOW_DERIVATION_DOF", 2)
    with pytest.warns(kinematics.SlowDerivationWarning, match=r"2-link chain symbolically takes roughly \d+ s"):
        d = derive_from_scratch(2)  # the cache left out: a derivation from scratch
    assert d.J.shape == (3, 2)
    progress = capsys.readouterr().err
    assert "pose product, link 1 of 2" in progress and "link 2 of 2" in progress and "done" in progress
    monkeypatch.setattr(kinematics, "SLOW_DERIVATION_DOF", 6)
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        derive_from_scratch(1)  # few links: quiet
    assert capsys.readouterr().err == ""
