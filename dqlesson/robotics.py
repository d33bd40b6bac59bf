r"""Serial manipulators from a DH table and their pseudo-inverse controller, with DQ Robotics' names.

Code written for DQ Robotics' Python lessons 6, 7 and 8 ("Robot Control Basics", parts 2 and 3,
and "Optimization-based Robot Control") runs on this module by changing only its imports:
``from dqlesson.robotics import *`` gives ``DQ_SerialManipulatorDH``,
``DQ_PseudoinverseController``, ``DQ_ClassicQPController``, ``DQ_QuadprogSolver``,
``DQ_Kinematics``, ``DQ_Geometry``, ``ControlObjective`` and the algebra (``DQ``, ``i_``,
``vec4``, ``vec8``, ...).

One link in the standard (distal) DH convention is

.. math::
    \underline{x}^{i-1}_i = \underbrace{\left(\cos\tfrac{\theta_i}{2} + \hat{k}\sin\tfrac{\theta_i}{2}\right)}_{\text{rot}_z(\theta_i)}
    \underbrace{\left(1 + \tfrac12\varepsilon\hat{k}d_i\right)}_{\text{trans}_z(d_i)}
    \underbrace{\left(1 + \tfrac12\varepsilon\hat{\imath}a_i\right)}_{\text{trans}_x(a_i)}
    \underbrace{\left(\cos\tfrac{\alpha_i}{2} + \hat{\imath}\sin\tfrac{\alpha_i}{2}\right)}_{\text{rot}_x(\alpha_i)},

with :math:`\theta_i = \theta_{\mathrm{DH},i} + q_i` for a revolute joint and
:math:`d_i = d_{\mathrm{DH},i} + q_i` for a prismatic one. The pose is the product of the links,
:math:`\underline{x} = \prod_{i=1}^n \underline{x}^{i-1}_i`, and column i of the pose Jacobian is
:math:`\mathrm{vec}_8\big(\tfrac12\,\underline{x}^0_{i-1}\,\underline{w}\,(\underline{x}^0_{i-1})^*\,\underline{x}\big)`
with :math:`\underline{w} = \hat{k}` (revolute) or :math:`\varepsilon\hat{k}` (prismatic).

The lesson 6 robot at the lesson's joint values:

>>> robot = planar_robot_dh([1, 1, 1])
>>> x = robot.fkm([-0.1, 0.55, -1.02])
>>> translation(x)
2.73735i - 0.2045j
>>> J = robot.pose_jacobian([-0.1, 0.55, -1.02])
>>> robot.translation_jacobian(J, x).round(4)
array([[0.    , 0.    , 0.    ],
       [0.2045, 0.1047, 0.5396],
       [2.7374, 1.7423, 0.8419],
       [0.    , 0.    , 0.    ]])

Floats give numpy arrays; sympy symbols give sympy matrices (see :class:`DQ_SerialManipulatorDH`).
"""
from __future__ import annotations

import dataclasses
import enum
import functools
import numbers
import weakref

import numpy as np

from . import argcheck, lessons, symbolic
from .symbolic import is_sympy, sympy
from . import control_core
from .geometry import DQ_Geometry, DQ_Kinematics, rotation_jacobian, translation_jacobian
from .optimization import DQ_QuadprogSolver, InfeasibleProblemError
from .optimization import check_constraints
from .dq import *  # noqa: F401,F403  (DQ Robotics' names, re-exported as `from dqrobotics import *` gives them)
from .dq import __all__ as _dq_all
from .dq import DQ, C8, E_, as_dq, conj, haminus4, haminus8, hamiplus4, hamiplus8, i_, is_unit, k_, known_unit
from .dq import translation
from .kinematics import pseudo_inverse

__all__ = [*_dq_all, "JOINT_ROTATIONAL", "JOINT_PRISMATIC", "dh_link", "DQ_SerialManipulatorDH", "planar_robot_dh",
           "translation_jacobian", "rotation_jacobian", "frame_translations", "link_end_translations",
           "ControlObjective", "DQ_PseudoinverseController", "PseudoinverseRun", "pseudoinverse_control_run",
           # lesson 8
           "DQ_Kinematics", "DQ_Geometry", "DQ_QuadprogSolver", "DQ_ClassicQPController", "InfeasibleProblemError",
           "joint_limit_constraint", "QPRun", "qp_control_run"]

#: The joint types of a DH table's fifth row (DQ Robotics' Python takes the numbers 0 and 1).
JOINT_ROTATIONAL = 0
JOINT_PRISMATIC = 1
_JOINT_NAMES = {JOINT_ROTATIONAL: "revolute", JOINT_PRISMATIC: "prismatic"}
_DH_ROWS = ("theta", "d", "a", "alpha", "type")
_Q_UNIT = " (rad for a revolute joint, m for a prismatic one)"


# ---------------------------------------------------------------------- one DH link
def _exact(value):
    """A number as sympy sees it best: whole floats become Integers (1.0 -> 1), the rest stays."""
    if is_sympy(value):
        return value
    value = float(value)
    return sympy.Integer(int(value)) if value.is_integer() else sympy.Float(value)


def dh_link(theta, d, a, alpha) -> DQ:
    r"""The pose of one standard DH link, rot_z(θ) · trans_z(d) · trans_x(a) · rot_x(α), as a unit DQ.

    Parameters
    ----------
    theta, alpha : float or sympy expression
        Rotations about z and about the new x [rad].
    d, a : float or sympy expression
        Translations along z and along the new x [m].

    Returns
    -------
    DQ
        Float coefficients for numbers, sympy ones when any argument is symbolic.

    >>> dh_link(0.0, 0.0, 1.0, 0.0)                 # a link of length 1 along x
    1 + E*(0.5i)
    >>> t = sympy.Symbol('theta1', real=True)
    >>> dh_link(t, 0, 1, 0)
    cos(theta1/2) + sin(theta1/2)*k + E*(cos(theta1/2)/2*i + sin(theta1/2)/2*j)
    """
    values = (theta, d, a, alpha)
    if any(symbolic.is_symbolic(v) for v in values):
        theta, d, a, alpha = (_exact(v) for v in values)
    else:
        theta, d, a, alpha = (argcheck.check_real(v, name, meaning) for v, name, meaning in
                              zip(values, _DH_ROWS, ("rad", "m", "m", "rad")))
    f = symbolic.functions_for(theta, alpha)
    rot_z = f.cos(theta / 2) + k_ * f.sin(theta / 2)
    rot_x = f.cos(alpha / 2) + i_ * f.sin(alpha / 2)
    return known_unit(rot_z * (1 + E_ * k_ * (d / 2)) * (1 + E_ * i_ * (a / 2)) * rot_x)


# ---------------------------------------------------------------------- the serial manipulator
def _check_dh(dh):
    """The DH table as an array (5, n): float, or object (sympy entries) when any entry is symbolic."""
    if isinstance(dh, (str, bytes)) or dh is None:
        raise TypeError(f"dh must be a 5×n table (rows theta, d, a, alpha, type), got {dh!r}")
    table = np.array(sympy.Matrix(dh).tolist() if is_sympy(dh, "MatrixBase") else dh, dtype=object)
    if table.ndim != 2 or table.shape[0] != 5 or table.shape[1] < 1:
        raise ValueError(f"dh must be a 5×n table with n >= 1 joints (rows theta [rad], d [m], a [m], alpha [rad], "
                         f"type 0 = revolute or 1 = prismatic), got shape {np.shape(table)}")
    for index in np.ndindex(table.shape):     # sympy numbers (a sympy table of numbers) are numbers
        if is_sympy(table[index]) and table[index].is_number and table[index].is_real:
            table[index] = int(table[index]) if table[index].is_Integer else float(table[index])
    for j, kind in enumerate(table[4]):
        if symbolic.is_symbolic(kind) or isinstance(kind, (bool, np.bool_)) or not isinstance(kind, numbers.Real) \
                or kind not in _JOINT_NAMES:
            raise ValueError(f"dh[4, {j}] (the type of joint {j + 1}) must be {JOINT_ROTATIONAL} (revolute) or "
                             f"{JOINT_PRISMATIC} (prismatic), got {kind!r}")
    geometry = table[:4]
    if any(symbolic.is_symbolic(v) for v in geometry.ravel()):
        return np.vstack([geometry, table[4:].astype(int)]), True
    for row, name in enumerate(_DH_ROWS[:4]):
        for j, v in enumerate(geometry[row]):
            argcheck.check_real(v, f"dh[{row}, {j}]", f"{name} of joint {j + 1}")
    return table.astype(float), False


