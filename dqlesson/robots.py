r"""Planar robots: a chain of revolute joints about z, each followed by a link along x.

The pose of the end effector is written once, as the lesson writes it, as a product of unit
dual quaternions

.. math::
    \underline{x}(\boldsymbol{\theta}) = \prod_{i=1}^{n}
    \left[\cos\tfrac{\theta_i}{2} + \hat{k}\sin\tfrac{\theta_i}{2}\right]
    \left[1 + \tfrac{1}{2}\varepsilon\, l_i\hat{\imath}\right],

and everything else derives from it: the translation (``fkm``), its Jacobian (by sympy's
differentiation), the compiled numeric fast path the controllers use, the joint positions
the drawing uses. ``OneDofPlanarRobot`` and ``TwoDofPlanarRobot`` are the n = 1, 2 cases.
"""
from __future__ import annotations

import functools
import math
import numbers

import numpy as np
import sympy

from . import symbolic
from .dq import DQ, E_, i_, j_, k_, translation, vec3

__all__ = ["rotation_z", "translation_x", "PlanarRobot", "OneDofPlanarRobot", "TwoDofPlanarRobot",
           "check_finite_vector", "manipulability", "BatchKinematics"]


def _fn(value):
    return sympy if isinstance(value, sympy.Basic) else math


def rotation_z(theta) -> DQ:
    r"""Rotation by ``theta`` about z: :math:`\cos(\theta/2) + \hat{k}\sin(\theta/2)`."""
    f = _fn(theta)
    x = f.cos(theta / 2) + k_ * f.sin(theta / 2)
    x._unit = True
    return x


def translation_x(length) -> DQ:
    r"""Translation by ``length`` along x: :math:`1 + \tfrac{1}{2}\varepsilon\, l\,\hat{\imath}`."""
    x = 1 + E_ * i_ * (length / 2)  # l/2 is exact for floats and Rational for symbols
    x._unit = True
    return x


def _check_length(value, name):
    if isinstance(value, sympy.Basic):
        if value.is_positive is False:
            raise ValueError(f"{name} must be a positive length, got {value}")
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a positive real number (metres), got {value!r}")
    value = int(value) if isinstance(value, numbers.Integral) else float(value)
    if not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a positive, finite length in metres (0 < {name} < inf), got {value!r}")
    return value


def check_finite_vector(value, size, name, unit=""):
    """A tuple of ``size`` finite floats from ``value``, or a ValueError/TypeError naming it."""
    try:
        array = np.asarray(value, dtype=float).ravel()
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be {size} real number(s){unit}, got {value!r}") from None
    if array.size != size:
        raise ValueError(f"{name} must have {size} value(s){unit}, got {array.size}: {value!r}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or infinity), got {value!r}")
    return tuple(float(v) for v in array)


def manipulability(J):
    r"""Yoshikawa's manipulability of a planar translation Jacobian, :math:`\sqrt{\det(A A^T)}`.

    ``J`` has shape (3, n) (rows x, y, z, as :meth:`PlanarRobot.translation_jacobian` gives) or
    (2, n), or is a stack of those, shape (k, 3, n); :math:`A` is its xy rows. It is the area
    of the ellipse of end-effector velocities reached with :math:`\|\dot{\boldsymbol\theta}\| \le 1`,
    divided by π, and zero exactly where the robot cannot move in some direction of the plane
    (always for n = 1). For the 2-DoF robot it is :math:`l_1 l_2 |\sin\theta_2|`.
    Returns a float, or an array (k,) for a stack.
    """
    J = np.asarray(J, dtype=float)
    if J.ndim not in (2, 3) or J.shape[-2] not in (2, 3):
        raise ValueError(f"J must be a translation Jacobian of shape (3, n) or (2, n), or a stack (k, 3, n), "
                         f"got shape {J.shape}")
    A = J[..., :2, :]
    w = np.sqrt(np.maximum(np.linalg.det(A @ np.swapaxes(A, -1, -2)), 0.0))
    return float(w) if J.ndim == 2 else w


