r"""Dual quaternion algebra for numbers and sympy symbols alike.

A dual quaternion is :math:`\underline{h} = h_0 + h_1\hat{\imath} + h_2\hat{\jmath} + h_3\hat{k}
+ \varepsilon\,(h_4 + h_5\hat{\imath} + h_6\hat{\jmath} + h_7\hat{k})` with
:math:`\hat{\imath}^2 = \hat{\jmath}^2 = \hat{k}^2 = \hat{\imath}\hat{\jmath}\hat{k} = -1` and
:math:`\varepsilon^2 = 0`, :math:`\varepsilon \neq 0`.

Names, conventions and branch choices follow DQ Robotics (``dqrobotics`` on PyPI), so the
code of the course reads like the lesson and gives the same numbers:

>>> from dqlesson import DQ, i_, j_, k_, E_, translation
>>> x = (1 + 0.5 * E_ * (2 * i_)) * k_          # translate 2 along x, then rotate by pi
>>> translation(x)
2i

The eight coefficients may be Python numbers, numpy floats or sympy expressions; the same
source computes with ``theta = 0.3`` and with ``theta = sympy.Symbol('theta1')``.

One tolerance, :data:`DQ_threshold` (1e-12, as in DQ Robotics), decides "is zero" and
"is unit" for numbers; sympy's simplification decides it for symbols.
"""
from __future__ import annotations

import math
import numbers

import numpy as np
import sympy

__all__ = [
    "DQ", "DQ_threshold", "i_", "j_", "k_", "E_",
    "P", "D", "Re", "Im", "conj", "sharp", "norm", "normalize", "inv", "translation",
    "rotation", "rotation_axis", "rotation_angle", "log", "exp", "vec3", "vec4", "vec6",
    "vec8", "hamiplus4", "haminus4", "hamiplus8", "haminus8", "dot", "cross", "Ad",
    "Adsharp", "is_unit", "is_pure",
]

#: The single tolerance of the algebra: coefficients closer than this are equal.
DQ_threshold = 1e-12

_SIZES = (1, 3, 4, 6, 8)


def _is_symbolic(c) -> bool:
    return isinstance(c, sympy.Basic)


def _coerce(c):
    """One coefficient: a sympy expression, or a plain Python int/float."""
    if isinstance(c, sympy.Basic):
        return c
    if isinstance(c, bool):
        raise TypeError(f"a dual quaternion coefficient must be a number or a sympy expression, not {c!r}")
    if isinstance(c, numbers.Integral):
        return int(c)
    if isinstance(c, numbers.Real):
        return float(c)
    raise TypeError(
        f"a dual quaternion coefficient must be a real number or a sympy expression, "
        f"not {c!r} of type {type(c).__name__}")


def _from_sympy_number(c):
    """After substitution, turn sympy numbers back into Python numbers."""
    if isinstance(c, sympy.Basic) and c.is_number:
        if c.is_Integer:
            return int(c)
        value = complex(c)
        if abs(value.imag) <= DQ_threshold * max(1.0, abs(value.real)):
            return float(value.real)
    return c


def _is_zero(c) -> bool:
    """Zero within the tolerance (numbers) or provably zero (symbols)."""
    if _is_symbolic(c):
        if c.is_number:
            return abs(complex(c)) < DQ_threshold
        if c.is_zero is not None:
            return bool(c.is_zero)
        return sympy.simplify(c) == 0
    return abs(c) < DQ_threshold