class DQ_SerialManipulatorDH(DQ_Kinematics):
    r"""A serial manipulator from a standard DH table (DQ Robotics' class of the same name).

    Parameters
    ----------
    dh : array (5, n)
        Rows θ [rad], d [m], a [m], α [rad] and the joint type (0 = :data:`JOINT_ROTATIONAL`,
        1 = :data:`JOINT_PRISMATIC`); one column per joint. Numbers or sympy expressions.

    Raises
    ------
    ValueError, TypeError
        For a table of another shape, a joint type other than 0 or 1, or a non-finite entry.

    Joint values ``q`` (n,) may be floats (results are floats: :meth:`fkm` a DQ,
    :meth:`pose_jacobian` a numpy array) or sympy expressions (a symbolic DQ and a sympy Matrix).

    DQ Robotics' names implemented here: ``fkm(q, ith)``, ``raw_fkm``, ``pose_jacobian(q, ith)``
    (8 × (ith + 1)), ``raw_pose_jacobian``, ``set_effector``/``get_effector``,
    ``set_reference_frame``/``get_reference_frame``, ``set_base_frame``/``get_base_frame``,
    ``get_dim_configuration_space``, ``get_thetas``, ``get_ds``, ``get_as``, ``get_alphas``,
    ``get_types``, ``pose_jacobian_derivative``/``raw_pose_jacobian_derivative`` (floats), and the
    static Jacobians of :class:`dqlesson.geometry.DQ_Kinematics` (``translation_jacobian``,
    ``rotation_jacobian``, ``line_jacobian``, ``plane_jacobian`` and the six distance
    Jacobians). Not here (the ``dqrobotics`` wheel has them): the other ``*_derivative``
    Jacobians (``translation_jacobian_derivative`` …), the joint and joint-velocity limits (``set_lower_q_limit`` …), ``distance_jacobian``, the ``*_residual``
    terms. Asking for one of those raises an AttributeError that says so.

    >>> robot = DQ_SerialManipulatorDH([[0, 0], [0, 0.2], [1, 0], [0, 0], [0, 1]])   # revolute, then prismatic
    >>> robot.get_dim_configuration_space()
    2
    >>> robot.fkm([0.0, 0.5])
    1 + E*(0.5i + 0.35k)
    >>> robot.pose_jacobian([0.0, 0.5]).round(3)
    array([[ 0.   ,  0.   ],
           [ 0.   ,  0.   ],
           [ 0.   ,  0.   ],
           [ 0.5  ,  0.   ],
           [-0.175,  0.   ],
           [ 0.   ,  0.   ],
           [ 0.25 ,  0.   ],
           [ 0.   ,  0.5  ]])
    """

    def __init__(self, dh):
        self._dh, self._symbolic = _check_dh(dh)
        self._effector = self._reference_frame = self._base_frame = None   # None: the identity 1

    def __getattr__(self, name):
        raise argcheck.missing_name(type(self).__name__, name, _ROBOT_NAMES, _WHEEL_ROBOT_NAMES,
                            "from dqrobotics.robot_modeling import DQ_SerialManipulatorDH")

    # ------------------------------------------------------------------ frames
    def set_effector(self, effector):
        r"""The effector's pose :math:`\underline{x}_e` in the last link's frame (a unit DQ): :meth:`fkm` of the
        whole chain is then :math:`\underline{x}_{ref}\,\underline{x}_{raw}\,\underline{x}_e`."""
        self._effector = _check_frame(effector, "effector")

    def get_effector(self) -> DQ:
        """The effector's pose in the last link's frame (1 unless :meth:`set_effector` set one)."""
        return DQ(1) if self._effector is None else self._effector

    def set_reference_frame(self, reference_frame):
        """The pose of the robot's base in the world (a unit DQ): :meth:`fkm` starts from it (DQ Robotics' use)."""
        self._reference_frame = _check_frame(reference_frame, "reference_frame")

    def get_reference_frame(self) -> DQ:
        """The reference frame :meth:`set_reference_frame` set (DQ(1) when none was)."""
        return DQ(1) if self._reference_frame is None else self._reference_frame

    def set_base_frame(self, base_frame):
        """The base frame, kept for DQ Robotics' code; as in DQ Robotics it does not enter :meth:`fkm`
        (:meth:`set_reference_frame` does)."""
        self._base_frame = _check_frame(base_frame, "base_frame")

    def get_base_frame(self) -> DQ:
        """The base frame :meth:`set_base_frame` set (DQ(1) when none was)."""
        return DQ(1) if self._base_frame is None else self._base_frame

    # DQ Robotics' accessors
    def get_dim_configuration_space(self) -> int:
        """The number of joints n."""
        return self._dh.shape[1]

    def get_thetas(self):
        """The θ row of the DH table (n,) [rad]."""
        return self._dh[0].copy()

    def get_ds(self):
        """The d row of the DH table (n,) [m]."""
        return self._dh[1].copy()

    def get_as(self):
        """The a row of the DH table (n,) [m]."""
        return self._dh[2].copy()

    def get_alphas(self):
        """The α row of the DH table (n,) [rad]."""
        return self._dh[3].copy()

    def get_types(self):
        """The joint types (n,): 0 revolute, 1 prismatic."""
        return self._dh[4].astype(int)

    @property
    def dh(self):
        """A copy of the DH table (5, n)."""
        return self._dh.copy()

    def __repr__(self):
        kinds = ", ".join(_JOINT_NAMES[int(k)] for k in self._dh[4])
        return f"DQ_SerialManipulatorDH({self.get_dim_configuration_space()} joints: {kinds})"

    # ------------------------------------------------------------------ kinematics
    def _joint_values(self, q):
        n = self.get_dim_configuration_space()
        if is_sympy(q, "MatrixBase") or (np.ndim(q) > 0 and any(symbolic.is_symbolic(v) for v in
                                                                        np.asarray(q, dtype=object).ravel())):
            values = list(sympy.Matrix(q)) if is_sympy(q, "MatrixBase") else list(np.asarray(q, dtype=object).ravel())
            if len(values) != n:
                raise ValueError(f"q must have {n} value(s){_Q_UNIT}, got {len(values)}: {q!r}")
            return values
        return list(argcheck.check_vector(q, n, "q", _Q_UNIT))

    def _check_ith(self, ith):
        n = self.get_dim_configuration_space()
        return n - 1 if ith is None else argcheck.check_count(ith, "ith (the last link, counted from 0)", 0, n - 1)

    def _links(self, q, count):
        """The poses of links 1 .. count (DQs) at joint values ``q``."""
        poses = []
        for j in range(count):
            theta, d, a, alpha, kind = self._dh[:, j]
            if kind == JOINT_PRISMATIC:
                d = d + q[j]
            else:
                theta = theta + q[j]
            poses.append(dh_link(theta, d, a, alpha))
        return poses

    def _frames(self, q, count):
        """x^0_0 = 1, x^0_1, ..., x^0_count (simplified link by link for symbols)."""
        x = known_unit(DQ(1))
        frames = [x]
        for link in self._links(q, count):
            x = x * link                    # a product of declared unit links stays declared
            if x.is_symbolic:
                x = known_unit(symbolic.simplify_dq(x))
            frames.append(x)
        return frames

    def raw_fkm(self, q, ith=None) -> DQ:
        r"""The pose of link ``ith + 1`` (default: the last) in the base's frame, without the reference frame
        and the effector: :math:`\prod_{i \le ith + 1}\underline{x}^{i-1}_i`.

        Parameters
        ----------
        q : sequence of n floats or sympy expressions
            Joint values, in the order of the table's columns [rad or m].
        ith : int, optional
            The last link included, 0 … n−1 (counted from 0 as DQ Robotics does).
        """
        q = self._joint_values(q)
        count = self._check_ith(ith) + 1
        if self._numeric(q):
            return DQ(batch_kinematics(self._dh[:, :count], np.array(q[:count])[None, :], jacobian=False)[0][0])
        return self._frames(q, count)[-1]

    def _numeric(self, q):
        """True for a numeric table and joint values: the fast (array) path, which equals the DQ products."""
        return not self._symbolic and all(type(v) is float for v in q)

    def fkm(self, q, ith=None) -> DQ:
        r"""The pose :math:`\underline{x}_{ref}\,\underline{x}^0_n\,\underline{x}_e` (or, with ``ith``, the pose of link
        ``ith + 1``, counted from 0 as DQ Robotics does: ``fkm(q, 0)`` is the first link's pose, in the
        reference frame, without the effector).

        Parameters
        ----------
        q : sequence of n floats or sympy expressions
            Joint values, in the order of the table's columns [rad or m].
        ith : int, optional
            The last link included, 0 … n−1 (default n−1: the whole chain and the effector).

        Returns
        -------
        DQ
        """
        ith = self._check_ith(ith)
        x = self.raw_fkm(q, ith)
        if self._reference_frame is not None:
            x = self._reference_frame * x
        if self._effector is not None and ith == self.get_dim_configuration_space() - 1:
            x = x * self._effector
        if x.is_symbolic and (self._reference_frame is not None or self._effector is not None):
            x = known_unit(symbolic.simplify_dq(x))
        return x

    def raw_pose_jacobian(self, q, ith=None):
        r"""The pose Jacobian of :meth:`raw_fkm` (8, ith + 1): no reference frame, no effector.

        Column i is :math:`\mathrm{vec}_8\big(\tfrac12\,\underline{x}^0_{i-1}\,\underline{w}_i\,
        (\underline{x}^0_{i-1})^*\,\underline{x}\big)`, :math:`\underline{w}_i = \hat{k}` for a
        revolute joint and :math:`\varepsilon\hat{k}` for a prismatic one. Rows follow ``vec8``
        (1, î, ĵ, k̂, ε, εî, εĵ, εk̂), columns the joints. A numpy array for floats, a sympy
        Matrix for symbols.
        """
        q = self._joint_values(q)
        count = self._check_ith(ith) + 1
        if self._numeric(q):
            return batch_kinematics(self._dh[:, :count], np.array(q[:count])[None, :])[1][0]
        frames = self._frames(q, count)
        x = frames[-1]
        columns = []
        for j in range(count):
            w = E_ * k_ if self._dh[4, j] == JOINT_PRISMATIC else k_
            column = frames[j] * w * conj(frames[j]) * x / 2
            columns.append(symbolic.simplify_dq(column).vec8() if column.is_symbolic else column.vec8())
        if any(is_sympy(c, "MatrixBase") for c in columns):
            return sympy.Matrix.hstack(*(sympy.Matrix(c) for c in columns))
        return np.column_stack(columns)

    def raw_pose_jacobian_derivative(self, q, q_dot, ith=None):
        r"""The time derivative of :meth:`raw_pose_jacobian` along the joint velocities ``q_dot``, shape (8, ith + 1).

        With the joint axes :math:`\underline z_j = \underline x^0_{j-1}\,\underline w_j\,(\underline x^0_{j-1})^*`
        (pure), column j of the Jacobian is :math:`\tfrac12\underline z_j\underline x`, and
        :math:`\dot{\underline x} = \tfrac12\sum_k \dot q_k\underline z_k\underline x`,
        :math:`\dot{\underline z}_j = \tfrac12\sum_{k<j}\dot q_k(\underline z_k\underline z_j - \underline z_j\underline z_k)`:
        column j of the derivative is :math:`\tfrac12(\dot{\underline z}_j\underline x + \underline z_j\dot{\underline x})`.
        Floats only.
        """
        q = self._joint_values(q)
        count = self._check_ith(ith) + 1
        if not self._numeric(q):
            raise TypeError("pose_jacobian_derivative takes numbers (a numeric table and q); for symbols, "
                            "differentiate pose_jacobian with sympy")
        q_dot = argcheck.check_vector(q_dot, self.get_dim_configuration_space(), "q_dot", " (rad/s or m/s)")
        frames = self._frames(q, count)
        x = frames[-1]
        axes = [frames[j] * (E_ * k_ if self._dh[4, j] == JOINT_PRISMATIC else k_) * conj(frames[j])
                for j in range(count)]
        x_dot = sum((axes[k] * x * (q_dot[k] / 2) for k in range(count)), DQ(0))
        columns = []
        for j in range(count):
            z_dot = sum(((axes[k] * axes[j] - axes[j] * axes[k]) * (q_dot[k] / 2) for k in range(j)), DQ(0))
            columns.append(((z_dot * x + axes[j] * x_dot) / 2).vec8())
        return np.column_stack(columns)

    def pose_jacobian_derivative(self, q, q_dot, ith=None):
        r"""The time derivative of :meth:`pose_jacobian` along ``q_dot`` (8, ith + 1), frames as there. Floats only."""
        ith = self._check_ith(ith)
        J_dot = self.raw_pose_jacobian_derivative(q, q_dot, ith)
        if self._effector is not None and ith == self.get_dim_configuration_space() - 1:
            J_dot = haminus8(self._effector) @ J_dot
        if self._reference_frame is not None:
            J_dot = hamiplus8(self._reference_frame) @ J_dot
        return J_dot

    def pose_jacobian(self, q, ith=None):
        r"""The pose Jacobian :math:`\partial\,\mathrm{vec}_8(\underline{x})/\partial q` of :meth:`fkm`, shape (8, ith + 1).

        :math:`\overset{+}{H}_8(\underline{x}_{ref})\,\overset{-}{H}_8(\underline{x}_e)\,J_{raw}` (the effector's
        factor only for the whole chain), :math:`J_{raw}` of :meth:`raw_pose_jacobian`.
        A numpy array for floats, a sympy Matrix for symbols.
        """
        ith = self._check_ith(ith)
        J = self.raw_pose_jacobian(q, ith)
        factors = []
        if self._effector is not None and ith == self.get_dim_configuration_space() - 1:
            factors.append(haminus8(self._effector))
        if self._reference_frame is not None:
            factors.append(hamiplus8(self._reference_frame))
        for H in factors:
            if is_sympy(J, "MatrixBase") or is_sympy(H, "MatrixBase"):
                J = (sympy.Matrix(H) * sympy.Matrix(J)).applyfunc(symbolic.combine_angles)
            else:
                J = H @ J
        return J