class PlanarRobot:
    r"""A planar serial chain with ``len(lengths)`` revolute joints about z.

    Parameters
    ----------
    lengths : sequence of positive float or sympy symbol
        The link lengths :math:`l_1, \dots, l_n` in metres.

    Joint values ``theta`` are a sequence of n angles in radians (a bare number for n = 1),
    Python floats or sympy expressions.

    >>> robot = PlanarRobot([1.0, 0.5])
    >>> robot.fkm([0.0, 0.0])
    1.5i
    """

    def __init__(self, lengths):
        lengths = list(lengths) if not isinstance(lengths, (numbers.Real, sympy.Basic)) else [lengths]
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

    def __repr__(self):
        return f"{type(self).__name__}({', '.join(map(repr, self._lengths))})"

    def nearest_reachable_point(self, point):
        r"""The point of the workspace nearest to ``point`` (3 numbers, m): float array (3,).

        With unlimited revolute joints the end effector reaches the annulus
        :math:`r_{min} \le \|t\| \le r_{max}` of the plane z = 0, where :math:`r_{max} = \sum l_i`
        and :math:`r_{min} = \max(0, 2\max_i l_i - \sum l_i)` (for one link both are :math:`l_1`:
        a circle). For the centre of a circle every point is nearest; (r_min, 0, 0) is returned.
        """
        lengths = [float(l) for l in self._numeric_lengths()]
        r_max = sum(lengths)
        r_min = max(0.0, 2 * max(lengths) - r_max)
        xy = np.array(point, dtype=float).ravel()[:2]
        r = float(np.hypot(*xy))
        radius = min(max(r, r_min), r_max)
        direction = xy / r if r > 0 else np.array([1.0, 0.0])
        return np.array([*(radius * direction), 0.0])

    # ------------------------------------------------------------------ input
    def _theta(self, theta):
        """The joint values as a tuple of floats or sympy expressions, checked."""
        if isinstance(theta, (numbers.Real, sympy.Basic)) and not isinstance(theta, sympy.MatrixBase):
            theta = [theta]
        values = list(np.ravel(np.asarray(theta, dtype=object))) if not isinstance(theta, (list, tuple)) else list(theta)
        if len(values) != self.dof:
            raise ValueError(
                f"theta must have {self.dof} joint value(s) in radians for {self!r}, "
                f"got {len(values)}: {theta!r}")
        if any(isinstance(v, sympy.Basic) for v in values):
            return tuple(sympy.sympify(v) for v in values)
        return check_finite_vector(values, self.dof, "theta", " in radians")

    # ------------------------------------------------------------------ kinematics
    def pose(self, theta) -> DQ:
        r"""The end-effector pose :math:`\underline{x}(\boldsymbol{\theta})` as the product of the links."""
        return self._poses(self._theta(theta))[-1]

    def _poses(self, theta):
        """Poses of the base, of each link's end, and of the end effector (the last)."""
        symbolic_ = any(isinstance(v, sympy.Basic) for v in (*theta, *self._lengths))
        x = DQ(1)
        x._unit = True
        poses = [x]
        for angle, length in zip(theta, self._lengths):
            x = x * rotation_z(angle) * translation_x(length)
            if symbolic_:
                x = symbolic.simplify_dq(x)
                x._unit = True
            poses.append(x)
        return poses

    def fkm(self, theta) -> DQ:
        r"""Forward kinematics: the end-effector translation :math:`\boldsymbol{t} = \operatorname{translation}(\underline{x})`, a pure quaternion."""
        t = translation(self.pose(theta))
        return symbolic.simplify_dq(t) if t.is_symbolic else t

    def joint_positions(self, theta):
        """Positions of the base, each joint and the end effector: float array, shape (n + 1, 3)."""
        poses = self._poses(self._theta(theta))
        return np.array([vec3(translation(x)) for x in poses], dtype=float)

    def translation_jacobian(self, theta):
        r"""Translation Jacobian :math:`J_t = \partial\operatorname{vec}_3(\boldsymbol{t})/\partial\boldsymbol{\theta}`.

        Shape (3, n): a float array for numbers (the compiled derivative), a sympy Matrix
        for symbols (sympy's differentiation of the FKM).
        """
        theta = self._theta(theta)
        if any(isinstance(v, sympy.Basic) for v in (*theta, *self._lengths)):
            q = symbolic.joint_symbols(self.dof)
            J = symbolic.jacobian(vec3(self.fkm(q)), q)
            return sympy.simplify(J.subs(dict(zip(q, theta)))) if tuple(theta) != tuple(q) else J
        return self.kinematics.jacobian(theta)

    @functools.cached_property
    def kinematics(self):
        """The numeric fast path: FKM, Jacobian and its pseudo-inverse, compiled once per dof."""
        return CompiledKinematics(self.dof, self._numeric_lengths())

    @functools.cached_property
    def batch_kinematics(self):
        """The same fast path over a batch axis (numpy arrays of many joint vectors at once)."""
        return BatchKinematics(self.dof, self._numeric_lengths())

    def _numeric_lengths(self):
        if any(isinstance(l, sympy.Basic) for l in self._lengths):
            raise TypeError(f"{self!r} has symbolic lengths; give numbers to compute numerically")
        return self._lengths

    def plot(self, theta, ax=None, **style):
        """Draw the robot in the xy-plane (see :func:`dqlesson.drawing.plot_robot`); returns the axes."""
        from . import drawing

        return drawing.plot_robot(self, theta, ax=ax, **style)


