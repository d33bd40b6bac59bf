r"""Planar robots: a chain of revolute joints about z, each followed by a link along x.

The pose of the end effector is the lesson's product of unit dual quaternions
(:func:`dqlesson.kinematics.link_poses`); a robot class adds its link lengths, checks its
inputs and names its operations as the lesson does: ``fkm`` (the translation),
``translation_jacobian``, ``ikm_tx``/``ikm_ty`` where an inverse exists. A robot is drawn by
:func:`dqlesson.drawing.plot_robot`: the models import no drawing (and the ``plot`` the homework asks
for is the student's own, not inherited).
``OneDofPlanarRobot`` and ``TwoDofPlanarRobot`` are the n = 1, 2 cases of ``PlanarRobot``.

``fkm`` and ``translation_jacobian`` are the *lesson's* names: ``fkm`` is the end-effector
**translation** (a pure quaternion) and ``translation_jacobian`` its 3×n Jacobian. DQ Robotics
uses the same word differently — its ``fkm`` is the **pose** (a unit dual quaternion) and its
``pose_jacobian`` 8×n (``translation_jacobian`` there is 4×n, from the pose Jacobian); here
:meth:`PlanarRobot.pose` is the pose. The DH robots in ``dqlesson.robotics`` follow DQ Robotics.

>>> robot = PlanarRobot([1.0, 0.5])
>>> robot.fkm([0.0, 0.0])
1.5i
>>> robot.translation_jacobian([0.0, 0.0]) + 0.0        # + 0.0 shows -0.0 as 0
array([[0. , 0. ],
       [1.5, 0.5],
       [0. , 0. ]])
"""
from __future__ import annotations

import functools
import math
import numbers

import numpy as np

from . import argcheck, symbolic
from .symbolic import is_sympy, sympy
from .dq import i_, j_, translation, vec3
from .kinematics import Chain, link_poses, manipulability, rotation_z, translation_of, translation_x

__all__ = ["rotation_z", "translation_x", "manipulability", "PlanarRobot", "OneDofPlanarRobot",
           "TwoDofPlanarRobot"]


def _check_length(value, name):
    if symbolic.is_symbolic(value):
        if value.is_positive is False:
            raise ValueError(f"{name} must be a positive length, got {value}")
        return value
    length = argcheck.check_positive(value, name, "a link length in metres")
    return int(value) if isinstance(value, numbers.Integral) else length