def _check_frame(frame, name) -> DQ:
    """A frame (effector, reference, base) as a unit DQ, else an error naming it."""
    x = as_dq(frame)
    if x is None:
        raise TypeError(f"{name} must be a unit dual quaternion (a DQ, e.g. 1 + 0.5*E_*(2*i_)), got {frame!r}")
    if not x.is_symbolic and not all(np.isfinite(float(c)) for c in x.q):
        raise ValueError(f"{name} must have finite coefficients (no NaN or infinity), got {x!r}")
    if not is_unit(x):
        raise ValueError(f"{name} must be a unit dual quaternion (norm 1: a pose), got {x!r}")
    return x


#: DQ Robotics' public names (``dqrobotics`` 26.4) of the classes this module mirrors, for the
#: AttributeError of a name dqlesson does not implement.
_WHEEL_ROBOT_NAMES = frozenset(
    "distance_jacobian distance_jacobian_derivative fkm get_alphas get_as get_base_frame get_dim_configuration_space "
    "get_ds get_effector get_lower_q_dot_limit get_lower_q_limit get_reference_frame get_thetas get_types "
    "get_upper_q_dot_limit get_upper_q_limit line_jacobian line_jacobian_derivative "
    "line_segment_to_line_segment_distance_jacobian line_to_line_angle_jacobian line_to_line_angle_residual "
    "line_to_line_distance_jacobian line_to_line_residual line_to_point_distance_jacobian line_to_point_residual "
    "plane_jacobian plane_jacobian_derivative plane_to_point_distance_jacobian plane_to_point_residual "
    "point_to_line_distance_jacobian point_to_line_residual point_to_plane_distance_jacobian "
    "point_to_plane_residual point_to_point_distance_jacobian point_to_point_residual pose_jacobian "
    "pose_jacobian_derivative raw_fkm raw_pose_jacobian raw_pose_jacobian_derivative rotation_jacobian "
    "rotation_jacobian_derivative set_base_frame set_effector set_lower_q_dot_limit set_lower_q_limit "
    "set_reference_frame set_upper_q_dot_limit set_upper_q_limit translation_jacobian "
    "translation_jacobian_derivative".split())
_WHEEL_CONTROLLER_NAMES = frozenset(
    "compute_setpoint_control_signal compute_tracking_control_signal get_control_objective get_damping get_gain "
    "get_jacobian get_last_error_signal get_task_variable is_set reset_stability_counter set_control_objective "
    "set_damping set_gain set_primitive_to_effector set_stability_counter_max set_stability_threshold "
    "set_target_primitive system_reached_stable_region compute_objective_function_linear_component "
    "compute_objective_function_symmetric_matrix set_equality_constraint set_inequality_constraint".split())


def _public(cls):
    return frozenset(n for n in dir(cls) if not n.startswith("_"))


_ROBOT_NAMES = _public(DQ_SerialManipulatorDH)


def planar_robot_dh(lengths) -> DQ_SerialManipulatorDH:
    """A planar arm of revolute joints about z with links of the given lengths (θ = d = α = 0, a = l_i).

    ``planar_robot_dh([1, 1, 1])`` is lesson 6's robot, ``planar_robot_dh([1] * 7)`` lesson 7's.

    Parameters
    ----------
    lengths : sequence of n positive floats (or sympy symbols) [m]

    >>> planar_robot_dh([1, 1, 1]).dh
    array([[0., 0., 0.],
           [0., 0., 0.],
           [1., 1., 1.],
           [0., 0., 0.],
           [0., 0., 0.]])
    """
    if isinstance(lengths, (str, bytes)) or np.ndim(lengths) != 1 or len(lengths) == 0:
        raise ValueError(f"lengths must be a sequence of n >= 1 link lengths in m, got {lengths!r}")
    lengths = [l if symbolic.is_symbolic(l) else argcheck.check_positive(l, f"lengths[{j}]", "a link length in m")
               for j, l in enumerate(lengths)]
    n = len(lengths)
    return DQ_SerialManipulatorDH([[0] * n, [0] * n, lengths, [0] * n, [JOINT_ROTATIONAL] * n])