@functools.lru_cache(maxsize=None)
def derive_kinematics(dof: int):
    r"""Symbolic FKM (vec3), Jacobian and pseudo-inverse of an n-link planar chain, derived once.

    Returns ``(theta, lengths, t, J, J_pinv, gram_det)``: the symbols, the translation
    (3×1), its Jacobian (3×n), the Moore–Penrose pseudo-inverse (n×3) where J has full rank
    in the plane, and the determinant of the Gram matrix that says where it has.
    The z row of a planar Jacobian is zero, so the pseudo-inverse is that of the xy rows
    :math:`A` padded with a zero column: :math:`(A^TA)^{-1}A^T` for n ≤ 2 and
    :math:`A^T(AA^T)^{-1}` for n ≥ 2.
    """
    theta = symbolic.joint_symbols(dof)
    lengths = symbolic.length_symbols(dof)
    t = vec3(PlanarRobot(lengths).fkm(theta))
    J = symbolic.jacobian(t, theta)
    A = J[:2, :]
    gram = A.T * A if dof <= 2 else A * A.T
    gram_det = gram.det(method="berkowitz")
    adjugate = gram.adjugate(method="berkowitz")
    A_pinv = (adjugate * A.T if dof <= 2 else A.T * adjugate) / gram_det
    if dof <= 2:
        A_pinv = A_pinv.applyfunc(lambda c: sympy.factor(symbolic.combine_angles(c)))
    J_pinv = A_pinv.row_join(sympy.zeros(dof, 1))
    return theta, lengths, t, J, J_pinv, gram_det


@functools.lru_cache(maxsize=None)
def _compiled(dof: int, module: str):
    r"""Compile FKM, Jacobian and one step of the task-space control law for n links.

    The step evaluates, for the task velocity
    :math:`\boldsymbol v = \dot{\boldsymbol t}_d - \eta(\boldsymbol t - \boldsymbol t_d)`,
    the list ``[t (3), t - td (3), theta_dot = J+ v (n), J theta_dot (3), gram_det]``:
    the open loop is ``eta = 0``, the closed loop ``td_dot = 0``.
    """
    theta, lengths, t, J, J_pinv, gram_det = derive_kinematics(dof)
    td = sympy.Matrix(sympy.symbols("td_x td_y td_z", real=True))
    td_dot = sympy.Matrix(sympy.symbols("td_dot_x td_dot_y td_dot_z", real=True))
    eta = sympy.Symbol("eta", positive=True)
    error = t - td
    theta_dot = J_pinv * (td_dot - eta * error)
    args = [*theta, *lengths, *td, *td_dot, eta]
    step = symbolic.lambdify(args, [*t, *error, *theta_dot, *(J * theta_dot), gram_det], module)
    fkm_jacobian = symbolic.lambdify([*theta, *lengths], [*t, *J], module)
    return step, fkm_jacobian


