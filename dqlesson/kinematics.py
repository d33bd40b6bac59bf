r"""Kinematics of planar chains: the pose product, its compiled derivatives, the pseudo-inverse.

A chain of n revolute joints about z, each followed by a link along x, has the pose

.. math::
    \underline{x}(\boldsymbol{\theta}) = \prod_{i=1}^{n}
    \left[\cos\tfrac{\theta_i}{2} + \hat{k}\sin\tfrac{\theta_i}{2}\right]
    \left[1 + \tfrac{1}{2}\varepsilon\, l_i\hat{\imath}\right].

This module writes that product once (:func:`link_poses`) and derives everything numeric
from it: sympy differentiates its translation (:func:`derive`), ``lambdify`` compiles the
result for Python floats and for numpy batches (:class:`Chain`), and :func:`pseudo_inverse`
is the one (damped) pseudo-inverse of the package. The robot classes
(:mod:`dqlesson.planar`) and the controllers (:mod:`dqlesson.control`) build on it.

>>> chain = Chain(2, (1.0, 1.0))
>>> chain.fkm((0.0, 0.0))
array([2., 0., 0.])
>>> pseudo_inverse(chain.jacobian((0.0, math.pi / 2))).round(6)
array([[ 0.,  1.,  0.],
       [-1., -1.,  0.]])
"""
from __future__ import annotations

import dataclasses
import functools
import math
import sys
import time
import warnings

import numpy as np

from . import _derivations, argcheck, symbolic
from .symbolic import sympy
from .dq import DQ, E_, i_, k_, known_unit, translation, vec3

__all__ = ["rotation_z", "translation_x", "link_poses", "derive", "Derivation", "SlowDerivationWarning",
           "expected_derivation_seconds", "SLOW_DERIVATION_DOF", "Chain", "pseudo_inverse",
           "resolve_velocity", "manipulability", "wrap_angle", "SINGULAR", "RCOND"]

#: Relative size of the Gram determinant below which the closed-form pseudo-inverse is not
#: trusted and the SVD of :func:`pseudo_inverse` is used instead.
SINGULAR = 1e-8
#: Singular values below RCOND times the largest count as zero (numpy's ``pinv`` default).
RCOND = 1e-15
#: From this many links on, :func:`derive` warns with the time it expects and shows its progress.
SLOW_DERIVATION_DOF = 6


class SlowDerivationWarning(UserWarning):
    """The symbolic derivation of a chain with many links will take a while (it is done once)."""


def expected_derivation_seconds(dof: int) -> float:
    """Rough seconds :func:`derive` takes for ``dof`` links, measured on a 2-core machine: about
    4 s at 6 links, then about 1.9 times as long per added link.

    >>> round(expected_derivation_seconds(8))
    14
    """
    return 3.9 * 1.9 ** (dof - 6)


# ---------------------------------------------------------------------- the pose product
def rotation_z(theta) -> DQ:
    r"""Rotation by ``theta`` [rad] about z: :math:`\cos(\theta/2) + \hat{k}\sin(\theta/2)`.

    >>> rotation_z(math.pi)
    k
    """
    if not symbolic.is_symbolic(theta):
        theta = argcheck.check_real(theta, "theta", "a rotation angle in rad")
    f = symbolic.functions_for(theta)
    return known_unit(f.cos(theta / 2) + k_ * f.sin(theta / 2))


def translation_x(length) -> DQ:
    r"""Translation by ``length`` [m] along x: :math:`1 + \tfrac{1}{2}\varepsilon\, l\,\hat{\imath}`.

    >>> translation_x(2.0)
    1 + E*(i)
    """
    if not symbolic.is_symbolic(length):
        length = argcheck.check_real(length, "length", "a distance in m")
    return known_unit(1 + E_ * i_ * (length / 2))  # l/2 is exact for floats and Rational for symbols


def link_poses(theta, lengths, progress=None):
    """Poses of the base, of each link's end and of the end effector (the last), as DQs.

    ``theta`` and ``lengths`` are sequences of n numbers or sympy expressions; symbolic
    poses are simplified link by link (sums of angles), so the product stays small.
    ``progress(i, n)``, if given, is called after link i of n.
    """
    symbolic_ = any(symbolic.is_symbolic(v) for v in (*theta, *lengths))
    x = known_unit(DQ(1))
    poses = [x]
    for i, (angle, length) in enumerate(zip(theta, lengths), start=1):
        x = x * rotation_z(angle) * translation_x(length)
        if symbolic_:
            x = known_unit(symbolic.simplify_dq(x))
        poses.append(x)
        if progress is not None:
            progress(i, len(lengths))
    return poses