def frame_translations(robot, q) -> np.ndarray:
    """The translations (x, y, z) [m] of the base and of each link's frame, shape (n + 1, 3), for drawing;
    for a run's joint values Q (B, n) at once, (B, n + 1, 3).

    >>> frame_translations(planar_robot_dh([1, 1]), [0.0, np.pi / 2]).round(12)
    array([[0., 0., 0.],
           [1., 0., 0.],
           [1., 1., 0.]])
    >>> frame_translations(planar_robot_dh([1, 1]), [[0.0, np.pi / 2], [0.0, 0.0]])[:, -1].round(12)
    array([[1., 1., 0.],
           [2., 0., 0.]])
    """
    robot = _check_robot(robot)
    if np.ndim(q) == 2:
        frames = _batch_frames(robot._dh, argcheck.check_batch(q, robot.get_dim_configuration_space(), "Q", _Q_UNIT))
        return batch_translations(frames)
    q = robot._joint_values(q)
    frames = robot._frames(q, robot.get_dim_configuration_space())
    return np.array([translation(x).vec3() for x in frames], dtype=float)


def _check_robot(robot):
    """The robot as dqlesson's DQ_SerialManipulatorDH: DQ Robotics' own (the wheel's) is read by its getters."""
    getters = ("get_thetas", "get_ds", "get_as", "get_alphas", "get_types")
    if not isinstance(robot, DQ_SerialManipulatorDH) and type(robot).__name__ == "DQ_SerialManipulatorDH" \
            and all(callable(getattr(robot, g, None)) for g in getters):
        robot = DQ_SerialManipulatorDH(np.array([np.ravel(getattr(robot, g)()) for g in getters], dtype=float))
    if not isinstance(robot, DQ_SerialManipulatorDH):
        raise TypeError(f"robot must be a DQ_SerialManipulatorDH (dqlesson.robotics' or DQ Robotics'), got {robot!r}")
    if robot._symbolic:
        raise ValueError("robot must have a numeric DH table here (its table holds sympy symbols)")
    return robot


# ---------------------------------------------------------------------- the controller
class ControlObjective(enum.Enum):
    """What the controller steers: the translation (vec4 t), the rotation (vec4 r) or the pose (vec8 x)."""

    Translation = "Translation"
    Rotation = "Rotation"
    Pose = "Pose"


_REFERENCE_SIZE = {ControlObjective.Translation: 4, ControlObjective.Rotation: 4, ControlObjective.Pose: 8}
_REFERENCE_FORM = {ControlObjective.Translation: "vec4(t_d) of a pure quaternion t_d (real part 0)",
                   ControlObjective.Rotation: "vec4(r_d) of a unit quaternion r_d",
                   ControlObjective.Pose: "vec8(x_d) of a unit dual quaternion x_d"}
#: How far a task reference may be from its kind (a pure or unit (dual) quaternion).
REFERENCE_TOLERANCE = 1e-6


def _check_objective(objective):
    if not isinstance(objective, ControlObjective):
        raise TypeError(f"objective must be ControlObjective.Translation, ControlObjective.Rotation or "
                        f"ControlObjective.Pose, got {objective!r}")
    return objective


def _check_reference(objective, reference):
    """The task reference as a float array (4,) or (8,), checked to be of the objective's kind."""
    size = _REFERENCE_SIZE[objective]
    if isinstance(reference, DQ):
        reference = reference.vec8() if size == 8 else reference.vec4()
    array = argcheck.check_real_array(reference, "task_reference", "")
    if array.size != size:
        raise ValueError(f"task_reference for ControlObjective.{objective.name} must be "
                         f"{_REFERENCE_FORM[objective]}, {size} numbers; got {array.size}: {reference!r}")
    y = np.array(argcheck.check_vector(array, size, "task_reference"))
    tol = REFERENCE_TOLERANCE
    if objective is ControlObjective.Translation and abs(y[0]) > tol:
        raise ValueError(f"task_reference for ControlObjective.Translation must be {_REFERENCE_FORM[objective]}; "
                         f"its real part (first entry) is {float(y[0])!r}, not 0")
    if objective is not ControlObjective.Translation:
        norm = float(np.linalg.norm(y[:4]))
        if abs(norm - 1) > tol:
            raise ValueError(f"task_reference for ControlObjective.{objective.name} must be "
                             f"{_REFERENCE_FORM[objective]}; its primary part has norm {norm!r}, not 1")
    if objective is ControlObjective.Pose and abs(float(y[:4] @ y[4:])) > tol:
        raise ValueError(f"task_reference for ControlObjective.Pose must be {_REFERENCE_FORM[objective]}; "
                         f"vec4(P)·vec4(D) is {float(y[:4] @ y[4:])!r}, not 0")
    return y


class _KinematicController:
    """What DQ Robotics' kinematic controllers share: the objective, gain, damping, task variable and
    Jacobian, the last error, and the stability counter (``set_stability_threshold`` …)."""

    _DEFAULT_DAMPING = 0.0

    def __init__(self, robot):
        self._robot = _check_robot(robot)
        self._objective = None
        self._gain = None
        self._damping = self._DEFAULT_DAMPING
        self._last_error = None
        self._stability_threshold = 0.0
        self._stability_counter = 0
        self._stability_counter_max = 10

    def __getattr__(self, name):
        raise argcheck.missing_name(type(self).__name__, name, _public(type(self)), _WHEEL_CONTROLLER_NAMES,
                            f"from dqrobotics.robot_control import {type(self).__name__}")

    def set_control_objective(self, objective):
        """``ControlObjective.Translation``, ``.Rotation`` or ``.Pose``."""
        self._objective = _check_objective(objective)

    def get_control_objective(self):
        """The objective set (None before :meth:`set_control_objective`)."""
        return self._objective

    def set_gain(self, gain):
        """The gain η > 0 [1/s]."""
        self._gain = argcheck.check_positive(gain, "gain", "the controller gain eta in 1/s")

    def get_gain(self):
        """The gain η [1/s] (None before :meth:`set_gain`)."""
        return self._gain

    def set_damping(self, damping):
        """The damping λ ≥ 0."""
        self._damping = argcheck.check_nonnegative(damping, "damping", "lambda, the damping")

    def get_damping(self):
        """The damping λ."""
        return self._damping

    def is_set(self) -> bool:
        """True once an objective and a gain are set."""
        return self._objective is not None and self._gain is not None

    def _require_set(self):
        if self._objective is None:
            raise RuntimeError("set the control objective first: set_control_objective(ControlObjective.Translation "
                               "| Rotation | Pose)")
        if self._gain is None:
            raise RuntimeError("set the gain first: set_gain(eta) with eta > 0")

    def _q(self, q):
        return np.array(argcheck.check_vector(q, self._robot.get_dim_configuration_space(), "q", _Q_UNIT))[None, :]

    def get_task_variable(self, q):
        """y(q): vec4(t), vec4(r) or vec8(x), as the objective asks, shape (4,) or (8,)."""
        self._require_set()
        return batch_task(self._objective, *robot_kinematics(self._robot, self._q(q)))[0][0]

    def get_jacobian(self, q):
        """The objective's Jacobian at ``q``: J_t (4, n), J_r (4, n) or the pose Jacobian (8, n)."""
        self._require_set()
        return batch_task(self._objective, *robot_kinematics(self._robot, self._q(q)))[1][0]

    def get_last_error_signal(self):
        """ỹ = y(q) − y_d of the last ``compute_setpoint_control_signal`` (each controller's own), shape (4,) or (8,)."""
        if self._last_error is None:
            raise RuntimeError("no control signal computed yet: call compute_setpoint_control_signal first")
        return self._last_error.copy()

    # DQ Robotics' stability counter: "stable" after ``counter_max`` steps whose error changed by less
    # than the threshold (the threshold is 0 until set: never stable).
    def set_stability_threshold(self, threshold):
        """The change ‖ỹ_k − ỹ_{k−1}‖ below which a step counts toward :meth:`system_reached_stable_region`."""
        self._stability_threshold = argcheck.check_nonnegative(threshold, "threshold", "the stability threshold")

    def set_stability_counter_max(self, counter_max):
        """How many such steps in a row make the system stable (default 10)."""
        self._stability_counter_max = argcheck.check_count(counter_max, "counter_max", 0, 2 ** 31 - 1)

    def reset_stability_counter(self):
        """Start counting again."""
        self._stability_counter = 0

    def system_reached_stable_region(self) -> bool:
        """True once the last ``counter_max`` errors changed by less than the threshold."""
        return self._stability_counter >= self._stability_counter_max

    def _record(self, error):
        if self._last_error is not None and np.linalg.norm(self._last_error - error) < self._stability_threshold:
            self._stability_counter = min(self._stability_counter + 1, self._stability_counter_max)
        else:
            self._stability_counter = 0
        self._last_error = error


