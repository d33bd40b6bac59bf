r"""DQ Robotics' static kinematics and geometry: ``DQ_Kinematics`` and ``DQ_Geometry``, for floats and sympy.

Lesson 8's vector-field inequalities need the signed distance d (or the squared distance D)
between a robot's entity and one in the workspace, and its distance Jacobian (1, n) with
:math:`\dot d = J_d\,\dot q`. The robot's entities come from its pose
:math:`\underline x = r + \tfrac12\varepsilon\,t\,r` and the pose Jacobian :math:`J_{\underline x}` (8, n):

* a point: the translation t, with :math:`J_t` (:meth:`DQ_Kinematics.translation_jacobian`, 4×n);
* a line through t with direction :math:`l_v` in the effector frame:
  :math:`\underline l = l + \varepsilon\,(t\times l)`, :math:`l = r\,l_v\,r^*`, with the line
  Jacobian :math:`J_{\underline l} = [J_l; J_m]` (8, n, :meth:`DQ_Kinematics.line_jacobian`);
* a plane through t with normal :math:`n_v` in the effector frame:
  :math:`\underline\pi = n + \varepsilon\,\langle t, n\rangle`, :math:`n = r\,n_v\,r^*`, with the
  plane Jacobian :math:`J_{\underline\pi} = [J_n; J_{d_\pi}; 0]` (8, n, :meth:`DQ_Kinematics.plane_jacobian`).

The workspace's entities are DQs: a point p (pure quaternion), a Plücker line
:math:`\underline l_z = l_z + \varepsilon m_z` (unit direction, :math:`m_z = p_z\times l_z`), a
plane :math:`\underline\pi = n_\pi + \varepsilon d_\pi` (unit normal, real dual part: the plane
:math:`\langle x, n_\pi\rangle = d_\pi`). Each is checked: a plane that is not one says why.

The numbers are DQ Robotics' (``dqrobotics`` wheel, ``tests/test_geometry.py``) to 1e-10, with
one departure: for parallel lines DQ Robotics' ``line_to_line_squared_distance`` divides by
zero (``inf``); here it is the parallel lines' squared distance :math:`\|m - m_z\|^2` (same
direction; :math:`\|m + m_z\|^2` for opposite ones), and the Jacobian refuses parallel lines.

>>> from dqlesson.dq import i_, j_, k_, E_, cross
>>> p, plane = 3 * j_, -j_ + E_ * (-2)                 # the point y = 3 and the plane y = 2, normal -j
>>> DQ_Geometry.point_to_plane_distance(p, plane)       # signed: negative beyond the plane
-1.0
>>> DQ_Geometry.point_to_line_squared_distance(i_ + 2 * j_, k_ + E_ * 0)   # the z axis
5.0

A distance Jacobian, from a translation Jacobian (4, n):

>>> Jt = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])     # t moves along x, then y
>>> DQ_Kinematics.point_to_plane_distance_jacobian(Jt, 3 * j_, plane)
array([[ 0., -1.]])
"""
from __future__ import annotations

import math

import numpy as np

from . import argcheck, symbolic
from .symbolic import is_sympy, sympy
from .dq import DQ, DQ_threshold, C4, as_dq, conj, cross, crossmatrix4, dot, haminus4, hamiplus4
from .dq import translation, vec4, vec8

__all__ = ["DQ_Kinematics", "DQ_Geometry", "translation_jacobian", "rotation_jacobian", "check_point", "check_line",
           "check_plane", "check_direction"]


# ---------------------------------------------------------------------- reading the arguments
def _is_symbolic_matrix(m) -> bool:
    if is_sympy(m, "MatrixBase"):
        return any(isinstance(v, sympy.Basic) and v.free_symbols for v in m)
    array = np.asarray(m, dtype=object) if not isinstance(m, np.ndarray) else m
    return array.dtype == object and any(symbolic.is_symbolic(v) for v in array.ravel())