class DQ:
    r"""A dual quaternion with eight coefficients (numbers or sympy expressions).

    ``DQ(v)`` takes, as DQ Robotics does, 1, 3, 4, 6 or 8 coefficients: a real number
    ``[a]``, a pure quaternion ``[x, y, z]``, a quaternion ``[w, x, y, z]``, a pure dual
    quaternion ``[x, y, z, x', y', z']`` or a dual quaternion ``[w, x, y, z, w', x', y', z']``.
    A bare scalar is a real number; a ``DQ`` is copied.

    >>> DQ([1, 2, 3])
    1i + 2j + 3k
    >>> DQ([1, 2, 3, 4, 5, 6, 7, 8])
    1 + 2i + 3j + 4k + E*(5 + 6i + 7j + 8k)
    """

    __slots__ = ("_q", "_unit")
    # numpy scalars defer to our reflected operators instead of building object arrays.
    __array_ufunc__ = None
    __hash__ = None

    def __init__(self, v=0.0):
        if isinstance(v, DQ):
            self._q, self._unit = v._q, v._unit
            return
        if isinstance(v, sympy.MatrixBase):
            v = list(v)
        elif isinstance(v, (numbers.Number, sympy.Basic)):
            v = [v]
        values = [_coerce(c) for c in np.ravel(np.asarray(v, dtype=object))]
        n = len(values)
        z = 0
        if n == 8:
            q = values
        elif n == 6:
            q = [z, *values[:3], z, *values[3:]]
        elif n == 4:
            q = [*values, z, z, z, z]
        elif n == 3:
            q = [z, *values, z, z, z, z]
        elif n == 1:
            q = [values[0], z, z, z, z, z, z, z]
        else:
            raise ValueError(
                f"DQ takes 1, 3, 4, 6 or 8 coefficients, but {n} were given: {list(values)!r}")
        self._q = tuple(q)
        self._unit = False

    @classmethod
    def _make(cls, q, unit=False):
        x = object.__new__(cls)
        x._q = tuple(q)
        x._unit = unit
        return x

    # ------------------------------------------------------------------ access
    @property
    def q(self):
        """The eight coefficients (``vec8``): a float array, or a sympy Matrix for symbols."""
        return self.vec8()

    @property
    def is_symbolic(self) -> bool:
        """True if any coefficient is a sympy expression."""
        return any(_is_symbolic(c) for c in self._q)

    @property
    def free_symbols(self):
        return set().union(*(c.free_symbols for c in self._q if _is_symbolic(c)))

    def _vec(self, idx):
        values = [self._q[i] for i in idx]
        if any(_is_symbolic(c) for c in values):
            return sympy.Matrix(values)
        return np.array(values, dtype=float)

    def vec3(self):
        """Coefficients of î, ĵ, k̂ of the primary part: shape (3,)."""
        return self._vec((1, 2, 3))

    def vec4(self):
        """Coefficients of the primary part (1, î, ĵ, k̂): shape (4,)."""
        return self._vec((0, 1, 2, 3))

    def vec6(self):
        """Imaginary coefficients of the primary then of the dual part: shape (6,)."""
        return self._vec((1, 2, 3, 5, 6, 7))

    def vec8(self):
        """All eight coefficients, primary then dual part: shape (8,)."""
        return self._vec(range(8))

    # ------------------------------------------------------------------ parts
    def P(self):
        """Primary part, as a quaternion."""
        q = self._q
        return DQ._make((q[0], q[1], q[2], q[3], 0, 0, 0, 0))

    def D(self):
        """Dual part, as a quaternion."""
        q = self._q
        return DQ._make((q[4], q[5], q[6], q[7], 0, 0, 0, 0))

    def Re(self):
        """Real part (of both primary and dual parts)."""
        q = self._q
        return DQ._make((q[0], 0, 0, 0, q[4], 0, 0, 0))

    def Im(self):
        """Imaginary part (of both primary and dual parts)."""
        q = self._q
        return DQ._make((0, q[1], q[2], q[3], 0, q[5], q[6], q[7]))

    def conj(self):
        r"""Conjugate :math:`\underline{h}^* = P(\underline{h})^* + \varepsilon D(\underline{h})^*`."""
        q = self._q
        return DQ._make((q[0], -q[1], -q[2], -q[3], q[4], -q[5], -q[6], -q[7]), self._unit)

    def sharp(self):
        r"""Sharp conjugate :math:`\underline{h}^\sharp = P(\underline{h}) - \varepsilon D(\underline{h})`."""
        q = self._q
        return DQ._make((q[0], q[1], q[2], q[3], -q[4], -q[5], -q[6], -q[7]))

    # ------------------------------------------------------------------ arithmetic
    @staticmethod
    def _as_dq(other):
        if isinstance(other, DQ):
            return other
        if isinstance(other, (numbers.Real, sympy.Expr)) and not isinstance(other, bool):
            return DQ._make((_coerce(other), 0, 0, 0, 0, 0, 0, 0))
        return None

    def __add__(self, other):
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        return DQ._make(a + b for a, b in zip(self._q, o._q))

    __radd__ = __add__

    def __sub__(self, other):
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        return DQ._make(a - b for a, b in zip(self._q, o._q))

    def __rsub__(self, other):
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        return o - self

    def __neg__(self):
        return DQ._make((-a for a in self._q), False)

    def __pos__(self):
        return self

    def __mul__(self, other):
        if isinstance(other, DQ):
            return _product(self, other)
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        s = o._q[0]
        return DQ._make(a * s for a in self._q)

    def __rmul__(self, other):
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        s = o._q[0]
        return DQ._make(s * a for a in self._q)

    def __truediv__(self, other):
        if isinstance(other, DQ):
            raise TypeError("a dual quaternion can only be divided by a scalar; "
                            "multiply by inv(y) to divide by the dual quaternion y")
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        s = o._q[0]
        if _is_zero(s) and not _is_symbolic(s):
            raise ZeroDivisionError(f"division of a dual quaternion by {other!r}")
        return DQ._make(a / s for a in self._q)

    def __eq__(self, other):
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        return all(_is_zero(a - b) for a, b in zip(self._q, o._q))

    def __ne__(self, other):
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    # ------------------------------------------------------------------ symbolic
    def simplify(self, simplifier=None):
        """Simplify every coefficient (``sympy.simplify`` unless another function is given)."""
        f = simplifier or sympy.simplify
        return DQ._make(((f(c) if _is_symbolic(c) else c) for c in self._q), self._unit)

    def subs(self, *args, **kwargs):
        """Substitute in every coefficient, as ``sympy.Expr.subs``; numbers come back as floats."""
        return DQ._make(_from_sympy_number(c.subs(*args, **kwargs)) if _is_symbolic(c) else c
                        for c in self._q)

    def applyfunc(self, f):
        """Apply ``f`` to each coefficient."""
        return DQ._make(f(c) for c in self._q)

    # ------------------------------------------------------------------ display
    def __repr__(self):
        return _format(self._q, _plain_coefficient, ("", "i", "j", "k"), "E*({})")

    __str__ = __repr__

    def _repr_latex_(self):
        return "$" + self.latex() + "$"

    def latex(self) -> str:
        r"""LaTeX in the course's notation: :math:`\hat{\imath}, \hat{\jmath}, \hat{k}, \varepsilon`."""
        return _format(self._q, _latex_coefficient,
                       ("", r"\hat{\imath}", r"\hat{\jmath}", r"\hat{k}"),
                       r"\varepsilon\left({}\right)")

    def _sympy_(self):
        raise sympy.SympifyError(self)

    # methods with DQ Robotics' names, delegating to the free functions below
    def norm(self): return norm(self)
    def normalize(self): return normalize(self)
    def inv(self): return inv(self)
    def translation(self): return translation(self)
    def rotation(self): return rotation(self)
    def rotation_axis(self): return rotation_axis(self)
    def rotation_angle(self): return rotation_angle(self)
    def log(self): return log(self)
    def exp(self): return exp(self)
    def hamiplus4(self): return hamiplus4(self)
    def haminus4(self): return haminus4(self)
    def hamiplus8(self): return hamiplus8(self)
    def haminus8(self): return haminus8(self)
    def is_unit(self): return is_unit(self)
    def is_pure(self): return is_pure(self)


def _qmul(a0, a1, a2, a3, b0, b1, b2, b3):
    """Hamilton product of two quaternions given by coefficients."""
    return (a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


def _product(x: DQ, y: DQ) -> DQ:
    r""":math:`(a + \varepsilon b)(c + \varepsilon d) = ac + \varepsilon(ad + bc)`."""
    a, b, c, d = x._q[:4], x._q[4:], y._q[:4], y._q[4:]
    primary = _qmul(*a, *c)
    dual = tuple(u + v for u, v in zip(_qmul(*a, *d), _qmul(*b, *c)))
    return DQ._make(primary + dual, x._unit and y._unit)


# ---------------------------------------------------------------------- formatting
def _plain_coefficient(c):
    if _is_symbolic(c):
        return str(c)
    if float(c).is_integer() and abs(c) < 1e15:
        return str(int(c))
    return f"{c:.6g}"


def _latex_coefficient(c):
    if _is_symbolic(c):
        return sympy.latex(c)
    return _plain_coefficient(c)


def _format_part(coefs, fmt, units):
    terms = []
    for c, unit in zip(coefs, units):
        if _is_symbolic(c) and c == 0 or not _is_symbolic(c) and abs(c) < DQ_threshold:
            continue
        text = fmt(c)
        symbolic = _is_symbolic(c)
        if unit and symbolic and isinstance(c, sympy.Add):
            text = (r"\left(" + text + r"\right)") if fmt is _latex_coefficient else f"({text})"
        if unit and text in ("1", "-1"):
            text = text[:-1]
        negative = text.startswith("-")
        body = text[1:] if negative else text
        joiner = "*" if symbolic and fmt is _plain_coefficient else ""
        terms.append((negative, body + (joiner + unit if unit and body else unit)))
    if not terms:
        return None
    out = ("-" if terms[0][0] else "") + terms[0][1]
    for negative, body in terms[1:]:
        out += (" - " if negative else " + ") + body
    return out


def _format(q, fmt, units, dual_wrap):
    primary = _format_part(q[:4], fmt, units)
    dual = _format_part(q[4:], fmt, units)
    if primary is None and dual is None:
        return "0"
    parts = []
    if primary is not None:
        parts.append(primary)
    if dual is not None:
        parts.append(dual_wrap.format(dual))
    return " + ".join(parts)


# ---------------------------------------------------------------------- constants
i_ = DQ._make((0, 1, 0, 0, 0, 0, 0, 0))
j_ = DQ._make((0, 0, 1, 0, 0, 0, 0, 0))
k_ = DQ._make((0, 0, 0, 1, 0, 0, 0, 0))
E_ = DQ._make((0, 0, 0, 0, 1, 0, 0, 0))


# ---------------------------------------------------------------------- helpers
def _dq(x, name="x") -> DQ:
    if isinstance(x, DQ):
        return x
    raise TypeError(f"{name} must be a DQ, not {type(x).__name__} {x!r}")


def _math(x: DQ):
    """The function namespace that fits the coefficients: math for numbers, sympy for symbols."""
    return sympy if x.is_symbolic else math


def _require_unit(x: DQ, operation: str):
    if not is_unit(x):
        raise ValueError(
            f"{operation}() needs a unit dual quaternion (norm 1 within {DQ_threshold:g}), "
            f"but the given one has norm {norm(x)!r}: {x!r}")


# ---------------------------------------------------------------------- free functions
def P(x): """Primary part."""; return _dq(x).P()
def D(x): """Dual part."""; return _dq(x).D()
def Re(x): """Real part."""; return _dq(x).Re()
def Im(x): """Imaginary part."""; return _dq(x).Im()
def conj(x): """Conjugate."""; return _dq(x).conj()
def sharp(x): """Sharp conjugate."""; return _dq(x).sharp()
def vec3(x): """Imaginary primary coefficients (3,)."""; return _dq(x).vec3()
def vec4(x): """Primary coefficients (4,)."""; return _dq(x).vec4()
def vec6(x): """Imaginary coefficients (6,)."""; return _dq(x).vec6()
def vec8(x): """All coefficients (8,)."""; return _dq(x).vec8()


def norm(x) -> DQ:
    r"""Norm :math:`\|\underline{h}\| = \sqrt{\underline{h}^*\underline{h}}`, a dual number.

    Its primary part is :math:`\|P(\underline{h})\|` and its dual part
    :math:`\langle P(\underline{h}), D(\underline{h})\rangle / \|P(\underline{h})\|`; as in
    DQ Robotics, a dual quaternion with zero primary part has norm 0, and coefficients below
    the tolerance are set to zero.

    >>> norm(DQ([3, 4]))
    Traceback (most recent call last):
    ...
    ValueError: DQ takes 1, 3, 4, 6 or 8 coefficients, but 2 were given: [3, 4]
    >>> norm(DQ([0, 3, 4, 0]))
    5
    """
    x = _dq(x)
    q = x._q
    if all(_is_zero(c) for c in q[:4]):
        return DQ(0)
    fn = _math(x)
    squared = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]
    primary = fn.sqrt(squared)
    # (h* h) has dual part 2<P, D>; the square root halves it over the primary norm.
    dual = 2 * (q[0] * q[4] + q[1] * q[5] + q[2] * q[6] + q[3] * q[7]) / (2 * primary)
    if not x.is_symbolic:
        primary = 0.0 if abs(primary) < DQ_threshold else primary
        dual = 0.0 if abs(dual) < DQ_threshold else dual
    return DQ._make((primary, 0, 0, 0, dual, 0, 0, 0))