class DQ_PseudoinverseController(_KinematicController):
    r"""DQ Robotics' pseudo-inverse task-space controller: :math:`u = -\eta J^{+}_\lambda\,(y(q) - y_d)`.

    The pairs (task variable y, Jacobian J) are: translation (vec4 t, :math:`J_t`), rotation
    (vec4 r, :math:`J_r`), pose (vec8 x, :math:`J_{\underline x}`). :math:`J^{+}_\lambda` is
    :func:`dqlesson.kinematics.pseudo_inverse`: the Moore–Penrose inverse for λ = 0, else
    :math:`(J^TJ + \lambda^2 I)^{-1}J^T`.

    DQ Robotics' names implemented: ``set_control_objective``, ``set_gain``, ``set_damping``
    (and their ``get_``), ``is_set``, ``get_task_variable``, ``get_jacobian``,
    ``compute_setpoint_control_signal``, ``get_last_error_signal``, ``set_stability_threshold``,
    ``set_stability_counter_max``, ``reset_stability_counter``, ``system_reached_stable_region``.
    Not here (the ``dqrobotics`` wheel has them): ``compute_tracking_control_signal``,
    ``set_primitive_to_effector``, ``set_target_primitive`` and the objectives other than
    Translation, Rotation and Pose.

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
        With a numeric DH table.

    >>> robot = planar_robot_dh([1, 1, 1])
    >>> controller = DQ_PseudoinverseController(robot)
    >>> controller.set_control_objective(ControlObjective.Translation)
    >>> controller.set_gain(5.0)
    >>> controller.set_damping(0.0)
    >>> u = controller.compute_setpoint_control_signal([-0.4, 1.71, 0.85], vec4(1.25 * i_ + 1.25 * j_))
    >>> u.round(4)
    array([-1.458 , -0.6689,  0.1464])
    >>> controller.get_last_error_signal().round(4)
    array([ 0.    , -0.6268,  0.1582,  0.    ])
    """

    def set_damping(self, damping):
        """The damping λ ≥ 0 of the pseudo-inverse (0: the plain Moore–Penrose inverse)."""
        self._damping = argcheck.check_nonnegative(damping, "damping", "lambda of the damped pseudo-inverse")

    def compute_setpoint_control_signal(self, q, task_reference):
        r"""The joint velocities :math:`u = -\eta J^{+}_\lambda\,\tilde y` (n,) [rad/s or m/s].

        Parameters
        ----------
        q : sequence of n floats
            Joint values [rad or m].
        task_reference : array (4,) or (8,), or a DQ
            ``vec4(t_d)`` (translation), ``vec4(r_d)`` (rotation) or ``vec8(x_d)`` (pose).

        Raises
        ------
        RuntimeError
            Before the objective or the gain is set.
        ValueError
            For a reference of the wrong size or kind (the error names the form expected).
        """
        self._require_set()
        y_d = _check_reference(self._objective, task_reference)
        u, error = control_signal(self._objective, self._robot, self._q(q), y_d, self._gain, self._damping)
        self._record(error[0])
        return u[0]


class DQ_ClassicQPController(_KinematicController):
    r"""DQ Robotics' QP task-space controller: :math:`u \in \arg\min_{\dot q}\ \|J\dot q + \eta\tilde y\|^2 + \lambda^2\|\dot q\|^2` s.t. :math:`W\dot q \preceq w`, :math:`A\dot q = b`.

    In the solver's form :math:`\tfrac12 u^THu + f^Tu` with :math:`H = J^TJ + \lambda^2 I` and
    :math:`f = \eta J^T\tilde y` (:meth:`compute_objective_function_symmetric_matrix`,
    :meth:`compute_objective_function_linear_component`), :math:`\tilde y = y(q) - y_d` as for
    :class:`DQ_PseudoinverseController`. With no active constraint u is
    :math:`-\eta(J^TJ + \lambda^2I)^{-1}J^T\tilde y`, the damped pseudo-inverse controller's.

    **The damping enters H as it is given**, as in DQ Robotics (``dqrobotics`` 26.4 and its C++
    source): ``set_damping(d)`` makes :math:`H = J^TJ + d\,I`, so d plays the part of
    :math:`\lambda^2`, while ``DQ_PseudoinverseController.set_damping(λ)`` squares its λ. The two
    controllers agree without constraints when the QP's damping is the square of the
    pseudo-inverse's (the lessons' λ = 1 hides the difference). dqlesson keeps DQ Robotics'
    meaning, so that DQ Robotics' code gives DQ Robotics' numbers.

    The constraints stay until they are set again (the lessons set them before every step,
    since W and w depend on q). The damping must be > 0 when J has fewer rows than columns (H
    must be positive definite); the default is DQ Robotics' 0.001.

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
        With a numeric DH table.
    solver : DQ_QuadprogSolver
        Or any object with ``solve_quadratic_program(H, f, A, b, Aeq, beq)`` (DQ Robotics' own
        ``dqrobotics.solvers.DQ_QuadprogSolver`` works too: empty constraints are passed as None).
        The controller keeps a reference to it; DQ Robotics' C++ controller holds only a raw
        pointer, so there keep the solver in a variable (``DQ_ClassicQPController(robot,
        DQ_QuadprogSolver())`` fails later with "pure virtual function" once Python frees the solver).

    >>> robot = planar_robot_dh([1, 1, 1])
    >>> solver = DQ_QuadprogSolver()
    >>> controller = DQ_ClassicQPController(robot, solver)
    >>> controller.set_control_objective(ControlObjective.Translation)
    >>> controller.set_gain(10.0)
    >>> controller.set_damping(1.0)
    >>> q = [0.1, 0.2, 0.3]
    >>> controller.set_inequality_constraint([[1.0, 0.0, 0.0]], [0.5])     # the first joint: u_1 <= 0.5 rad/s
    >>> controller.compute_setpoint_control_signal(q, vec4(3 * j_)).round(4)
    array([0.5   , 8.9757, 6.7712])
    """

    _DEFAULT_DAMPING = 1e-3

    def __init__(self, robot, solver):
        super().__init__(robot)
        if not callable(getattr(solver, "solve_quadratic_program", None)):
            raise TypeError(f"solver must be a QP solver with solve_quadratic_program(H, f, A, b, Aeq, beq), such as "
                            f"DQ_QuadprogSolver(), got {solver!r}")
        self._solver = solver
        n = robot.get_dim_configuration_space()
        self._W, self._w = np.zeros((0, n)), np.zeros(0)
        self._A, self._b = np.zeros((0, n)), np.zeros(0)

    def set_damping(self, damping):
        """The damping d ≥ 0 of H = JᵀJ + d I (DQ Robotics' meaning: d is the lesson's λ²; d > 0 is needed
        when J has fewer rows than columns)."""
        self._damping = argcheck.check_nonnegative(damping, "damping", "d in H = J^T J + d I")

    def set_inequality_constraint(self, W, w):
        r"""The constraints :math:`W u \preceq w`: W (p, n), w (p,) (p = 0, or None, for none)."""
        self._W, self._w = check_constraints(W, w, self._robot.get_dim_configuration_space(), ("W", "w"))

    def set_equality_constraint(self, A, b):
        r"""The constraints :math:`A u = b`: A (p, n), b (p,) (p = 0, or None, for none)."""
        self._A, self._b = check_constraints(A, b, self._robot.get_dim_configuration_space(), ("A", "b"))

    def compute_objective_function_symmetric_matrix(self, J, task_error):
        r""":math:`H = J^TJ + d\,I` (n, n), d the damping set (DQ Robotics' form; d is the lesson's :math:`\lambda^2`).

        ``J`` (m, n) a float array, or a sympy Matrix (then H is one too).
        """
        if is_sympy(J, "MatrixBase"):
            return J.T * J + _exact(self._damping) * sympy.eye(J.shape[1])
        J = np.asarray(J, dtype=float)
        return J.T @ J + self._damping * np.eye(J.shape[1])

    def compute_objective_function_linear_component(self, J, task_error):
        r""":math:`f = \eta J^T\tilde y` (n,); a sympy Matrix (n, 1) when J or ỹ is one."""
        self._require_set()
        if is_sympy(J, "MatrixBase") or is_sympy(task_error, "MatrixBase"):
            return _exact(self._gain) * sympy.Matrix(J).T * sympy.Matrix(task_error)
        return self._gain * np.asarray(J, dtype=float).T @ np.asarray(task_error, dtype=float)

    def compute_setpoint_control_signal(self, q, task_reference):
        r"""The QP's solution u (n,) [rad/s or m/s] at ``q`` for the reference and the constraints set.

        Raises
        ------
        RuntimeError
            Before the objective or the gain is set.
        dqlesson.optimization.InfeasibleProblemError
            (a ValueError) When the constraints cannot all hold at this q: the message names the rows.
        ValueError
            For a reference of the wrong kind, or an H that is not positive definite (damping 0).
        """
        self._require_set()
        y_d = _check_reference(self._objective, task_reference)
        y, J = batch_task(self._objective, *robot_kinematics(self._robot, self._q(q)))
        error = y[0] - y_d
        H = self.compute_objective_function_symmetric_matrix(J[0], error)
        f = self.compute_objective_function_linear_component(J[0], error)
        W, w, A, b = (m if m.size else None for m in (self._W, self._w, self._A, self._b))
        u = np.asarray(self._solver.solve_quadratic_program(H, f, W, w, A, b), dtype=float)
        self._record(error)
        return u