def _matrix(m, rows, name, what, symbolic_=None):
    """``m`` as a float array (rows, n), or a sympy Matrix when it (or ``symbolic_``) is symbolic."""
    sym = _is_symbolic_matrix(m) if symbolic_ is None else (symbolic_ or _is_symbolic_matrix(m))
    if sym or is_sympy(m, "MatrixBase"):
        matrix = sympy.Matrix(m)
        shape = matrix.shape
    else:
        matrix = argcheck.check_real_array(m, name, "")
        shape = matrix.shape
    if len(shape) != 2 or shape[0] != rows or shape[1] < 1:
        raise ValueError(f"{name} must be {what}, shape ({rows}, n) with n >= 1 joints, got shape {shape}")
    if not is_sympy(matrix, "MatrixBase"):
        if not np.all(np.isfinite(matrix)):
            raise ValueError(f"{name} must be finite (no NaN or infinity), got {m!r}")
        return (sympy.Matrix(matrix) if sym else matrix), sym
    return matrix, True


def _dq_argument(x, name, what):
    """(the DQ, its eight coefficients as a tuple of floats — None when symbolic).

    Checked in plain Python on the coefficients the DQ holds: a check runs at every step of a loop, where
    numpy's reductions over eight numbers would cost more than the operation checked.
    """
    value = as_dq(x)
    if value is None:
        raise TypeError(f"{name} must be {what} (a DQ), got {x!r}")
    q = value._q
    if value.is_symbolic:
        return value, None
    if not all(math.isfinite(c) for c in q):
        raise ValueError(f"{name} must be {what} with finite coefficients (no NaN or infinity), got {value!r}")
    return value, q


def _point(p, name):
    p, q = _dq_argument(p, name, "a point, a pure quaternion x*i_ + y*j_ + z*k_")
    if q is not None and (abs(q[0]) >= DQ_threshold or any(abs(c) >= DQ_threshold for c in q[4:])):
        raise ValueError(f"{name} must be a point, a pure quaternion x*i_ + y*j_ + z*k_ (real part and dual part 0), "
                         f"got {p!r}")
    return p, q


def check_point(p, name="point") -> DQ:
    r"""``p`` as a point: a pure quaternion :math:`x\hat\imath + y\hat\jmath + z\hat k` (a DQ), else a clear error."""
    return _point(p, name)[0]


def check_direction(v, name="direction") -> DQ:
    r"""``v`` as a unit pure quaternion (a line's direction, a plane's normal), else a clear error."""
    v, q = _point(v, name)
    if q is not None and abs(math.hypot(*q[1:4]) - 1) >= DQ_threshold:
        raise ValueError(f"{name} must be a unit pure quaternion (norm 1 within {DQ_threshold:g}), got {v!r} of norm "
                         f"{math.hypot(*q[1:4])!r}: normalize it")
    return v


def check_line(line, name="line") -> DQ:
    r"""``line`` as a Plücker line :math:`l + \varepsilon m` (pure, unit: ‖l‖ = 1, ⟨l, m⟩ = 0), else a clear error."""
    line, q = _dq_argument(line, name, "a Plücker line l + E_*m")
    if q is None:
        return line
    if abs(q[0]) >= DQ_threshold or abs(q[4]) >= DQ_threshold:
        raise ValueError(f"{name} must be a Plücker line l + E_*m (pure: real parts 0), got {line!r}")
    gap_norm, gap_dot = abs(math.hypot(*q[:4]) - 1), abs(sum(a * b for a, b in zip(q[:4], q[4:])))
    if gap_norm >= DQ_threshold or gap_dot >= DQ_threshold:
        raise ValueError(f"{name} must be a Plücker line l + E_*(p x l) with a unit direction l (|l| - 1 = {gap_norm:.3g}) "
                         f"and a moment m perpendicular to it (<l, m> = {gap_dot:.3g}), both within {DQ_threshold:g}; "
                         f"got {line!r}")
    return line


def _plane(plane, name):
    plane, q = _dq_argument(plane, name, "a plane n + E_*d")
    if q is None:
        return plane, q
    if abs(q[0]) >= DQ_threshold or any(abs(c) >= DQ_threshold for c in q[5:]):
        raise ValueError(f"{name} must be a plane n + E_*d: a pure unit normal n (real part 0) and a real number d "
                         f"(dual part without i, j, k), got {plane!r}")
    length = math.hypot(*q[1:4])
    if abs(length - 1) >= DQ_threshold:
        raise ValueError(f"{name} must be a plane n + E_*d with a unit normal n; |n| = {length!r} (within "
                         f"{DQ_threshold:g} of 1 needed): divide n and d by |n|")
    return plane, q


