"""The batched kinematics and distances of lesson 8 (dqlesson.robotics.link_end_translations,
dqlesson.constraints' joint_plane_distances over a run, point_to_plane_distances and joint_plane_constraint)
against the per-sample, per-link computation they replace (``fkm(q, i)`` and ``pose_jacobian(q, i)`` link by
link, DQ_Geometry's distance point by point), on random robots, joint values and planes."""
from __future__ import annotations

import numpy as np
import pytest

from dqlesson import constraints
from dqlesson.robotics import (DQ, E_, DQ_Geometry, DQ_Kinematics, DQ_SerialManipulatorDH, link_end_translations,
                               translation)

RTOL, ATOL = 1e-9, 1e-12        # rounding, never the last bits


def _unit(rng):
    """A random pose r + ½ E t r."""
    axis = rng.normal(size=3)
    angle = rng.uniform(-np.pi, np.pi)
    r = DQ([np.cos(angle / 2), *(np.sin(angle / 2) * axis / np.linalg.norm(axis))])
    return r + 0.5 * E_ * DQ([0.0, *rng.uniform(-1, 1, 3)]) * r


def _plane(rng):
    normal = rng.normal(size=3)
    return DQ([0.0, *(normal / np.linalg.norm(normal))]) + E_ * rng.uniform(-2, 2)


@pytest.fixture(params=[False, True], ids=["bare", "with frames"])
def robot(request):
    """Six joints, revolute and prismatic, random DH parameters; with the effector and the reference frame set."""
    rng = np.random.default_rng(29)
    n = 6
    robot = DQ_SerialManipulatorDH([rng.uniform(-np.pi, np.pi, n), rng.uniform(-1, 1, n), rng.uniform(0.2, 1.5, n),
                                    rng.uniform(-np.pi, np.pi, n), [0, 1, 0, 0, 1, 0]])
    if request.param:
        robot.set_effector(_unit(rng))
        robot.set_reference_frame(_unit(rng))
    return robot


def _per_link(robot, q):
    """The per-link computation: translations (n, 4) and translation Jacobians padded to n columns (n, 4, n)."""
    n = robot.get_dim_configuration_space()
    poses = [robot.fkm(q, i) for i in range(n)]
    t = np.array([translation(x).vec4() for x in poses], dtype=float)
    Jt = np.array([np.hstack([DQ_Kinematics.translation_jacobian(robot.pose_jacobian(q, i), x),
                              np.zeros((4, n - 1 - i))]) for i, x in enumerate(poses)])
    return t, Jt


def test_link_end_translations_are_fkm_link_by_link(robot):
    Q = np.random.default_rng(1).uniform(-np.pi, np.pi, (5, 6))
    t, Jt = link_end_translations(robot, Q)
    assert t.shape == (5, 6, 4) and Jt.shape == (5, 6, 4, 6)
    for b, q in enumerate(Q):
        t_b, Jt_b = _per_link(robot, q)
        np.testing.assert_allclose(t[b], t_b, rtol=RTOL, atol=ATOL)
        np.testing.assert_allclose(Jt[b], Jt_b, rtol=RTOL, atol=ATOL)
    one_t, one_Jt = link_end_translations(robot, Q[0])       # one q (n,) is a batch of one
    np.testing.assert_allclose(one_t, t[:1], rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(one_Jt, Jt[:1], rtol=RTOL, atol=ATOL)


def test_joint_plane_distances_over_a_run_are_the_per_sample_ones(robot):
    rng = np.random.default_rng(2)
    Q, planes = rng.uniform(-np.pi, np.pi, (40, 6)), [_plane(rng) for _ in range(3)]
    batched = constraints.joint_plane_distances(robot, Q, planes)
    per_sample = np.array([[[DQ_Geometry.point_to_plane_distance(translation(robot.fkm(q, i)), plane)
                             for plane in planes] for i in range(6)] for q in Q])
    assert batched.shape == (40, 6, 3)
    np.testing.assert_allclose(batched, per_sample, rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(constraints.joint_plane_distances(robot, Q[3], planes), per_sample[3], rtol=RTOL,
                               atol=ATOL)


def test_point_to_plane_distances_are_dq_geometrys():
    rng = np.random.default_rng(3)
    points, planes = rng.uniform(-3, 3, (4, 5, 3)), [_plane(rng) for _ in range(2)]
    distances = constraints.point_to_plane_distances(points, planes)
    assert distances.shape == (4, 5, 2)
    for index in np.ndindex(4, 5):
        np.testing.assert_allclose(distances[index], [DQ_Geometry.point_to_plane_distance(DQ([0.0, *points[index]]),
                                                                                          plane) for plane in planes],
                                   rtol=RTOL, atol=ATOL)
    with pytest.raises(ValueError, match=r"points must have shape \(..., 3\)"):
        constraints.point_to_plane_distances([[1.0, 2.0]], planes)


def test_joint_plane_rows_are_the_per_link_ones(robot):
    rng = np.random.default_rng(4)
    q, planes = rng.uniform(-np.pi, np.pi, 6), [_plane(rng) for _ in range(2)]
    W, w = constraints.joint_plane_constraint(robot, q, planes, 0.7)
    t, Jt = _per_link(robot, q)
    rows = [(-DQ_Kinematics.point_to_plane_distance_jacobian(Jt[i], DQ(t[i]), plane)[0],
             0.7 * DQ_Geometry.point_to_plane_distance(DQ(t[i]), plane)) for i in range(6) for plane in planes]
    np.testing.assert_allclose(W, [row for row, _ in rows], rtol=RTOL, atol=ATOL)
    np.testing.assert_allclose(w, [bound for _, bound in rows], rtol=RTOL, atol=ATOL)