# ---------------------------------------------------------------------- whole runs, batched
@functools.lru_cache(maxsize=None)
def _product_tensors():
    """T8 (8, 8, 8) with vec8(a b) = Σ_k a_k T8[k] vec8(b), and T4± (4, 4, 4) for H±4: the DQ algebra's
    own matrices (``hamiplus8``, ``hamiplus4``, ``haminus4``) of the basis elements, so that
    arrays of coefficients multiply exactly as DQs do."""
    basis8 = np.eye(8)
    T8 = np.stack([hamiplus8(DQ(e)) for e in basis8])
    T4p = np.stack([hamiplus4(DQ(e)) for e in basis8[:4, :4]])
    T4m = np.stack([haminus4(DQ(e)) for e in basis8[:4, :4]])
    return T8, T4p, T4m


def batch_product(a, b):
    """The product of dual quaternions given as coefficient arrays (..., 8)."""
    H = (a @ _product_tensors()[0].reshape(8, 64)).reshape(*a.shape[:-1], 8, 8)   # H+8(a)
    return (H @ b[..., None])[..., 0]


CONJ8 = np.diag(C8())             # vec8(x*) = C8 vec8(x), as a row to multiply by


def batch_translations(x):
    """The translations (..., 3) [m], t = 2 D P*, of unit poses given as coefficient arrays x (..., 8)."""
    primary = x * CONJ8                             # P*, its dual part then zeroed: x P* = 1 + ε D P*
    primary[..., 4:] = 0.0
    return 2 * batch_product(x, primary)[..., 5:8]


def _factor(shape, entries):
    out = np.zeros((*shape, 8))
    for index, value in entries.items():
        out[..., index] = value
    return out


def _batch_frames(dh, Q):
    """vec8 of x^0_0 = 1, x^0_1, …, x^0_n (B, n + 1, 8) at joint values Q (B, n): the prefix products of the DH
    links, each frame from the one before it."""
    theta, d, a, alpha, kind = dh
    prismatic = kind == JOINT_PRISMATIC
    theta = theta + np.where(prismatic, 0.0, Q)
    d = d + np.where(prismatic, Q, 0.0)
    shape = Q.shape
    links = batch_product(batch_product(batch_product(_factor(shape, {0: np.cos(theta / 2), 3: np.sin(theta / 2)}),
                           _factor(shape, {0: 1.0, 7: d / 2})),
                      _factor(shape, {0: 1.0, 5: a / 2})),
                 _factor(shape, {0: np.cos(alpha / 2), 1: np.sin(alpha / 2)}))
    frames = [_factor(shape[:1], {0: 1.0})]
    for j in range(shape[1]):
        frames.append(batch_product(frames[-1], links[:, j]))
    return np.stack(frames, axis=1)


def _joint_axes(dh, before):
    """vec8 of the joint axes z_j = x^0_{j-1} w_j (x^0_{j-1})^* (B, n, 8) from the frames before them (B, n, 8),
    w_j = k for a revolute joint and E k for a prismatic one."""
    n = before.shape[1]
    w = np.zeros((n, 8))
    w[np.arange(n), np.where(dh[4] == JOINT_PRISMATIC, 7, 3)] = 1.0
    return batch_product(batch_product(before, w), before * CONJ8)


#: The last few :func:`batch_kinematics` results of a single q, by the bytes of the table and of q: a control
#: step asks for the pose and Jacobian at one q twice (its constraint rows, then the controller).
_LAST_KINEMATICS = {}


def batch_kinematics(dh, Q, jacobian=True):
    """vec8 of the poses (B, 8) and the pose Jacobians (B, 8, n) at joint values Q (B, n), floats only
    (with ``jacobian=False``, the poses and None). Read-only arrays for a single q (they may be shared)."""
    key = (dh.tobytes(), dh.shape, Q.tobytes(), Q.dtype.str, Q.shape) if len(Q) == 1 else None
    x, J = _LAST_KINEMATICS.get(key, (None, None))
    if x is None or (jacobian and J is None):
        frames = _batch_frames(dh, Q)
        x = frames[:, -1]
        J = np.swapaxes(batch_product(_joint_axes(dh, frames[:, :-1]), x[:, None, :]) / 2, 1, 2) if jacobian else None
        if key is not None:
            for array in (x, J):
                if array is not None:
                    array.flags.writeable = False
            _LAST_KINEMATICS.pop(key, None)
            if len(_LAST_KINEMATICS) >= 4:
                _LAST_KINEMATICS.pop(next(iter(_LAST_KINEMATICS)))
            _LAST_KINEMATICS[key] = (x, J)
    return x, (J if jacobian else None)


def _batch_link_kinematics(dh, Q):
    """vec8 of every link end's pose x^0_i (B, n, 8) and its pose Jacobian (B, n, 8, n) at joint values Q (B, n),
    in one pass: column j of link i's is ½ z_j x^0_i for j ≤ i and zero after (as :func:`batch_kinematics` of the
    first i links, padded)."""
    frames = _batch_frames(dh, Q)
    x, n = frames[:, 1:], Q.shape[1]
    columns = batch_product(_joint_axes(dh, frames[:, :-1])[:, None, :, :], x[:, :, None, :]) / 2   # (B, i, j, 8)
    columns = np.where(np.tri(n, dtype=bool)[:, :, None], columns, 0.0)
    return x, np.swapaxes(columns, 2, 3)


def batch_task(objective, x, J):
    """Task variables (B, m) and their Jacobians (B, m, n) from poses (B, 8) and pose Jacobians (B, 8, n)."""
    if objective is ControlObjective.Pose:
        return x, J
    if objective is ControlObjective.Rotation:
        return x[:, :4], J[:, :4, :]
    _, T4p, T4m = _product_tensors()
    H_minus = np.einsum("...k,kij->...ij", x[:, :4] * CONJ8[:4], T4m)   # H-4(P*)
    H_plus = np.einsum("...k,kij->...ij", x[:, 4:], T4p)                 # H+4(D)
    t = 2 * np.einsum("...ij,...j->...i", H_minus, x[:, 4:])           # vec4(2 D P*)
    Jt = 2 * (H_minus @ J[:, 4:, :] + H_plus @ (CONJ8[:4, None] * J[:, :4, :]))
    return t, Jt


def _with_effector(robot, x, J):
    """Poses (..., 8) and their Jacobians (..., 8, n) of the last link with the robot's effector after it."""
    if robot._effector is None:
        return x, J
    return batch_product(x, np.asarray(robot._effector.vec8(), dtype=float)), haminus8(robot._effector) @ J


def _with_reference(robot, x, J):
    """Poses (..., 8) and their Jacobians (..., 8, n) in the robot's reference frame."""
    if robot._reference_frame is None:
        return x, J
    return batch_product(np.asarray(robot._reference_frame.vec8(), dtype=float), x), hamiplus8(robot._reference_frame) @ J


def robot_kinematics(robot, Q):
    """:func:`batch_kinematics` with the robot's reference frame and effector: poses (B, 8), Jacobians (B, 8, n)."""
    return _with_reference(robot, *_with_effector(robot, *batch_kinematics(robot._dh, Q)))


def link_end_translations(robot, Q):
    r"""The translation of every link's end, ``translation(robot.fkm(q, i))`` for i = 0 … n − 1, and its
    translation Jacobian, for B joint vectors at once (one pass over the links per q, not one per link).

    As :meth:`DQ_SerialManipulatorDH.fkm` with ``ith = i``: in the reference frame, the effector after the last
    link only; the Jacobian of link i's end is padded with zero columns (joints after link i do not move it).

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
        Numeric, n joints.
    Q : array (B, n), or (n,) for B = 1
        Joint values [rad or m].

    Returns
    -------
    t : array (B, n, 4)
        vec4 of each link end's translation (its first entry 0).
    Jt : array (B, n, 4, n)
        Jt[b, i] = ``translation_jacobian(robot.pose_jacobian(Q[b], i), robot.fkm(Q[b], i))``, padded to n columns.

    >>> t, Jt = link_end_translations(planar_robot_dh([1, 1]), [0.0, np.pi / 2])
    >>> t[0].round(12), Jt.shape
    (array([[0., 1., 0., 0.],
           [0., 1., 1., 0.]]), (1, 2, 4, 2))
    """
    robot = _check_robot(robot)
    Q = argcheck.check_batch(Q, robot.get_dim_configuration_space(), "Q", _Q_UNIT)
    (B, n), (x, J) = Q.shape, _batch_link_kinematics(robot._dh, Q)
    x[:, -1], J[:, -1] = _with_effector(robot, x[:, -1], J[:, -1])
    x, J = _with_reference(robot, x, J)
    t, Jt = batch_task(ControlObjective.Translation, x.reshape(B * n, 8), J.reshape(B * n, 8, n))
    return t.reshape(B, n, 4), Jt.reshape(B, n, 4, n)


