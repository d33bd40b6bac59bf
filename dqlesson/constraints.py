r"""Lesson 8's vector-field inequalities (VFIs) for a DH arm: the rows :math:`W u \preceq w` that keep robot
entities out of (or inside) a zone, built from :mod:`dqlesson.geometry`'s distances and distance Jacobians.

A VFI bounds how fast a signed distance d(q) between a robot entity and a workspace entity may shrink.
With :math:`\dot d = J_d\,\dot q` and :math:`\tilde d` the distance left to the zone's border:

* **restricted zone** (stay out, :math:`\tilde d = d - d_{safe} \ge 0`): :math:`\dot{\tilde d} \ge -\eta_d\tilde d`,
  so the row is :math:`-J_d\,u \le \eta_d\,\tilde d`;
* **safe zone** (stay in, :math:`\tilde d = d_{safe} - d \ge 0`): the row is :math:`J_d\,u \le \eta_d\,\tilde d`.

Here: :func:`joint_plane_constraint`, every link's end kept on the robot's side of each plane (restricted
zone, :math:`d_{safe} = 0`); :func:`entry_sphere_constraint`, a line along the effector kept within
:math:`d_{safe}` of a point (safe zone, in squared distances, :math:`D_{safe} = d_{safe}^2`). Each returns
``(W, w)`` for :func:`dqlesson.robotics.qp_control_run` or ``set_inequality_constraint``. The distances
themselves, for plots: :func:`joint_plane_distances` (at a run's every sample in one call),
:func:`point_to_plane_distances`, :func:`line_to_point_distance`.

>>> from dqlesson.robotics import planar_robot_dh, j_, E_
>>> robot = planar_robot_dh([1.0, 1.0])
>>> top = -j_ - 2 * E_                         # the plane y = 2, its normal -ĵ toward the robot
>>> joint_plane_distances(robot, [np.pi / 2, 0.0], [top]).round(4)      # the arm straight up: y = 1, 2
array([[1.],
       [0.]])
>>> W, w = joint_plane_constraint(robot, [np.pi / 2, 0.0], [top])
>>> w.round(4)                                  # the tip is on the wall: it may not move toward it at all
array([1., 0.])
"""
from __future__ import annotations

import numpy as np

from . import argcheck
from .dq import Ad, E_, cross, i_, translation, vec8
from .geometry import DQ_Geometry, DQ_Kinematics, check_direction, check_plane, check_point
from .robotics import (CONJ8, DQ_SerialManipulatorDH, batch_product, robot_kinematics, batch_translations,
                       link_end_translations)

__all__ = ["point_to_plane_distances", "joint_plane_distances", "joint_plane_constraint",
           "effector_line", "line_to_point_distance", "entry_sphere_constraint"]


def _robot_and_q(robot, q, batch=False):
    """n and q checked: an array (n,) of floats, or with ``batch`` and a q of shape (N, n), that array."""
    if not isinstance(robot, DQ_SerialManipulatorDH):
        raise TypeError(f"robot must be a DQ_SerialManipulatorDH, got {robot!r}")
    n = robot.get_dim_configuration_space()
    if batch and np.ndim(q) == 2:
        return n, argcheck.check_batch(q, n, "q", " (rad or m)")
    return n, np.array(argcheck.check_vector(q, n, "q", " (rad or m)"), dtype=float)


def _planes(planes):
    """The planes checked, as their unit normals (k, 3) and offsets (k,)."""
    planes = list(planes)
    if not planes:
        raise ValueError("planes must hold at least one plane n + E_ d (unit normal n, offset d)")
    q = np.array([vec8(check_plane(plane, f"planes[{i}]")) for i, plane in enumerate(planes)], dtype=float)
    return q[:, 1:4], q[:, 4]


def point_to_plane_distances(points, planes):
    r"""The signed distance [m] of each point to each plane, :math:`\langle p, n_\pi\rangle - d_\pi`
    (``DQ_Geometry.point_to_plane_distance`` for many points at once).

    Parameters
    ----------
    points : array (..., 3)
        Points (x, y, z) [m].
    planes : sequence of k DQs
        Planes :math:`n_\pi + \varepsilon d_\pi` (unit normal, real offset).

    Returns
    -------
    array (..., k)
        Positive on the side each plane's normal points to.

    >>> from dqlesson.dq import j_
    >>> point_to_plane_distances([[0.0, 1.0, 0.0], [0.0, 3.0, 0.0]], [-j_ - 2 * E_])    # the plane y = 2, normal -ĵ
    array([[ 1.],
           [-1.]])
    """
    normals, offsets = _planes(planes)
    points = np.asarray(points, dtype=float)
    if points.ndim < 1 or points.shape[-1] != 3:
        raise ValueError(f"points must have shape (..., 3): (x, y, z) in m, got shape {points.shape}")
    return points @ normals.T - offsets


def joint_plane_distances(robot, q, planes):
    r"""The signed distance [m] of each link's end to each plane, :math:`\langle t_i, n_\pi\rangle - d_\pi`, at
    one q or at each of N (a run's samples, in one pass).

    Positive on the side the plane's normal points to (the robot's side, when the normal is chosen right).

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
    q : sequence of n floats, or array (N, n)
    planes : sequence of k DQs
        Planes :math:`n_\pi + \varepsilon d_\pi` (unit normal, real offset).

    Returns
    -------
    array (n, k), or (N, n, k) for q (N, n)
        Row i: the end of link i (0-based; row n − 1 is the effector).
    """
    _, q = _robot_and_q(robot, q, batch=True)
    distances = point_to_plane_distances(link_end_translations(robot, q)[0][..., 1:], planes)
    return distances if q.ndim == 2 else distances[0]