def check_plane(plane, name="plane") -> DQ:
    r"""``plane`` as a plane :math:`n_\pi + \varepsilon d_\pi` (unit pure normal, real dual part), else a clear error."""
    return _plane(plane, name)[0]


def _column(x, sym):
    v = vec4(x)
    return sympy.Matrix(v) if sym else np.asarray(v, dtype=float).reshape(4, 1)


def _m(matrix, sym):
    return sympy.Matrix(matrix) if sym else matrix


def _vstack(sym, *blocks):
    return sympy.Matrix.vstack(*blocks) if sym else np.vstack(blocks)


def _finish(matrix, sym):
    return matrix.applyfunc(symbolic.combine_angles) if sym else matrix


def _any_symbolic(*xs):
    return any(isinstance(x, DQ) and x.is_symbolic for x in xs)


# ---------------------------------------------------------------------- Jacobians of the pose's parts
def rotation_jacobian(pose_jacobian):
    r"""The rotation Jacobian :math:`J_r`, the top four rows of the pose Jacobian (4, n).

    :math:`\mathrm{vec}_4(\dot{r}) = J_r\dot q`, rows 1, î, ĵ, k̂.

    >>> rotation_jacobian(np.arange(16.0).reshape(8, 2))
    array([[0., 1.],
           [2., 3.],
           [4., 5.],
           [6., 7.]])
    """
    J, _ = _matrix(pose_jacobian, 8, "pose_jacobian", "an 8×n pose Jacobian (rows vec8: 1, i, j, k, E, Ei, Ej, Ek)")
    return J[:4, :]


def translation_jacobian(pose_jacobian, x):
    r"""The translation Jacobian :math:`J_t = 2\big[\overset{-}{H}_4(P(\underline x)^*)J_D + \overset{+}{H}_4(D(\underline x))C_4J_P\big]`, shape (4, n).

    From :math:`t = 2D(\underline x)P(\underline x)^*`, with :math:`J_P`, :math:`J_D` the top and
    bottom four rows of the pose Jacobian. Rows 1, î, ĵ, k̂ (the first is always zero).

    Parameters
    ----------
    pose_jacobian : array (8, n)
        The pose Jacobian at the same joint values (``DQ_SerialManipulatorDH.pose_jacobian``).
    x : DQ
        The pose there (``DQ_SerialManipulatorDH.fkm``).

    Returns
    -------
    array (4, n)
        A sympy Matrix when either argument is symbolic.
    """
    if as_dq(x) is None:
        raise TypeError(f"x must be the pose (a DQ) at which pose_jacobian was computed, got {x!r}")
    x = as_dq(x)
    J, sym = _matrix(pose_jacobian, 8, "pose_jacobian", "an 8×n pose Jacobian (rows vec8: 1, i, j, k, E, Ei, Ej, Ek)",
                     x.is_symbolic)
    H_minus, H_plus = haminus4(conj(x.P())), hamiplus4(x.D())
    if sym:
        H_minus, H_plus = sympy.Matrix(H_minus), sympy.Matrix(H_plus)
        C = sympy.Matrix(C4().astype(int))  # exact: no 1.0 in the expressions
        return (2 * (H_minus * J[4:, :] + H_plus * C * J[:4, :])).applyfunc(symbolic.combine_angles)
    return 2 * (H_minus @ J[4:, :] + H_plus @ C4() @ J[:4, :])


def _rotated_direction_jacobian(Jr, r, v, sym):
    r"""The Jacobian (4, n) of :math:`r\,v\,r^*` for a fixed v: :math:`[\overset{-}{H}_4(v r^*) + \overset{+}{H}_4(r v) C_4] J_r`."""
    H = _m(haminus4(v * conj(r)), sym) + _m(hamiplus4(r * v), sym) @ _m(C4(), sym)
    return H @ Jr


# ---------------------------------------------------------------------- DQ_Kinematics
#: The wheel's static names of DQ_Kinematics and DQ_Geometry (dqrobotics 23.4), for the error a missing one gets.
_WHEEL_KINEMATICS_NAMES = frozenset(
    "distance_jacobian distance_jacobian_derivative line_jacobian line_jacobian_derivative "
    "line_segment_to_line_segment_distance_jacobian line_to_line_angle_jacobian line_to_line_angle_residual "
    "line_to_line_distance_jacobian line_to_line_residual line_to_point_distance_jacobian line_to_point_residual "
    "plane_jacobian plane_jacobian_derivative plane_to_point_distance_jacobian plane_to_point_residual "
    "point_to_line_distance_jacobian point_to_line_residual point_to_plane_distance_jacobian point_to_plane_residual "
    "point_to_point_distance_jacobian point_to_point_residual rotation_jacobian rotation_jacobian_derivative "
    "translation_jacobian translation_jacobian_derivative".split())
_WHEEL_GEOMETRY_NAMES = frozenset(
    "closest_points_between_line_segments closest_points_between_lines is_line_segment "
    "line_segment_to_line_segment_squared_distance line_to_line_angle line_to_line_squared_distance "
    "point_projected_in_line point_to_line_squared_distance point_to_plane_distance "
    "point_to_point_squared_distance".split())


class _StaticSubset(type):
    """The metaclass of DQ_Kinematics and DQ_Geometry: a static name they lack says whether DQ Robotics has it
    (and where) and which subset dqlesson implements, instead of a bare AttributeError."""

    def __getattr__(cls, name):
        # the class's own _wheel (names, module); a subclass (the robot) has none: its instances say it themselves
        wheel, module = cls.__dict__.get("_wheel", (None, None))
        if wheel is None:
            raise AttributeError(f"type object {cls.__name__!r} has no attribute {name!r}")
        implemented = {n for n in dir(cls) if not n.startswith("_")}
        raise argcheck.missing_name(cls.__name__, name, implemented, wheel, f"from {module} import {cls.__name__}",
                                    kind="class")