def control_signal(objective, robot, Q, y_d, gain, damping):
    """The law at joint values Q (B, n): u = -gain J⁺_λ (y - y_d), (B, n), and the errors y - y_d, (B, m)."""
    y, J = batch_task(objective, *robot_kinematics(robot, Q))
    error = y - y_d
    rcond = max(J.shape[-2:]) * np.finfo(float).eps          # DQ Robotics' pinv cut-off, not numpy's 1e-15
    return -gain * np.einsum("bij,bj->bi", pseudo_inverse(J, damping, rcond=rcond), error), error


#: The arrays of the runs this module made, by id (held weakly): the homework checks refuse them as a
#: student's own run by their origin (:func:`made_by_a_run`), never by their values.
_RUN_ARRAYS = weakref.WeakValueDictionary()


def mark_as_run(*arrays):
    """Make :func:`made_by_a_run` know ``arrays`` (and the arrays that own their memory) as dqlesson's
    own: what a run's fields are (the runs' ``__post_init__`` calls it), and the norms of the homework's
    reference runs. Other values are skipped."""
    for value in arrays:
        while isinstance(value, np.ndarray):
            _RUN_ARRAYS[id(value)] = value
            value = value.base


def made_by_a_run(array) -> bool:
    """True when ``array`` is, or views, an array of a :class:`PseudoinverseRun` or a :class:`QPRun` (dqlesson's
    own run).

    >>> run = pseudoinverse_control_run(planar_robot_dh([1]), [0.1], vec4(0.5 * i_), ControlObjective.Translation,
    ...                                 gain=1.0, horizon=0.02)
    >>> made_by_a_run(run.q[1:]), made_by_a_run(run.q.copy())
    (True, False)
    """
    while isinstance(array, np.ndarray):
        if _RUN_ARRAYS.get(id(array)) is array:
            return True
        array = array.base
    return False


@dataclasses.dataclass(frozen=True, eq=False, kw_only=True)
class PseudoinverseRun:
    """A run (or B runs) of the pseudo-inverse controller over a fixed horizon.

    For one damping: ``time`` (N,) [s]; ``q`` (N, n) the joint values each step used; ``u`` (N, n)
    the control signals; ``error`` (N, m) the task errors ỹ = y(q) − y_d (m = 4, or 8 for the
    pose); ``error_norm`` and ``control_norm`` (N,) their Euclidean norms; ``q_final`` (n,) the
    joint values after the last step (q + τu). For B dampings every array but ``time`` has a
    leading axis B, and :meth:`run` gives run b alone.
    """

    time: np.ndarray
    q: np.ndarray
    u: np.ndarray
    error: np.ndarray
    error_norm: np.ndarray
    control_norm: np.ndarray
    q_final: np.ndarray
    objective: ControlObjective
    task_reference: np.ndarray
    gain: float
    damping: float | np.ndarray
    tau: float

    def __post_init__(self):
        mark_as_run(*vars(self).values())
        control_core.remember_run(self)

    @property
    def batched(self) -> bool:
        """True for B runs (dampings of shape (B,))."""
        return np.ndim(self.damping) == 1

    @property
    def size(self) -> int:
        """The number of runs B (1 for a single run)."""
        return len(self.damping) if self.batched else 1

    def run(self, b) -> "PseudoinverseRun":
        """Run ``b`` of a batch, as the single run with its damping returns it."""
        b = argcheck.check_count(b, "run index", -self.size, self.size - 1) % self.size
        if not self.batched:
            return self
        pick = {name: getattr(self, name)[b] for name in ("q", "u", "error", "error_norm", "control_norm",
                                                           "q_final")}
        return dataclasses.replace(self, **pick, damping=float(self.damping[b]))


def _steps(tau, horizon):
    """The number of steps of the lessons' loop ``for time in 0, tau, ..., horizon``."""
    return lessons.part1.sample_count(horizon, tau)


def _check_run(robot, q0, task_reference, objective):
    """A run's robot, objective, start and reference checked: ``(robot, objective, n, q0 array, y_d)``
    (the robot as dqlesson's, see :func:`_check_robot`)."""
    robot = _check_robot(robot)
    objective = _check_objective(objective)
    n = robot.get_dim_configuration_space()
    return robot, objective, n, np.array(argcheck.check_vector(q0, n, "q0", _Q_UNIT)), _check_reference(objective, task_reference)


def pseudoinverse_control_run(robot, q0, task_reference, objective, *, gain, damping=0.0, tau=lessons.part2.TAU,
                              horizon=lessons.part2.HORIZON):
    r"""The lessons' control loop: for each time 0, τ, …, T: u = −η J⁺_λ ỹ(q); q ← q + τu.

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
        With a numeric DH table (n joints).
    q0 : sequence of n floats
        The initial joint values [rad or m].
    task_reference : array (4,) or (8,), or a DQ
        ``vec4(t_d)``, ``vec4(r_d)`` or ``vec8(x_d)``, as the objective asks.
    objective : ControlObjective
    gain : float
        η > 0 [1/s].
    damping : float or array (B,)
        λ ≥ 0; an array runs B controllers at once (one per damping).
    tau : float
        The time step τ > 0 [s].
    horizon : float
        T ≥ 0 [s]; there are N = ⌊T/τ⌋ + 1 steps (101 for τ = 0.01 s, T = 1 s).

    Returns
    -------
    PseudoinverseRun

    Raises
    ------
    TypeError, ValueError
        For an argument of the wrong type, shape or range (the message names it), or a run whose record would
        pass ``dqlesson.control_core.MEMORY_LIMIT``.
    FloatingPointError
        If the joint values overflow (a diverging loop).

    Warns
    -----
    dqlesson.control_core.StabilityWarning
        For gain · τ ≥ 2 (:func:`dqlesson.control_core.warn_unstable`).

    >>> run = pseudoinverse_control_run(planar_robot_dh([1, 1, 1]), [-0.4, 1.71, 0.85],
    ...                                 vec4(1.25 * i_ + 1.25 * j_), ControlObjective.Translation, gain=5.0)
    >>> len(run.time), translation(planar_robot_dh([1, 1, 1]).fkm(run.q_final)).vec3().round(4)
    (101, array([1.2465, 1.2509, 0.    ]))
    """
    robot, objective, n, q0, y_d = _check_run(robot, q0, task_reference, objective)
    gain = argcheck.check_positive(gain, "gain", "the controller gain eta in 1/s")
    tau = argcheck.check_positive(tau, "tau", "the time step in s")
    horizon = argcheck.check_nonnegative(horizon, "horizon", "the final time T in s")
    batched = np.ndim(damping) == 1
    dampings = argcheck.check_batch(damping, None, "damping", " (lambda of the damped pseudo-inverse)", low=0.0,
                                    allow_equal=True)
    steps = _steps(tau, horizon)
    B = len(dampings)
    runs = f"{B} runs" if B > 1 else "a run"
    control_core.check_record(8 * steps * B * (2 * n + y_d.size + 2),  # q, u, the error, its norm and ‖u‖
                            f"horizon / tau = {horizon:g} / {tau:g} gives {steps} steps: {runs} of a {n}-joint robot "
                            "over them", "use a shorter horizon, a longer tau or fewer runs")
    if gain * tau >= 2:  # e <- (I - η τ J J⁺) e, and J J⁺ has eigenvalues in [0, 1]
        control_core.warn_unstable("ητ", gain * tau, "where J J⁺ has eigenvalues in [0, 1] (e ← (I − ητ J J⁺) e)", 2.0)
    q = np.tile(q0, (B, 1))
    qs, us, errors = (np.empty((B, steps, size)) for size in (n, n, y_d.size))
    for k in range(steps):
        u, error = control_signal(objective, robot, q, y_d, gain, dampings)
        qs[:, k], us[:, k], errors[:, k] = q, u, error
        with np.errstate(over="ignore", invalid="ignore"):  # a diverging run is reported below
            q = q + tau * u
        if not np.all(np.isfinite(q)):
            raise FloatingPointError(f"the run left the floats at step {k} (t = {k * tau:g} s): q is no longer "
                                     f"finite (gain = {gain:g}, tau = {tau:g}, damping = {damping!r})")
    result = dict(q=qs, u=us, error=errors, error_norm=np.linalg.norm(errors, axis=-1),
                  control_norm=np.linalg.norm(us, axis=-1), q_final=q)
    if not batched:
        result = {name: value[0] for name, value in result.items()}
    return PseudoinverseRun(time=np.arange(steps) * tau, **result, objective=objective, task_reference=y_d,
                            gain=gain, damping=dampings if batched else float(dampings[0]), tau=tau)