def joint_plane_constraint(robot, q, planes, eta_d=1.0):
    r"""One point-to-plane VFI per link end and plane (restricted zone, :math:`d_{safe} = 0`): lesson 8's walls.

    Row :math:`k i + j` (link i, plane j) is :math:`-J_{d,ij}\,u \le \eta_d\,d_{ij}` with
    :math:`J_{d,ij} = \mathrm{vec}_4(n_{\pi_j})^T J_{t_i}` (``DQ_Kinematics.point_to_plane_distance_jacobian``)
    and :math:`d_{ij}` from :func:`joint_plane_distances`: the distance may shrink at most at the rate
    :math:`\eta_d d_{ij}`, so it never crosses zero in continuous time. Every link end's translation and
    Jacobian come from one pass over the links (:func:`dqlesson.robotics.link_end_translations`).

    Parameters
    ----------
    robot, q, planes
        As for :func:`joint_plane_distances` (one q).
    eta_d : float
        :math:`\eta_d > 0` [1/s].

    Returns
    -------
    W : array (n k, n)
    w : array (n k,)
    """
    eta_d = argcheck.check_positive(eta_d, "eta_d", "the VFI gain in 1/s")
    normals, offsets = _planes(planes)
    n, q = _robot_and_q(robot, q)
    t, Jt = link_end_translations(robot, q)
    W = -np.einsum("jr,irc->ijc", normals, Jt[0, :, 1:]).reshape(-1, n)     # (n, k, n): link i, plane j
    return W, eta_d * (t[0, :, 1:] @ normals.T - offsets).ravel()         # as point_to_plane_distances


def effector_line(robot, q, direction=i_):
    r"""The Plücker line :math:`l + \varepsilon\,(t\times l)` through the effector, :math:`l = r\,l_v\,r^*`.

    ``direction`` is :math:`l_v`, a unit pure quaternion in the effector's frame (default î: along the last
    link, as lesson 8's shaft).
    """
    _robot_and_q(robot, q)
    return _line_at(robot.fkm(q), check_direction(direction, "direction"))


def _line_at(x, direction):
    """The line through the pose ``x``'s translation along ``direction`` (in x's frame)."""
    t, l = translation(x), Ad(x.P(), direction)
    return l + E_ * cross(t, l)


def line_to_point_distance(robot, q, point, direction=i_):
    """The distance [m] from the line through the effector along ``direction`` to ``point``; for a run's joint
    values q (N, n), the N distances at once (an array).

    >>> from dqlesson.robotics import planar_robot_dh, j_
    >>> robot = planar_robot_dh([1.0, 1.0])
    >>> line_to_point_distance(robot, [0.0, 0.0], 3 * j_), line_to_point_distance(robot, [[0.0, 0.0]] * 2, j_)
    (3.0, array([1., 1.]))
    """
    point = check_point(point, "point")
    if np.ndim(q) == 2:
        n, Q = _robot_and_q(robot, q, batch=True)
        x, _ = robot_kinematics(robot, Q)                                    # (N, 8), reference and effector
        rotation = x * np.r_[np.ones(4), np.zeros(4)]
        lv = np.zeros(8)
        lv[1:4] = vec8(check_direction(direction, "direction"))[1:4]
        l = batch_product(batch_product(rotation, lv), rotation * CONJ8)[:, 1:4]              # r l_v r*
        t = batch_translations(x)
        gap = np.asarray(vec8(point), dtype=float)[1:4] - t
        return np.linalg.norm(gap - np.sum(gap * l, axis=1)[:, None] * l, axis=1)
    line = effector_line(robot, q, direction)
    return float(np.sqrt(DQ_Geometry.point_to_line_squared_distance(point, line)))


def entry_sphere_constraint(robot, q, point, d_safe, eta_d=1.0, direction=i_):
    r"""The line-to-point VFI (safe zone, squared distances) that keeps the effector's line within
    :math:`d_{safe}` of ``point``: lesson 8's entry sphere.

    One row, :math:`J_{lp}\,u \le \eta_d\,(D_{safe} - D)`, with :math:`D` the squared distance from the line
    :func:`effector_line` to the point, :math:`D_{safe} = d_{safe}^2` and :math:`J_{lp}` (1, n)
    = ``DQ_Kinematics.line_to_point_distance_jacobian`` of the line Jacobian
    ``DQ_Kinematics.line_jacobian(J, x, direction)``.

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
    q : sequence of n floats
    point : DQ
        The pure quaternion p (the incision point).
    d_safe : float
        The sphere's radius [m], > 0.
    eta_d : float
        > 0 [1/s].
    direction : DQ
        :math:`l_v` in the effector's frame.

    Returns
    -------
    W : array (1, n)
    w : array (1,)
    """
    _robot_and_q(robot, q)
    d_safe = argcheck.check_positive(d_safe, "d_safe", "the safe radius in m")
    eta_d = argcheck.check_positive(eta_d, "eta_d", "the VFI gain in 1/s")
    point = check_point(point, "point")
    direction = check_direction(direction, "direction")
    J, x = robot.pose_jacobian(q), robot.fkm(q)     # this order: fkm reuses the pass over the links J made
    line = _line_at(x, direction)
    J_lp = DQ_Kinematics.line_to_point_distance_jacobian(DQ_Kinematics.line_jacobian(J, x, direction), line, point)
    D = DQ_Geometry.point_to_line_squared_distance(point, line)
    return np.asarray(J_lp, dtype=float).reshape(1, -1), np.array([eta_d * (d_safe ** 2 - D)], dtype=float)