class PlanarRobot:
    r"""A planar serial chain with ``len(lengths)`` revolute joints about z.

    Parameters
    ----------
    lengths : sequence of positive float or sympy symbol
        The link lengths :math:`l_1, \dots, l_n` in metres.

    Joint values ``theta`` are a sequence of n angles in radians (a bare number for n = 1),
    Python floats or sympy expressions.
    """

    def __init__(self, lengths):
        lengths = [lengths] if isinstance(lengths, numbers.Real) or is_sympy(lengths) else list(lengths)
        if not lengths:
            raise ValueError("a planar robot needs at least one link length")
        self._lengths = tuple(_check_length(l, f"l{i + 1}") for i, l in enumerate(lengths))

    @property
    def lengths(self):
        """The link lengths, a tuple."""
        return self._lengths

    @property
    def dof(self) -> int:
        """The number of joints."""
        return len(self._lengths)

    @property
    def reach(self):
        """The largest distance of the end effector from the base, the sum of the lengths."""
        return sum(self._lengths)

    @property
    def is_symbolic(self) -> bool:
        """True if a length is a sympy expression."""
        return any(symbolic.is_symbolic(l) for l in self._lengths)

    @property
    def numeric_lengths(self):
        """The link lengths as floats [m] (TypeError for a robot with symbolic lengths)."""
        if self.is_symbolic:
            raise TypeError(f"{self!r} has symbolic lengths; give numbers to compute numerically")
        return tuple(float(l) for l in self._lengths)

    def __repr__(self):
        return f"{type(self).__name__}({', '.join(map(repr, self._lengths))})"

    def nearest_reachable_point(self, point):
        r"""The point of the workspace nearest to ``point`` (3 numbers, m): float array (3,).

        With unlimited revolute joints the end effector reaches the annulus
        :math:`r_{min} \le \|t\| \le r_{max}` of the plane z = 0, where :math:`r_{max} = \sum l_i`
        and :math:`r_{min} = \max(0, 2\max_i l_i - \sum l_i)` (for one link both are :math:`l_1`:
        a circle). For the centre of a circle every point is nearest; (r_min, 0, 0) is returned.

        >>> OneDofPlanarRobot(1.0).nearest_reachable_point([0.0, -2.0, 0.5])
        array([ 0., -1.,  0.])
        """
        lengths = self.numeric_lengths
        r_max = sum(lengths)
        r_min = max(0.0, 2 * max(lengths) - r_max)
        xy = np.array(argcheck.check_vector(point, 3, "point", " in m")[:2])
        r = float(np.hypot(*xy))
        radius = min(max(r, r_min), r_max)
        direction = xy / r if r > 0 else np.array([1.0, 0.0])
        return np.array([*(radius * direction), 0.0])

    # ------------------------------------------------------------------ input
    def check_theta(self, theta, name="theta"):
        """The joint values as a tuple of n floats or sympy expressions, checked.

        A bare number counts as one joint value; a string, a bool, a NaN or a wrong number
        of values is refused with an error naming ``name``.
        """
        if is_sympy(theta, "MatrixBase"):
            theta = list(theta)
        values = [theta] if isinstance(theta, numbers.Number) or is_sympy(theta) else theta
        if isinstance(values, (list, tuple)) and any(symbolic.is_symbolic(v) for v in values):
            if len(values) != self.dof:
                raise ValueError(f"{name} must have {self.dof} joint value(s) in radians for {self!r}, "
                                 f"got {len(values)}: {theta!r}")
            return tuple(sympy.sympify(v) for v in values)
        try:
            return argcheck.check_vector(values, self.dof, name, " in radians")
        except ValueError as exc:
            raise ValueError(f"{exc} (for {self!r})") from None

    # ------------------------------------------------------------------ kinematics
    def pose(self, theta):
        r"""The end-effector pose :math:`\underline{x}(\boldsymbol{\theta})`, a unit dual quaternion
        (what DQ Robotics calls ``fkm``); ``theta`` n joint values [rad]."""
        return link_poses(self.check_theta(theta), self._lengths)[-1]

    def fkm(self, theta):
        r"""Forward kinematics as the lesson names it: the end-effector *translation*
        :math:`\boldsymbol{t} = \operatorname{translation}(\underline{x})`, a pure quaternion
        :math:`t_x\hat{\imath} + t_y\hat{\jmath} + t_z\hat{k}` [m] (DQ Robotics' ``fkm`` is the pose, :meth:`pose` here).

        ``theta``: n joint values [rad] (a bare number for n = 1), floats or sympy expressions.
        """
        return translation_of(self.check_theta(theta), self._lengths)

    def joint_positions(self, theta) -> np.ndarray:
        """Positions [m] of the base, each joint and the end effector at ``theta`` (n values [rad]):
        float array, shape (n + 1, 3), rows base first, columns x, y, z."""
        poses = link_poses(self.check_theta(theta), self.numeric_lengths)
        return np.array([vec3(translation(x)) for x in poses], dtype=float)

    def translation_jacobian(self, theta):
        r"""Translation Jacobian :math:`J_t = \partial\operatorname{vec}_3(\boldsymbol{t})/\partial\boldsymbol{\theta}` [m/rad]
        of the lesson's :meth:`fkm` (DQ Robotics' Jacobians are of the pose: 8×n, or 4×n for its translation).

        ``theta``: n joint values [rad]. Shape (3, n), rows x, y, z, columns the joints: a float array for numbers (the compiled derivative), a
        sympy Matrix for symbols (sympy's differentiation of the FKM).
        """
        theta = self.check_theta(theta)
        if self.is_symbolic or any(symbolic.is_symbolic(v) for v in theta):
            q = symbolic.joint_symbols(self.dof)
            J = symbolic.jacobian(vec3(self.fkm(q)), q)
            return J if tuple(theta) == tuple(q) else sympy.simplify(J.subs(dict(zip(q, theta))))
        return self.chain.jacobian(theta)

    @functools.cached_property
    def chain(self) -> Chain:
        """The numeric fast path: FKM and Jacobian compiled once per dof (see :class:`~dqlesson.kinematics.Chain`)."""
        return Chain(self.dof, self.numeric_lengths)