def is_unit(x) -> bool:
    """True if ``norm(x) == 1`` (within the tolerance, or provably for symbols)."""
    x = _dq(x)
    if x._unit:
        return True
    if x.is_symbolic:
        q = x._q
        n0 = sympy.trigsimp(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
        n4 = sympy.trigsimp(q[0] * q[4] + q[1] * q[5] + q[2] * q[6] + q[3] * q[7])
        return _is_zero(n0 - 1) and _is_zero(n4)
    return norm(x) == 1


def is_pure(x) -> bool:
    """True if the real parts of the primary and the dual part are zero."""
    return Re(_dq(x)) == 0


def inv(x) -> DQ:
    r"""Inverse :math:`\underline{h}^{-1} = \underline{h}^* (\underline{h}\underline{h}^*)^{-1}`.

    Raises ``ValueError`` when the primary part is zero (no inverse exists).
    """
    x = _dq(x)
    if all(_is_zero(c) for c in x._q[:4]):
        raise ValueError(f"inv() needs a dual quaternion with a non-zero primary part, got {x!r}")
    c = x.conj()
    n = x * c
    a, b = n._q[0], n._q[4]
    return c * DQ._make((1 / a, 0, 0, 0, -b / (a * a), 0, 0, 0))


def normalize(x) -> DQ:
    """``x * inv(norm(x))``: the unit dual quaternion in the direction of x."""
    x = _dq(x)
    n = norm(x)
    if n == 0:
        raise ValueError(f"normalize() needs a dual quaternion with a non-zero primary part, got {x!r}")
    return x * inv(n)


def translation(x) -> DQ:
    r"""Translation :math:`\boldsymbol{t} = 2\,D(\underline{x})\,P(\underline{x})^*` of a unit dual quaternion."""
    x = _dq(x)
    _require_unit(x, "translation")
    return 2 * x.D() * x.P().conj()


def rotation(x) -> DQ:
    """Rotation (the primary part) of a unit dual quaternion."""
    x = _dq(x)
    _require_unit(x, "rotation")
    return x.P()


def rotation_angle(x):
    r"""Rotation angle :math:`\phi = 2\arccos(\operatorname{Re}(P(\underline{x})))` in [0, 2π]."""
    x = _dq(x)
    _require_unit(x, "rotation_angle")
    w = x._q[0]
    if x.is_symbolic:
        return 2 * sympy.acos(w)
    return 2 * math.acos(min(1.0, max(-1.0, w)))


def rotation_axis(x) -> DQ:
    r"""Rotation axis :math:`\boldsymbol{n} = \operatorname{Im}(P(\underline{x}))/\sin(\phi/2)`.

    As in DQ Robotics, the axis of a zero rotation is :math:`\hat{k}` (a convention).
    """
    x = _dq(x)
    _require_unit(x, "rotation_axis")
    half = rotation_angle(x) / 2
    if (x.is_symbolic and half == 0) or (not x.is_symbolic and half == 0.0):
        return DQ(k_)
    return x.P().Im() * (1 / _math(x).sin(half))


def log(x) -> DQ:
    r"""Logarithm :math:`\log\underline{x} = \tfrac{\phi}{2}\boldsymbol{n} + \varepsilon\tfrac{1}{2}\boldsymbol{t}` of a unit dual quaternion."""
    x = _dq(x)
    _require_unit(x, "log")
    p = (rotation_angle(x) / 2) * rotation_axis(x)
    d = translation(x) / 2
    return DQ._make(p._q[:4] + d._q[:4])


def exp(x) -> DQ:
    r"""Exponential of a pure dual quaternion :math:`\underline{h} = \boldsymbol{a} + \varepsilon\boldsymbol{b}`:
    :math:`\boldsymbol{r} + \varepsilon\,\boldsymbol{b}\boldsymbol{r}` with
    :math:`\boldsymbol{r} = \cos\phi + \tfrac{\sin\phi}{\phi}\boldsymbol{a}`, :math:`\phi = \|\boldsymbol{a}\|`.
    """
    x = _dq(x)
    if not is_pure(x):
        raise ValueError(f"exp() is defined for pure dual quaternions (zero real parts), got {x!r}")
    fn = _math(x)
    a = x.P()
    phi = fn.sqrt(sum(c * c for c in a._q[:4]))
    if (x.is_symbolic and phi == 0) or (not x.is_symbolic and phi == 0.0):
        r = DQ(1)
    else:
        r = fn.cos(phi) + (fn.sin(phi) / phi) * a
    return r + E_ * x.D() * r


def _matrix(rows, x: DQ):
    if x.is_symbolic:
        return sympy.Matrix(rows)
    return np.array(rows, dtype=float)


def _h4(a, plus):
    w, x, y, z = a
    s = 1 if plus else -1
    return [[w, -x, -y, -z],
            [x, w, -s * z, s * y],
            [y, s * z, w, -s * x],
            [z, -s * y, s * x, w]]


def hamiplus4(x):
    r"""Matrix :math:`\overset{+}{H}_4(h)` with :math:`\operatorname{vec}_4(hq) = \overset{+}{H}_4(h)\operatorname{vec}_4(q)`."""
    x = _dq(x)
    return _matrix(_h4(x._q[:4], True), x)


def haminus4(x):
    r"""Matrix :math:`\overset{-}{H}_4(h)` with :math:`\operatorname{vec}_4(qh) = \overset{-}{H}_4(h)\operatorname{vec}_4(q)`."""
    x = _dq(x)
    return _matrix(_h4(x._q[:4], False), x)


def _h8(x: DQ, plus):
    p, d = _h4(x._q[:4], plus), _h4(x._q[4:], plus)
    zeros = [0, 0, 0, 0]
    return _matrix([row + zeros for row in p] + [rd + rp for rd, rp in zip(d, p)], x)


def hamiplus8(x):
    r"""Matrix :math:`\overset{+}{H}_8(\underline{h})` with :math:`\operatorname{vec}_8(\underline{h}\,\underline{q}) = \overset{+}{H}_8(\underline{h})\operatorname{vec}_8(\underline{q})`."""
    return _h8(_dq(x), True)


def haminus8(x):
    r"""Matrix :math:`\overset{-}{H}_8(\underline{h})` with :math:`\operatorname{vec}_8(\underline{q}\,\underline{h}) = \overset{-}{H}_8(\underline{h})\operatorname{vec}_8(\underline{q})`."""
    return _h8(_dq(x), False)


def dot(a, b) -> DQ:
    r"""Dot product :math:`-\tfrac{1}{2}(\underline{a}\underline{b} + \underline{b}\underline{a})` (of pure dual quaternions)."""
    a, b = _dq(a, "a"), _dq(b, "b")
    return -(a * b + b * a) / 2


def cross(a, b) -> DQ:
    r"""Cross product :math:`\tfrac{1}{2}(\underline{a}\underline{b} - \underline{b}\underline{a})` (of pure dual quaternions)."""
    a, b = _dq(a, "a"), _dq(b, "b")
    return (a * b - b * a) / 2


def Ad(x, y) -> DQ:
    r"""Adjoint :math:`\underline{x}\,\underline{y}\,\underline{x}^*`."""
    x, y = _dq(x), _dq(y, "y")
    return x * y * x.conj()


def Adsharp(x, y) -> DQ:
    r"""Sharp adjoint :math:`\underline{x}^\sharp\,\underline{y}\,\underline{x}^*`."""
    x, y = _dq(x), _dq(y, "y")
    return x.sharp() * y * x.conj()