def translation_of(theta, lengths, progress=None) -> DQ:
    """The end-effector translation, a pure quaternion (simplified for symbols)."""
    t = translation(link_poses(theta, lengths, progress)[-1])
    return symbolic.simplify_dq(t) if t.is_symbolic else t


def _progress_line(dof):
    """``progress(stage)`` for a slow derivation: one line on stderr, rewritten in place."""
    start = time.perf_counter()

    def progress(stage):
        end = "\n" if stage == "done" else ""
        sys.stderr.write(f"\rderiving the {dof}-link chain: {stage} ({time.perf_counter() - start:.1f} s){end}")
        sys.stderr.flush()

    return progress


# ---------------------------------------------------------------------- derived once per dof
@dataclasses.dataclass(frozen=True)
class Derivation:
    r"""The symbolic kinematics of an n-link chain.

    ``theta`` (n symbols), ``lengths`` (n symbols), ``damping`` (the symbol λ); ``t`` the
    translation (3×1), ``J`` its Jacobian (3×n), ``J_pinv`` the damped pseudo-inverse
    (n×3, closed form; λ = 0 gives Moore–Penrose where J has full rank in the plane) and
    ``gram_det`` the determinant of the Gram matrix it inverts.
    """

    theta: tuple
    lengths: tuple
    damping: sympy.Symbol
    t: sympy.Matrix
    J: sympy.Matrix
    J_pinv: sympy.Matrix
    gram_det: sympy.Expr


def _damping():
    """The damping symbol λ of every derivation (stored or derived): sympy keeps one per name and assumptions."""
    return sympy.Symbol("lambda", nonnegative=True)


@functools.lru_cache(maxsize=None)
def derive(dof: int) -> Derivation:
    r"""FKM, Jacobian and damped pseudo-inverse of an n-link planar chain (:func:`derive_from_scratch`), once.

    For the chains the course uses (n ≤ 3) the expressions are read from
    :mod:`dqlesson._derivations`, which ``tools/write_derivations.py`` writes from
    :func:`derive_from_scratch` and the tests hold equal to it: the same expressions, without the
    2 s sympy spends simplifying the 2-link pseudo-inverse at a student's (and each graded
    kernel's) first call, and the same compiled functions whatever sympy version is installed.
    """
    argcheck.check_count(dof, "dof", 1, 64)
    stored = _derivations.SREPR.get(dof)
    if stored is None:
        return derive_from_scratch(dof)
    import sympy as module     # the names srepr writes
    t, J, J_pinv, gram_det = (eval(text, {"__builtins__": {}}, vars(module)) for text in stored)  # noqa: S307
    return Derivation(symbolic.joint_symbols(dof), symbolic.length_symbols(dof), _damping(), t, J, J_pinv, gram_det)