class OneDofPlanarRobot(PlanarRobot):
    r"""The lesson's robot: one revolute joint about z and a link of length ``l1``.

    >>> robot = OneDofPlanarRobot(1.0)
    >>> robot.fkm(0.0)
    i
    >>> robot.ikm_tx(0.5)             # the branch theta1 in [0, pi]
    1.0471975511965979
    """

    def __init__(self, l1):
        super().__init__([l1])

    @property
    def l1(self):
        """The link length [m]."""
        return self._lengths[0]

    def _ikm_ratio(self, value, name):
        if symbolic.is_symbolic(value):
            return value / self.l1
        value = argcheck.check_real(value, name, "a coordinate in m")
        l1 = self.numeric_lengths[0]
        if abs(value) > l1:
            raise ValueError(
                f"{name} = {value!r} m is out of reach: the end effector of a link of length "
                f"l1 = {l1!r} m can only reach {name} in [-{l1!r}, {l1!r}]")
        return value / l1

    def ikm_tx(self, tx):
        r"""Inverse kinematics by x: :math:`\theta_1 = \arccos(t_x / l_1)`, the branch in [0, π].

        The other solution is :math:`-\theta_1`. ``ValueError`` if :math:`|t_x| > l_1`.
        """
        r = self._ikm_ratio(tx, "tx")
        return symbolic.functions_for(r).acos(r)

    def ikm_ty(self, ty):
        r"""Inverse kinematics by y: :math:`\theta_1 = \arcsin(t_y / l_1)`, the branch in [-π/2, π/2].

        The other solution is :math:`\pi - \theta_1`. ``ValueError`` if :math:`|t_y| > l_1`.
        """
        r = self._ikm_ratio(ty, "ty")
        return symbolic.functions_for(r).asin(r)

    def ikm_branches(self, coordinate, value):
        r"""Both joint values that give the coordinate ``"tx"`` or ``"ty"`` = ``value`` [m].

        Returns ``(theta, other)``: the branch of :meth:`ikm_tx` / :meth:`ikm_ty` and the
        mirror solution (:math:`-\theta_1` by x, :math:`\pi - \theta_1` by y).

        >>> OneDofPlanarRobot(1.0).ikm_branches("ty", 1.0)
        (1.5707963267948966, 1.5707963267948966)
        """
        if coordinate == "tx":
            theta = self.ikm_tx(value)
            return theta, -theta
        if coordinate == "ty":
            theta = self.ikm_ty(value)
            return theta, symbolic.functions_for(theta).pi - theta
        raise ValueError(f"coordinate must be 'tx' or 'ty', got {coordinate!r}")

    def translation_jacobian(self, theta):
        r"""The lesson's hand-derived Jacobian :math:`\operatorname{vec}_3[l_1(-\hat{\imath}\sin\theta_1 + \hat{\jmath}\cos\theta_1)]`
        [m/rad], shape (3, 1); ``theta`` is θ1 [rad] (a number, or one value in a sequence), as for every robot.

        >>> OneDofPlanarRobot(2.0).translation_jacobian(theta=0.0).ravel().tolist()
        [0.0, 2.0, 0.0]
        """
        (theta1,) = self.check_theta(theta)
        f = symbolic.functions_for(theta1, self.l1)
        v = vec3(self.l1 * (-i_ * f.sin(theta1) + j_ * f.cos(theta1)))
        return v if is_sympy(v, "MatrixBase") else v.reshape(3, 1)


class TwoDofPlanarRobot(PlanarRobot):
    r"""Two revolute joints about z with links ``l1`` and ``l2`` (the homework's reference answer).

    ``theta[1]`` is relative to the first link:
    :math:`\boldsymbol{t} = [l_1\cos\theta_1 + l_2\cos(\theta_1+\theta_2)]\hat{\imath}
    + [l_1\sin\theta_1 + l_2\sin(\theta_1+\theta_2)]\hat{\jmath}`.

    >>> TwoDofPlanarRobot(1.0, 1.0).fkm([0.0, math.pi / 2])
    i + j
    """

    def __init__(self, l1, l2):
        super().__init__([l1, l2])

    @property
    def l1(self):
        """The first link's length [m]."""
        return self._lengths[0]

    @property
    def l2(self):
        """The second link's length [m]."""
        return self._lengths[1]