# ---------------------------------------------------------------------- lesson 8: constrained runs
def joint_limit_constraint(q, q_lower, q_upper, eta=1.0):
    r"""Lesson 8's joint limits as velocity constraints :math:`W_{JL}\,u \preceq w_{JL}` at ``q``.

    :math:`W_{JL} = [-I; I]` (2n, n) and :math:`w_{JL} = [-\eta_{JL}(q^- - q);\ \eta_{JL}(q^+ - q)]` (2n,):
    each joint may approach a limit at most at the rate η_JL times its distance to it.

    Parameters
    ----------
    q, q_lower, q_upper : sequence of n floats
        The joint values and their limits [rad or m], q_lower < q_upper.
    eta : float
        η_JL > 0 [1/s] (the lesson's 1).

    Returns
    -------
    W : array (2n, n)
    w : array (2n,)

    Raises
    ------
    ValueError
        For limits with q_lower ≥ q_upper, or a q outside them (the QP would push it back at the rate η_JL,
        but a run must start inside: the message names the joint and its range).

    >>> W, w = joint_limit_constraint([0.0, 0.1], [-0.5, -0.5], [0.5, 0.5])
    >>> W
    array([[-1., -0.],
           [-0., -1.],
           [ 1.,  0.],
           [ 0.,  1.]])
    >>> w
    array([0.5, 0.6, 0.5, 0.4])
    """
    q = np.array(argcheck.check_vector(q, np.size(q), "q", _Q_UNIT))
    n = q.size
    lower = np.array(argcheck.check_vector(q_lower, n, "q_lower", _Q_UNIT))
    upper = np.array(argcheck.check_vector(q_upper, n, "q_upper", _Q_UNIT))
    eta = argcheck.check_positive(eta, "eta", "eta_JL, the joint limits' gain in 1/s")
    for i in range(n):
        if not lower[i] < upper[i]:
            raise ValueError(f"joint {i + 1}'s limits must satisfy q_lower < q_upper, got [{lower[i]:g}, {upper[i]:g}]")
        if not lower[i] - 1e-12 <= q[i] <= upper[i] + 1e-12:
            raise ValueError(f"q[{i}] = {q[i]:.6g} is outside joint {i + 1}'s limits [{lower[i]:.6g}, {upper[i]:.6g}]: "
                             f"start inside them")
    return np.vstack([-np.eye(n), np.eye(n)]), np.concatenate([-eta * (lower - q), eta * (upper - q)])


@dataclasses.dataclass(frozen=True, eq=False, kw_only=True)
class QPRun:
    """A run of :class:`DQ_ClassicQPController` under constraints that may change with q.

    ``time`` (N,) [s]; ``q`` (N, n) the joint values each step used; ``u`` (N, n) the QP's solutions;
    ``error`` (N, m) the task errors ỹ; ``error_norm`` (N,); ``margin`` (N, p) the constraints'
    w − W u at each step (0 where a row is active, p = 0 without constraints); ``q_final`` (n,).
    """

    time: np.ndarray
    q: np.ndarray
    u: np.ndarray
    error: np.ndarray
    error_norm: np.ndarray
    margin: np.ndarray
    q_final: np.ndarray
    objective: ControlObjective
    task_reference: np.ndarray
    gain: float
    damping: float
    tau: float

    __post_init__ = PseudoinverseRun.__post_init__      # its arrays known by origin (made_by_a_run)

    def active(self, k, tolerance=1e-8):
        """The rows (0-based) active at step ``k``: margin w − W u within ``tolerance`` (scaled) of 0."""
        k = argcheck.check_count(k, "k (the step)", -len(self.time), len(self.time) - 1)
        return np.flatnonzero(self.margin[k] <= tolerance * np.maximum(1.0, np.abs(self.margin[k])))


def qp_control_run(robot, q0, task_reference, objective=ControlObjective.Translation, *, gain, damping,
                   constraints=None, tau=0.01, horizon=4.0, solver=None, progress=None):
    r"""Lesson 8's loop: for each time 0, τ, …, T: (W, w) = constraints(q); u = the QP's solution; q ← q + τu.

    Parameters
    ----------
    robot : DQ_SerialManipulatorDH
        Numeric, n joints (its effector and reference frame count).
    q0 : sequence of n floats
        The start [rad or m]; it must satisfy every constraint (w ≥ 0 at u = 0).
    task_reference : array (4,) or (8,), or a DQ
        As for :meth:`DQ_ClassicQPController.compute_setpoint_control_signal`.
    objective : ControlObjective
    gain, damping : float
        η > 0 [1/s] and the damping d > 0 of H = JᵀJ + d I (:meth:`DQ_ClassicQPController.set_damping`:
        DQ Robotics' meaning, the lesson's λ²).
    constraints : callable, optional
        ``constraints(q) -> (W (p, n), w (p,))``, called at every step (p fixed over the run); None: none.
    tau, horizon : float
        τ > 0 and T ≥ 0 [s]: N = ⌊T/τ⌋ + 1 steps (401 for the lesson's τ = 0.01 s, T = 4 s).
    solver : optional
        A QP solver (default a new :class:`DQ_QuadprogSolver`).
    progress : callable, optional
        ``progress(done, total)``, called after each step with the steps done so far and N (a panel's progress
        bar); None: not called.

    Returns
    -------
    QPRun

    Raises
    ------
    ValueError
        For a bad argument, a start outside a constraint (the rows named), or a step whose constraints
        cannot all hold (:class:`dqlesson.optimization.InfeasibleProblemError`, with the step and time).

    >>> robot = planar_robot_dh([1.0] * 7)
    >>> limits = np.full(7, np.pi / 8)
    >>> run = qp_control_run(robot, np.zeros(7), vec4(7 * j_), gain=10.0, damping=1.0,
    ...                      constraints=lambda q: joint_limit_constraint(q, -limits, limits))
    >>> len(run.time), bool(np.abs(run.q).max() < np.pi / 8)
    (401, True)
    """
    robot, objective, n, q, y_d = _check_run(robot, q0, task_reference, objective)
    tau = argcheck.check_positive(tau, "tau", "the time step in s")
    horizon = argcheck.check_nonnegative(horizon, "horizon", "the final time T in s")
    if constraints is not None and not callable(constraints):
        raise TypeError(f"constraints must be a function q -> (W, w), or None, got {constraints!r}")
    if progress is not None and not callable(progress):
        raise TypeError(f"progress must be a function (done, total) -> None, or None, got {progress!r}")
    controller = DQ_ClassicQPController(robot, DQ_QuadprogSolver() if solver is None else solver)
    controller.set_control_objective(objective)
    controller.set_gain(gain)
    controller.set_damping(argcheck.check_positive(damping, "damping", "d > 0 in H = J^T J + d I"))
    steps = _steps(tau, horizon)
    control_core.check_record(8 * steps * (3 * n + y_d.size + 2 * n + 1),
                            f"horizon / tau = {horizon:g} / {tau:g} gives {steps} steps: a QP run of a {n}-joint robot "
                            "over them", "use a shorter horizon or a longer tau")
    qs, us, errors, margins = [], [], [], []
    for k in range(steps):
        W, w = (np.zeros((0, n)), np.zeros(0)) if constraints is None else \
            check_constraints(*constraints(q), n, ("W", "w"))
        if margins and w.size != margins[0].size:
            raise ValueError(f"constraints(q) gave {w.size} rows at step {k}, {margins[0].size} at step 0: keep p fixed")
        if k == 0 and np.any(w < -1e-12):
            bad = ", ".join(f"{i} (w = {w[i]:.4g})" for i in np.flatnonzero(w < -1e-12)[:8])
            raise ValueError(f"q0 is outside the constraints: row(s) {bad} have w < 0, so even u = 0 breaks them; "
                             "start inside every constraint (within the joint limits, on the robot's side of every "
                             "wall, inside every safe zone)")
        controller.set_inequality_constraint(W, w)
        try:
            u = controller.compute_setpoint_control_signal(q, y_d)
        except InfeasibleProblemError as error:
            raise InfeasibleProblemError(f"step {k} (t = {k * tau:g} s, q = {np.round(q, 6).tolist()}): {error}",
                                         error.rows, error.equality_rows) from None
        qs.append(q), us.append(u), errors.append(controller.get_last_error_signal()), margins.append(w - W @ u)
        q = q + tau * u
        if progress is not None:
            progress(k + 1, steps)
    errors = np.array(errors)
    return QPRun(time=np.arange(steps) * tau, q=np.array(qs), u=np.array(us), error=errors,
                 error_norm=np.linalg.norm(errors, axis=1), margin=np.array(margins).reshape(steps, -1), q_final=q,
                 objective=objective, task_reference=y_d, gain=controller.get_gain(), damping=controller.get_damping(),
                 tau=tau)