class DQ_Kinematics(metaclass=_StaticSubset):
    r"""DQ Robotics' static Jacobians (``DQ_Kinematics.translation_jacobian(J, x)`` and the rest).

    Every method is static and takes matrices and DQs: floats give numpy arrays, sympy
    expressions give sympy Matrices. Distance Jacobians are rows, shape (1, n).

    Implemented (the subset lessons 6–8 use): ``translation_jacobian``, ``rotation_jacobian``,
    ``line_jacobian``, ``plane_jacobian``, ``point_to_point_distance_jacobian``,
    ``point_to_line_distance_jacobian``, ``line_to_point_distance_jacobian``,
    ``line_to_line_distance_jacobian``, ``point_to_plane_distance_jacobian``,
    ``plane_to_point_distance_jacobian``. Not implemented (use the ``dqrobotics`` wheel): the
    ``*_derivative`` Jacobians, ``distance_jacobian``, the ``*_residual`` terms (moving workspace
    entities), ``line_to_line_angle_jacobian``, ``line_segment_to_line_segment_distance_jacobian``.
    """

    _wheel = (_WHEEL_KINEMATICS_NAMES, "dqrobotics.robot_modeling")
    translation_jacobian = staticmethod(translation_jacobian)
    rotation_jacobian = staticmethod(rotation_jacobian)

    @staticmethod
    def line_jacobian(pose_jacobian, x, line_direction):
        r"""The line Jacobian :math:`J_{\underline l} = [J_l; J_m]` (8, n) of the line through the effector.

        The line :math:`l + \varepsilon m`, :math:`l = r\,l_v\,r^*`, :math:`m = t\times l`:
        :math:`J_l = [\overset{-}{H}_4(l_v r^*) + \overset{+}{H}_4(r l_v) C_4] J_r` and
        :math:`J_m = \overline S(l)^T J_t + \overline S(t) J_l`.

        Parameters
        ----------
        pose_jacobian : array (8, n)
        x : DQ
            The pose (unit).
        line_direction : DQ
            :math:`l_v`, a unit pure quaternion in the effector's frame (e.g. ``k_``).

        Returns
        -------
        array (8, n)
        """
        v = check_direction(line_direction, "line_direction")
        x = _dq_argument(x, "x", "the pose")[0]
        Jx, sym = _matrix(pose_jacobian, 8, "pose_jacobian", "an 8×n pose Jacobian", _any_symbolic(x, v))
        r, t = x.P(), translation(x)
        Jt, Jr = translation_jacobian(Jx, x), Jx[:4, :]
        Jl = _rotated_direction_jacobian(Jr, r, v, sym)
        l = r * v * conj(r)
        Jm = _m(crossmatrix4(l), sym).T @ _m(Jt, sym) + _m(crossmatrix4(t), sym) @ Jl
        return _finish(_vstack(sym, Jl, Jm), sym)

    @staticmethod
    def plane_jacobian(pose_jacobian, x, plane_normal):
        r"""The plane Jacobian :math:`J_{\underline\pi} = [J_n; J_{d_\pi}; 0_{3\times n}]` (8, n) of the plane through the effector.

        The plane :math:`n + \varepsilon d_\pi`, :math:`n = r\,n_v\,r^*`, :math:`d_\pi = \langle t, n\rangle`:
        :math:`J_n = [\overset{-}{H}_4(n_v r^*) + \overset{+}{H}_4(r n_v) C_4] J_r` and
        :math:`J_{d_\pi} = \mathrm{vec}_4(n)^T J_t + \mathrm{vec}_4(t)^T J_n` (one row).

        Parameters
        ----------
        pose_jacobian : array (8, n)
        x : DQ
            The pose (unit).
        plane_normal : DQ
            :math:`n_v`, a unit pure quaternion in the effector's frame.

        Returns
        -------
        array (8, n)
        """
        v = check_direction(plane_normal, "plane_normal")
        x = _dq_argument(x, "x", "the pose")[0]
        Jx, sym = _matrix(pose_jacobian, 8, "pose_jacobian", "an 8×n pose Jacobian", _any_symbolic(x, v))
        r, t = x.P(), translation(x)
        Jt, Jr = _m(translation_jacobian(Jx, x), sym), Jx[:4, :]
        Jn = _rotated_direction_jacobian(Jr, r, v, sym)
        n_ = r * v * conj(r)
        Jd = _column(n_, sym).T @ Jt + _column(t, sym).T @ Jn
        zeros = sympy.zeros(3, Jx.shape[1]) if sym else np.zeros((3, Jx.shape[1]))
        return _finish(_vstack(sym, Jn, Jd, zeros), sym)

    @staticmethod
    def point_to_point_distance_jacobian(translation_jacobian, robot_point, workspace_point):
        r""":math:`J = 2\,\mathrm{vec}_4(t - p)^T J_t` (1, n), the Jacobian of :math:`D = \|t - p\|^2`.

        Parameters
        ----------
        translation_jacobian : array (4, n)
        robot_point : DQ
            t, the robot's point (pure quaternion).
        workspace_point : DQ
            p (pure quaternion).
        """
        t, p = check_point(robot_point, "robot_point"), check_point(workspace_point, "workspace_point")
        Jt, sym = _matrix(translation_jacobian, 4, "translation_jacobian", "a 4×n translation Jacobian",
                          _any_symbolic(t, p))
        return _finish(2 * _column(t - p, sym).T @ Jt, sym)

    @staticmethod
    def point_to_line_distance_jacobian(translation_jacobian, robot_point, workspace_line):
        r""":math:`J = 2\,\mathrm{vec}_4(t\times l - m)^T\,\overline S(l)^T J_t` (1, n), of :math:`D = \|t\times l - m\|^2`.

        Parameters
        ----------
        translation_jacobian : array (4, n)
        robot_point : DQ
            t (pure quaternion).
        workspace_line : DQ
            :math:`l + \varepsilon m` (Plücker line).
        """
        t, line = check_point(robot_point, "robot_point"), check_line(workspace_line, "workspace_line")
        Jt, sym = _matrix(translation_jacobian, 4, "translation_jacobian", "a 4×n translation Jacobian",
                          _any_symbolic(t, line))
        l, m = line.P(), line.D()
        return _finish(2 * _column(cross(t, l) - m, sym).T @ _m(crossmatrix4(l), sym).T @ Jt, sym)

    @staticmethod
    def line_to_point_distance_jacobian(line_jacobian, robot_line, workspace_point):
        r""":math:`J = 2\,\mathrm{vec}_4(p\times l - m)^T\,(\overline S(p) J_l - J_m)` (1, n), of :math:`D = \|p\times l - m\|^2`.

        Parameters
        ----------
        line_jacobian : array (8, n)
            :meth:`line_jacobian` of the robot's line.
        robot_line : DQ
            :math:`l + \varepsilon m`, the robot's line.
        workspace_point : DQ
            p (pure quaternion).
        """
        line, p = check_line(robot_line, "robot_line"), check_point(workspace_point, "workspace_point")
        J, sym = _matrix(line_jacobian, 8, "line_jacobian", "an 8×n line Jacobian", _any_symbolic(line, p))
        l, m = line.P(), line.D()
        return _finish(2 * _column(cross(p, l) - m, sym).T @ (_m(crossmatrix4(p), sym) @ J[:4, :] - J[4:, :]), sym)

    @staticmethod
    def line_to_line_distance_jacobian(line_jacobian, robot_line, workspace_line):
        r"""The Jacobian (1, n) of the squared distance D between two lines that are not parallel.

        With :math:`c = P(\underline l\times\underline l_z)` (:math:`\|c\| = \sin\phi`) and
        :math:`s = D(\underline l\cdot\underline l_z)` (:math:`= -d\sin\phi`),
        :math:`D = s^2/\|c\|^2` (:func:`DQ_Geometry.line_to_line_squared_distance`) and
        :math:`J = \big(2 s\,J_s\,\|c\|^2 - s^2\,2\,\mathrm{vec}_4(c)^T J_c\big)/\|c\|^4`, where
        :math:`J_s`, :math:`J_c` follow from the products' matrices and the line Jacobian.

        Raises
        ------
        ValueError
            For parallel lines (D is not differentiable in this form there; DQ Robotics divides by zero).
        """
        line, lz = check_line(robot_line, "robot_line"), check_line(workspace_line, "workspace_line")
        J, sym = _matrix(line_jacobian, 8, "line_jacobian", "an 8×n line Jacobian", _any_symbolic(line, lz))
        l, m, l_z, m_z = line.P(), line.D(), lz.P(), lz.D()
        c = cross(l, l_z)
        if not sym and float(np.linalg.norm(np.asarray(vec4(c), float))) < DQ_threshold:
            raise ValueError(f"robot_line {line!r} and workspace_line {lz!r} are parallel: the line-to-line distance "
                             "Jacobian needs lines at an angle (use point_to_line_distance_jacobian for parallel ones)")
        Jl, Jm = J[:4, :], J[4:, :]
        # s = -(<l, m_z> + <m, l_z>): vec4 of the dual part of the dual dot product
        s = -(_column(l, sym).T @ _column(m_z, sym) + _column(m, sym).T @ _column(l_z, sym))[0, 0]
        Js = -(_column(m_z, sym).T @ Jl + _column(l_z, sym).T @ Jm)
        Jc = _m(crossmatrix4(l_z), sym).T @ Jl                  # d(l × l_z) = -l_z × dl
        c2 = (_column(c, sym).T @ _column(c, sym))[0, 0]
        return _finish((2 * s * Js * c2 - s ** 2 * 2 * _column(c, sym).T @ Jc) / c2 ** 2, sym)

    @staticmethod
    def point_to_plane_distance_jacobian(translation_jacobian, robot_point, workspace_plane):
        r""":math:`J = \mathrm{vec}_4(n_\pi)^T J_t` (1, n), of the signed :math:`d = \langle t, n_\pi\rangle - d_\pi`.

        Parameters
        ----------
        translation_jacobian : array (4, n)
        robot_point : DQ
            t (pure quaternion).
        workspace_plane : DQ
            :math:`n_\pi + \varepsilon d_\pi` (unit normal): d is positive on the side n points to.
        """
        t, plane = check_point(robot_point, "robot_point"), check_plane(workspace_plane, "workspace_plane")
        Jt, sym = _matrix(translation_jacobian, 4, "translation_jacobian", "a 4×n translation Jacobian",
                          _any_symbolic(t, plane))
        return _finish(_column(plane.P(), sym).T @ Jt, sym)

    @staticmethod
    def plane_to_point_distance_jacobian(plane_jacobian, workspace_point):
        r""":math:`J = \mathrm{vec}_4(p)^T J_n - J_{d_\pi}` (1, n), of the signed :math:`d = \langle p, n_\pi\rangle - d_\pi`.

        Parameters
        ----------
        plane_jacobian : array (8, n)
            :meth:`plane_jacobian` of the robot's plane.
        workspace_point : DQ
            p (pure quaternion).
        """
        p = check_point(workspace_point, "workspace_point")
        J, sym = _matrix(plane_jacobian, 8, "plane_jacobian", "an 8×n plane Jacobian", _any_symbolic(p))
        return _finish(_column(p, sym).T @ J[:4, :] - J[4:5, :], sym)