def derive_from_scratch(dof: int) -> Derivation:
    r"""FKM, Jacobian and damped pseudo-inverse of an n-link planar chain, derived by sympy.

    The z row of a planar Jacobian is zero, so its pseudo-inverse is that of the xy rows
    :math:`A` padded with a zero column. The damped pseudo-inverse
    :math:`J^T(JJ^T + \lambda^2 I)^{-1} = (J^TJ + \lambda^2 I)^{-1}J^T` is written with the
    smaller Gram matrix: :math:`(A^TA + \lambda^2 I_n)^{-1}A^T` for n ≤ 2 and
    :math:`A^T(AA^T + \lambda^2 I_2)^{-1}` for n ≥ 3, so that λ = 0 is the Moore–Penrose
    inverse of a full-rank A (for n = 1 the 2×2 matrix :math:`AA^T` would be singular).
    """
    argcheck.check_count(dof, "dof", 1, 64)
    progress = None
    if dof >= SLOW_DERIVATION_DOF:
        warnings.warn(f"deriving the kinematics of a {dof}-link chain symbolically takes roughly "
                      f"{expected_derivation_seconds(dof):.0f} s (about 1.9 times as long per added link); it is "
                      "done once per number of links and then kept", SlowDerivationWarning, stacklevel=2)
        progress = _progress_line(dof)
    theta, lengths = symbolic.joint_symbols(dof), symbolic.length_symbols(dof)
    damping = _damping()
    t = vec3(translation_of(theta, lengths, progress and (lambda i, n: progress(f"pose product, link {i} of {n}"))))
    if progress:
        progress("Jacobian and pseudo-inverse")
    J = symbolic.jacobian(t, theta)
    A = J[:2, :]
    small = dof <= 2
    gram = (A.T * A if small else A * A.T) + damping ** 2 * sympy.eye(dof if small else 2)
    gram_det = gram.det(method="berkowitz")
    adjugate = gram.adjugate(method="berkowitz")
    A_pinv = (adjugate * A.T if small else A.T * adjugate) / gram_det
    if small:
        A_pinv = A_pinv.applyfunc(lambda c: sympy.factor(symbolic.combine_angles(c)))
    if progress:
        progress("done")
    return Derivation(theta, lengths, damping, t, J, A_pinv.row_join(sympy.zeros(dof, 1)), gram_det)


@functools.lru_cache(maxsize=None)
def _compiled_fkm_jacobian(dof: int, module: str):
    d = derive(dof)
    return symbolic.lambdify([*d.theta, *d.lengths], [*d.t, *d.J], module)


class Chain:
    """FKM and Jacobian of a planar chain with fixed numeric lengths, compiled once per dof.

    Parameters
    ----------
    dof : int
        The number of joints n.
    lengths : sequence of n positive floats
        The link lengths [m].

    One joint vector gives float arrays (:meth:`fkm` (3,), :meth:`jacobian` (3, n));
    :meth:`fkm_jacobian` takes a batch (..., n) and gives (..., 3) and (..., 3, n).
    Rows are x, y, z; columns the joints in order.
    """

    def __init__(self, dof, lengths):
        self.dof = dof
        self.lengths = tuple(float(l) for l in lengths)
        self._single = _compiled_fkm_jacobian(dof, "math")
        self._batch = _compiled_fkm_jacobian(dof, "numpy")

    def fkm(self, theta) -> np.ndarray:
        """The translation at one joint vector (n,) [rad]: float array (3,) [m]."""
        return np.array(self._single(*theta, *self.lengths)[:3], dtype=float)

    def jacobian(self, theta) -> np.ndarray:
        """The translation Jacobian at one joint vector (n,): float array (3, n) [m/rad]."""
        return np.array(self._single(*theta, *self.lengths)[3:], dtype=float).reshape(3, self.dof)

    def fkm_jacobian(self, theta):
        """Translations (..., 3) [m] and Jacobians (..., 3, n) of joint values (..., n) [rad]."""
        theta = np.asarray(theta, dtype=float)
        if theta.shape[-1:] != (self.dof,):
            raise ValueError(f"theta must have shape (..., {self.dof}) in radians, got {theta.shape}")
        flat = theta.reshape(-1, self.dof)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = stack(self._batch(*flat.T, *self.lengths), len(flat))
        shape = theta.shape[:-1]
        return out[:, :3].reshape(*shape, 3), out[:, 3:].reshape(*shape, 3, self.dof)


def stack(values, batch):
    """Columns from a lambdified numpy function as one array (batch, k).

    lambdify returns constant entries (the zero z row) as bare numbers; they get the batch shape.
    """
    return np.stack([np.broadcast_to(np.asarray(v, dtype=float), (batch,)) for v in values], axis=-1)