class CompiledKinematics:
    """FKM, Jacobian and one control step of a planar chain with fixed lengths, as plain floats.

    Near a singularity (the Gram determinant of the Jacobian below ``SINGULAR`` times its
    scale) the closed-form pseudo-inverse is replaced by numpy's SVD ``pinv``.
    """

    #: Relative size of the Gram determinant below which numpy's SVD pinv is used.
    SINGULAR = 1e-8

    def __init__(self, dof, lengths):
        self.dof = dof
        self.lengths = tuple(float(l) for l in lengths)
        self._step, self._fkm_jacobian = _compiled(dof, "math")
        self._scale = sum(l * l for l in self.lengths) ** 2

    def fkm(self, theta):
        """Translation as a float array (3,)."""
        return np.array(self._fkm_jacobian(*theta, *self.lengths)[:3], dtype=float)

    def jacobian(self, theta):
        """Translation Jacobian as a float array (3, n)."""
        return np.array(self._fkm_jacobian(*theta, *self.lengths)[3:], dtype=float).reshape(3, self.dof)

    def stepper(self, td, td_dot, eta):
        """A function ``theta -> [t, t - td, theta_dot, t_dot, det]`` (flat list) for fixed task inputs."""
        step, args = self._step, (*self.lengths, *td, *td_dot, eta)
        singular = self.SINGULAR * self._scale
        td, v_ff = np.asarray(td, dtype=float), np.asarray(td_dot, dtype=float)

        def evaluate(theta):
            try:
                out = step(*theta, *args)
            except ZeroDivisionError:  # exactly singular: the closed form divides by the Gram determinant
                out = [0.0]
            if abs(out[-1]) > singular:
                return out
            J = self.jacobian(theta)
            t = self.fkm(theta)
            theta_dot = np.linalg.pinv(J) @ (v_ff - eta * (t - td))
            return [*t, *(t - td), *theta_dot, *(J @ theta_dot), out[-1]]

        return evaluate


class OneDofPlanarRobot(PlanarRobot):
    r"""The lesson's robot: one revolute joint about z and a link of length ``l1``.

    >>> robot = OneDofPlanarRobot(1.0)
    >>> robot.fkm(0.0)
    1i
    >>> robot.ikm_tx(0.5)             # the branch theta1 in [0, pi]
    1.0471975511965979
    """

    def __init__(self, l1):
        super().__init__([l1])

    @property
    def l1(self):
        return self._lengths[0]

    def __repr__(self):
        return f"OneDofPlanarRobot({self.l1!r})"

    def _ikm_ratio(self, value, name):
        if isinstance(value, sympy.Basic):
            return value / self.l1
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number of metres, got {value!r}")
        l1 = self._numeric_lengths()[0]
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
        return sympy.acos(r) if isinstance(r, sympy.Basic) else math.acos(r)

    def ikm_ty(self, ty):
        r"""Inverse kinematics by y: :math:`\theta_1 = \arcsin(t_y / l_1)`, the branch in [-π/2, π/2].

        The other solution is :math:`\pi - \theta_1`. ``ValueError`` if :math:`|t_y| > l_1`.
        """
        r = self._ikm_ratio(ty, "ty")
        return sympy.asin(r) if isinstance(r, sympy.Basic) else math.asin(r)

    def translation_jacobian(self, theta1):
        r"""The lesson's hand-derived Jacobian :math:`\operatorname{vec}_3[l_1(-\hat{\imath}\sin\theta_1 + \hat{\jmath}\cos\theta_1)]`, shape (3, 1)."""
        (theta1,) = self._theta(theta1)
        f = _fn(theta1) if not isinstance(self.l1, sympy.Basic) else sympy
        j = self.l1 * (-i_ * f.sin(theta1) + j_ * f.cos(theta1))
        v = vec3(j)
        return v if isinstance(v, sympy.MatrixBase) else v.reshape(3, 1)


class TwoDofPlanarRobot(PlanarRobot):
    r"""Two revolute joints about z with links ``l1`` and ``l2`` (the homework's reference answer).

    ``theta[1]`` is relative to the first link:
    :math:`\boldsymbol{t} = [l_1\cos\theta_1 + l_2\cos(\theta_1+\theta_2)]\hat{\imath}
    + [l_1\sin\theta_1 + l_2\sin(\theta_1+\theta_2)]\hat{\jmath}`.
    """

    def __init__(self, l1, l2):
        super().__init__([l1, l2])

    @property
    def l1(self):
        return self._lengths[0]

    @property
    def l2(self):
        return self._lengths[1]

    def __repr__(self):
        return f"TwoDofPlanarRobot({self.l1!r}, {self.l2!r})"


class BatchKinematics:
    r"""FKM, Jacobian and one control step of a planar chain for many joint vectors at once.

    The expressions are those of :class:`CompiledKinematics`, compiled for numpy, so run b of
    a batch gets the numbers a one-at-a-time evaluation gets (to the last bit or two). Joint
    values are arrays of shape (B, n) [rad]; lengths are fixed.
    """

    def __init__(self, dof, lengths):
        self.dof = dof
        self.lengths = tuple(float(l) for l in lengths)
        self._step, self._fkm_jacobian = _compiled(dof, "numpy")
        self._singular = CompiledKinematics.SINGULAR * sum(l * l for l in self.lengths) ** 2

    @staticmethod
    def _stack(values, batch):
        # lambdify returns constant entries (the zero z row) as bare numbers: give them the batch shape
        return np.stack([np.broadcast_to(np.asarray(v, dtype=float), (batch,)) for v in values], axis=-1)

    def _flat(self, theta):
        theta = np.asarray(theta, dtype=float)
        if theta.shape[-1:] != (self.dof,):
            raise ValueError(f"theta must have shape (..., {self.dof}) in radians, got {theta.shape}")
        return theta.reshape(-1, self.dof)

    def fkm_jacobian(self, theta):
        """Translations (..., 3) [m] and Jacobians (..., 3, n) of joint values (..., n)."""
        flat = self._flat(theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self._stack(self._fkm_jacobian(*flat.T, *self.lengths), len(flat))
        shape = np.shape(theta)[:-1]
        return out[:, :3].reshape(*shape, 3), out[:, 3:].reshape(*shape, 3, self.dof)

    def fkm(self, theta):
        """Translations of joint values (..., n): shape (..., 3) [m]."""
        return self.fkm_jacobian(theta)[0]

    def jacobian(self, theta):
        """Translation Jacobians of joint values (..., n): shape (..., 3, n)."""
        return self.fkm_jacobian(theta)[1]

    def step(self, theta, td, td_dot, eta, damping=None):
        r"""One step of :math:`\dot{\boldsymbol\theta} = J^{+}(\dot{\boldsymbol t}_d - \eta(\boldsymbol t - \boldsymbol t_d))` for B runs.

        ``theta`` (B, n), ``td`` and ``td_dot`` (B, 3), ``eta`` and ``damping`` (B,). Returns
        (B, 9 + n): ``[t, t - td, theta_dot, J theta_dot]``. Runs near a singularity use
        numpy's SVD ``pinv`` (as the one-at-a-time path does); runs with ``damping`` λ > 0 use
        the damped pseudo-inverse :math:`J^T(JJ^T + \lambda^2 I)^{-1}`.
        """
        n, batch = self.dof, len(theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = self._stack(self._step(*theta.T, *self.lengths, *td.T, *td_dot.T, eta), batch)
        # NaN determinants (0/0 at an exact singularity) fail the comparison and take the SVD path
        exact = ~(np.abs(out[:, -1]) > self._singular)
        if damping is not None:
            exact |= damping > 0
        rows = out[:, :9 + n]
        if exact.any():
            rows = rows.copy()
            t, J = self.fkm_jacobian(theta[exact])
            v = td_dot[exact] - eta[exact, None] * (t - td[exact])
            lam = damping[exact] if damping is not None else np.zeros(len(J))
            inverse, plain, Jt = np.empty((len(J), n, 3)), lam == 0, np.swapaxes(J, 1, 2)
            inverse[plain] = np.linalg.pinv(J[plain])
            lam2 = lam[~plain, None, None] ** 2
            inverse[~plain] = Jt[~plain] @ np.linalg.inv(J[~plain] @ Jt[~plain] + lam2 * np.eye(3))
            theta_dot = (inverse @ v[:, :, None])[:, :, 0]
            rows[exact] = np.concatenate([t, t - td[exact], theta_dot, (J @ theta_dot[:, :, None])[:, :, 0]], axis=1)
        return rows