# ---------------------------------------------------------------------- DQ_Geometry
def _scalar(x):
    """A real number from a DQ's first coefficient: a float, or a sympy expression."""
    value = x.q[0]
    return value if is_sympy(value) and value.free_symbols else float(value)


def _squared_norm(x):
    """‖vec4(x)‖² (of a quaternion): a float, or a sympy expression."""
    v = vec4(x)
    if is_sympy(v, "MatrixBase"):
        return sympy.expand(sum(c ** 2 for c in v))
    return float(v @ v)


class DQ_Geometry(metaclass=_StaticSubset):
    r"""DQ Robotics' distances between points, lines and planes (static methods; floats or sympy).

    Implemented: ``point_to_point_squared_distance``, ``point_to_line_squared_distance``,
    ``point_to_plane_distance`` (signed), ``line_to_line_squared_distance``. Not implemented (use
    the ``dqrobotics`` wheel): ``point_projected_in_line``, ``closest_points_between_lines``,
    ``line_to_line_angle``, ``is_line_segment``, ``closest_points_between_line_segments``,
    ``line_segment_to_line_segment_squared_distance``.
    """

    _wheel = (_WHEEL_GEOMETRY_NAMES, "dqrobotics.utils")

    @staticmethod
    def point_to_point_squared_distance(point1, point2):
        r""":math:`\|p_1 - p_2\|^2` [m²].

        >>> from dqlesson.dq import i_, j_
        >>> DQ_Geometry.point_to_point_squared_distance(i_, 2 * j_)
        5.0
        """
        return _squared_norm(check_point(point1, "point1") - check_point(point2, "point2"))

    @staticmethod
    def point_to_line_squared_distance(point, line):
        r""":math:`\|p\times l - m\|^2` [m²] for the line :math:`l + \varepsilon m`."""
        p, line = check_point(point, "point"), check_line(line, "line")
        return _squared_norm(cross(p, line.P()) - line.D())

    @staticmethod
    def point_to_plane_distance(point, plane):
        r"""The signed :math:`\langle p, n_\pi\rangle - d_\pi` [m]: positive on the side the normal points to."""
        (p, qp), (plane, qplane) = _point(point, "point"), _plane(plane, "plane")
        if qp is not None and qplane is not None:
            return float(qp[1] * qplane[1] + qp[2] * qplane[2] + qp[3] * qplane[3] - qplane[4])
        p, plane = vec8(p), vec8(plane)
        return sympy.expand(sum(p[i] * plane[i] for i in (1, 2, 3)) - plane[4])

    @staticmethod
    def line_to_line_squared_distance(line1, line2):
        r"""The squared distance [m²] between two lines: :math:`D(\underline l_1\cdot\underline l_2)^2 / \|P(\underline l_1\times\underline l_2)\|^2`.

        For parallel lines (:math:`\|P(\underline l_1\times\underline l_2)\| < 10^{-12}`), the
        distance between them, :math:`\|m_1 \mp m_2\|^2` (DQ Robotics gives ``inf`` there).

        >>> from dqlesson.dq import i_, j_, k_, E_
        >>> DQ_Geometry.line_to_line_squared_distance(k_, i_ + E_ * cross(2 * j_, i_))   # z axis, x axis at y = 2
        4.0
        >>> DQ_Geometry.line_to_line_squared_distance(k_, k_ + E_ * cross(3 * j_, k_))   # parallel
        9.0
        """
        a, b = check_line(line1, "line1"), check_line(line2, "line2")
        c = cross(a.P(), b.P())
        c2 = _squared_norm(c)
        qa, qb = vec8(a), vec8(b)
        s = -(sum(qa[i] * qb[i + 4] + qa[i + 4] * qb[i] for i in (1, 2, 3)))
        if not (a.is_symbolic or b.is_symbolic) and np.sqrt(float(c2)) < DQ_threshold:
            sign = 1.0 if _scalar(dot(a.P(), b.P())) > 0 else -1.0
            return _squared_norm(a.D() - sign * b.D())
        result = s ** 2 / c2
        return result if is_sympy(result) and result.free_symbols else float(result)