# ---------------------------------------------------------------------- the pseudo-inverse
def pseudo_inverse(J, damping=0.0, rcond=None):
    r"""The (damped) pseudo-inverse of a Jacobian or of a stack of them.

    .. math::
        J^{+}_\lambda = \sum_{\sigma_i > 0} \frac{\sigma_i}{\sigma_i^2 + \lambda^2}\,
        \boldsymbol v_i \boldsymbol u_i^T = J^T(JJ^T + \lambda^2 I)^{-1}
        \quad\text{(on the range of } J\text{)},

    from the singular value decomposition :math:`J = \sum_i \sigma_i \boldsymbol u_i\boldsymbol v_i^T`.
    λ = 0 is numpy's ``pinv`` (the Moore–Penrose inverse, same cut-off: singular values
    below :data:`RCOND` times the largest count as zero), and as λ → 0 the damped inverse
    tends to it. λ > 0 bounds every gain by :math:`1/(2\lambda)`.

    Parameters
    ----------
    J : array (..., m, n)
        One matrix or a stack.
    damping : float or array (...,)
        λ ≥ 0, one for all or one per matrix [same unit as J].
    rcond : float, optional
        The cut-off relative to the largest singular value (default :data:`RCOND`, numpy's);
        :mod:`dqlesson.robotics` passes DQ Robotics' ``max(m, n)·eps``.

    Returns
    -------
    array (..., n, m)
    """
    J = np.asarray(J, dtype=float)
    damping = np.asarray(damping, dtype=float)
    U, s, Vt = np.linalg.svd(J, full_matrices=False)
    kept = s > (RCOND if rcond is None else rcond) * s.max(axis=-1, keepdims=True)
    with np.errstate(over="ignore"):  # λ² = inf for λ > 1e154: the gains are then 0, as they should
        lam2 = (damping * damping)[..., None] if damping.ndim else damping * damping
        gains = np.divide(s, s * s + lam2, out=np.zeros_like(s), where=kept)
    return np.swapaxes(Vt, -1, -2) @ (gains[..., :, None] * np.swapaxes(U, -1, -2))


def resolve_velocity(J, v, damping=0.0):
    r"""What the pseudo-inverse makes of a requested task velocity ``v``.

    Returns ``(theta_dot, realised, discarded)``: :math:`\dot{\boldsymbol\theta} = J^{+}\boldsymbol v`
    (n,) [rad/s], the velocity the joints produce, :math:`J\dot{\boldsymbol\theta}` (m,),
    and the part of ``v`` no joint motion gives, :math:`\boldsymbol v - J J^{+}\boldsymbol v` (m,).

    >>> J = np.array([[0.0], [1.0], [0.0]])          # the 1-DoF robot at θ1 = 0
    >>> resolve_velocity(J, [0.3, 0.5, -0.7])
    (array([0.5]), array([0. , 0.5, 0. ]), array([ 0.3,  0. , -0.7]))
    """
    J = np.asarray(J, dtype=float)
    v = np.asarray(v, dtype=float)
    theta_dot = pseudo_inverse(J, damping) @ v
    realised = J @ theta_dot
    return theta_dot, realised, v - realised


def manipulability(J):
    r"""Yoshikawa's manipulability of the planar translation task, :math:`w = \sqrt{\det(AA^T)}`.

    ``J`` has shape (3, n) (rows x, y, z) or (2, n), or is a stack (..., 3, n); :math:`A` is
    its xy rows. w is the product of the two singular values of A: the area of the ellipse
    of end-effector velocities reached with :math:`\|\dot{\boldsymbol\theta}\| \le 1`,
    divided by π. It is zero exactly where the end effector cannot move in some direction
    of the plane (always for n = 1); for the 2-DoF robot it is :math:`l_1 l_2|\sin\theta_2|`.
    Returns a float, or an array (...,) for a stack [m²].

    >>> manipulability([[0.0, -1.0], [2.0, 1.0], [0.0, 0.0]])
    2.0
    """
    J = np.asarray(J, dtype=float)
    if J.ndim < 2 or J.shape[-2] not in (2, 3):
        raise ValueError(f"J must be a translation Jacobian of shape (3, n) or (2, n), or a stack (..., 3, n), "
                         f"got shape {J.shape}")
    A = J[..., :2, :]
    if A.shape[-1] < 2:
        w = np.zeros(A.shape[:-2])
    else:
        w = np.prod(np.linalg.svd(A, compute_uv=False), axis=-1)
    return float(w) if J.ndim == 2 else w


def wrap_angle(angle):
    """Angles wrapped to (−π, π] [rad]: a float for a number, an array for an array.

    >>> wrap_angle(3 * math.pi / 2), wrap_angle(-math.pi)
    (-1.5707963267948966, 3.141592653589793)
    """
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2 * np.pi)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped
