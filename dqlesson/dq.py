r"""Dual quaternion algebra for numbers and sympy symbols alike.

A dual quaternion is :math:`\underline{h} = h_0 + h_1\hat{\imath} + h_2\hat{\jmath} + h_3\hat{k}
+ \varepsilon\,(h_4 + h_5\hat{\imath} + h_6\hat{\jmath} + h_7\hat{k})` with
:math:`\hat{\imath}^2 = \hat{\jmath}^2 = \hat{k}^2 = \hat{\imath}\hat{\jmath}\hat{k} = -1` and
:math:`\varepsilon^2 = 0`, :math:`\varepsilon \neq 0`.

Names, conventions and branch choices follow DQ Robotics (``dqrobotics`` on PyPI), so the
code of the course reads like the lesson and gives the same numbers; code written for
``from dqrobotics import *`` runs on ``from dqlesson import *`` where it uses dual quaternions:

>>> from dqlesson import DQ, i_, j_, k_, E_, translation
>>> x = (1 + 0.5 * E_ * (2 * i_)) * k_          # translate 2 along x, then rotate by pi
>>> translation(x)
2i

The eight coefficients may be Python numbers, numpy floats or sympy expressions; the same
source computes with ``theta = 0.3`` and with ``theta = sympy.Symbol('theta1')``.

One tolerance, :data:`DQ_threshold` (1e-12, as in DQ Robotics), decides "is zero" and
"is unit" for numbers; sympy's simplification decides it for symbols.

Where this module departs from DQ Robotics, it is to be right where DQ Robotics is not:

* the rotation angle is :math:`\phi = 2\operatorname{atan2}(\|\operatorname{Im}P\|, \operatorname{Re}P)`
  in :math:`[0, 2\pi]` and the axis :math:`\operatorname{Im}P/\|\operatorname{Im}P\|`, accurate
  for rotations near 0 and near :math:`2\pi` (DQ Robotics' ``2*acos`` loses half the digits
  there, and gives the axis 0 for ``DQ([-1])``; here it is :math:`\hat{k}` and
  ``exp(log(x)) == x`` holds for every unit ``x``);
* ``norm``, ``inv`` and ``normalize`` scale by a power of two before squaring, so
  ``normalize(DQ([1e200]))`` is 1 and ``inv(DQ([1e200]))`` is 1e-200 (DQ Robotics: 0 and 0);
* NaN is never zero, unit or equal to anything (DQ Robotics: ``DQ([nan]) == 1``);
  an infinite coefficient equals only the same infinity, is never unit, and is refused with a
  ``ValueError`` by the operations that divide by a norm or take its sine (``inv``,
  ``normalize``, ``exp``); arithmetic and ``norm`` follow IEEE floats;
* only an exact zero is refused as a divisor (``DQ(1)/1e-13`` is 1e13).

A DQ Robotics ``DQ`` is accepted wherever a dual quaternion is (its ``vec8()`` is read:
:func:`as_dq`); a translation is read from either by :func:`pure_quaternion_xyz`, the one
reader of "a pure quaternion" in the package (the controllers and the homework checks use it).
"""
from __future__ import annotations

import functools
import math
import numbers

import numpy as np

from .symbolic import functions_for, is_sympy, sympy

__all__ = [
    "DQ", "DQ_threshold", "i_", "j_", "k_", "E_",
    "P", "D", "Re", "Im", "conj", "sharp", "norm", "normalize", "inv", "translation",
    "rotation", "rotation_axis", "rotation_angle", "log", "exp", "pow", "tplus", "pinv",
    "dec_mult", "vec3", "vec4", "vec6", "vec8", "hamiplus4", "haminus4", "hamiplus8",
    "haminus8", "crossmatrix4", "generalized_jacobian", "Q4", "Q8", "C4", "C8", "dot",
    "cross", "Ad", "Adsharp", "is_unit", "is_pure", "is_real", "is_real_number",
    "is_quaternion", "is_pure_quaternion", "is_line", "is_plane", "known_unit", "as_dq", "pure_quaternion_xyz",
]

#: The single tolerance of the algebra: coefficients closer than this are equal.
DQ_threshold = 1e-12

#: Which of the eight coefficients a vector of each size holds (DQ(v) inverts vec1..vec8).
_VEC_INDICES = {1: (0,), 3: (1, 2, 3), 4: (0, 1, 2, 3), 6: (1, 2, 3, 5, 6, 7), 8: tuple(range(8))}
#: The keyword names of the eight coefficients in DQ Robotics' constructor.
_COEFFICIENT_NAMES = ("q0", "q1", "q2", "q3", "e0", "e1", "e2", "e3")


def _is_symbolic(c) -> bool:
    return is_sympy(c)


def _coerce(c):
    """One coefficient: a sympy expression, or a plain Python int/float."""
    if type(c) is float or type(c) is int:  # the common case, before the slower ABC checks
        return c
    if is_sympy(c, "Expr"):
        return c
    if isinstance(c, (bool, np.bool_)):
        raise TypeError(f"a dual quaternion coefficient must be a real number or a sympy "
                        f"expression, not the bool {c!r}")
    if isinstance(c, numbers.Integral):
        return int(c)
    if isinstance(c, numbers.Real):
        return float(c)
    if isinstance(c, (list, tuple, np.ndarray)) or is_sympy(c, "MatrixBase"):
        raise ValueError(f"a dual quaternion coefficient must be one number, not the nested {c!r}")
    raise TypeError(
        f"a dual quaternion coefficient must be a real number or a sympy expression, "
        f"not {c!r} of type {type(c).__name__}")


def _coefficients(v) -> list:
    """The coefficients of a scalar or of a vector of shape (n,) or (n, 1), coerced."""
    matrix = is_sympy(v, "MatrixBase")
    if (isinstance(v, numbers.Number) or is_sympy(v)) and not matrix:
        values, shape = [v], ()
    elif matrix:
        values, shape = list(v), v.shape
    else:
        array = np.asarray(v, dtype=object)
        values, shape = list(array.ravel()), array.shape
    if len(shape) > 2 or (len(shape) == 2 and shape[1] != 1):
        raise ValueError(f"DQ takes a vector of shape (n,) or (n, 1), not an array of shape {shape}: {v!r}")
    return [_coerce(c) for c in values]


def _from_keywords(args, kwargs) -> tuple:
    """DQ Robotics' keyword forms ``DQ(v=...)`` and ``DQ(q0=..., ..., e3=...)`` as positional ones."""
    if "v" in kwargs:
        if args or len(kwargs) > 1:
            raise TypeError(f"DQ(v=...) takes no other argument, got {args!r} and {kwargs!r}")
        return (kwargs["v"],)
    names = _COEFFICIENT_NAMES[len(args):]
    if set(kwargs) != set(names):
        raise TypeError(f"DQ() takes all eight coefficients {', '.join(_COEFFICIENT_NAMES)}, by "
                        f"position or by name; got {len(args)} by position and {sorted(kwargs)} by name")
    return (*args, *(kwargs[name] for name in names))


def _from_sympy_number(c):
    """After substitution, turn sympy numbers back into Python numbers."""
    if is_sympy(c) and c.is_number:
        if c.is_Integer:
            return int(c)
        value = complex(c)
        if abs(value.imag) <= DQ_threshold * max(1.0, abs(value.real)):
            return float(value.real)
    return c


def _is_zero(c) -> bool:
    """Zero within the tolerance (numbers) or provably zero (symbols); NaN is never zero."""
    if _is_symbolic(c):
        if c.is_number:
            return abs(complex(c)) < DQ_threshold
        if c.is_zero is not None:
            return bool(c.is_zero)
        return sympy.simplify(c) == 0
    return abs(c) < DQ_threshold


def _is_exact_zero(c) -> bool:
    """Exactly zero (numbers) or known to be zero (symbols): what may not divide."""
    return c.is_zero is True if _is_symbolic(c) else c == 0


def _equal(a, b) -> bool:
    """Equal within the tolerance; an infinity equals only itself, NaN nothing."""
    return (not _is_symbolic(a) and not _is_symbolic(b) and a == b) or _is_zero(a - b)


class DQ:
    r"""A dual quaternion with eight coefficients (numbers or sympy expressions).

    As in DQ Robotics, ``DQ()`` is zero, ``DQ(q0, q1, q2, q3, e0, e1, e2, e3)`` takes the eight
    coefficients (also by these names), and ``DQ(v)`` (also ``DQ(v=...)``) takes a vector of
    1, 3, 4, 6 or 8 coefficients, shape (n,) or (n, 1): a real number ``[a]``, a pure
    quaternion ``[x, y, z]``, a quaternion ``[w, x, y, z]``, a pure dual quaternion
    ``[x, y, z, x', y', z']`` or a dual quaternion ``[w, x, y, z, w', x', y', z']``
    (the inverse of ``vec3``, ``vec4``, ``vec6``, ``vec8``). Beyond DQ Robotics, a bare scalar
    is a real number and a ``DQ`` is copied. Other numbers of positional coefficients are
    refused, as DQ Robotics refuses them: ``DQ(1, 2, 3)`` would read as ``1 + 2i + 3j`` in C++
    but ``DQ([1, 2, 3])`` is the pure quaternion ``i + 2j + 3k``.

    >>> DQ([1, 2, 3])
    i + 2j + 3k
    >>> DQ(1, 2, 3, 4, 5, 6, 7, 8) == DQ([1, 2, 3, 4, 5, 6, 7, 8])
    True
    >>> DQ([[1], [2], [3], [4]])
    1 + 2i + 3j + 4k
    >>> DQ(1, 2, 3, 4)
    Traceback (most recent call last):
    ...
    TypeError: DQ() takes no coefficient, one vector, or eight coefficients, but 4 were given: (1, 2, 3, 4); for a vector of coefficients write DQ([1, 2, 3, 4])
    >>> DQ([[1, 2], [3, 4]])
    Traceback (most recent call last):
    ...
    ValueError: DQ takes a vector of shape (n,) or (n, 1), not an array of shape (2, 2): [[1, 2], [3, 4]]
    """

    __slots__ = ("_q", "_unit")
    # numpy scalars defer to our reflected operators instead of building object arrays.
    __array_ufunc__ = None
    __hash__ = None

    def __init__(self, *args, **kwargs):
        if kwargs:
            args = _from_keywords(args, kwargs)
        if len(args) == 1 and isinstance(args[0], DQ):
            self._q, self._unit = args[0]._q, args[0]._unit
            return
        if len(args) == 1 and _is_foreign_dq(args[0]):
            args = (_foreign_coefficients(args[0]),)
        if len(args) == 8:
            values = [_coerce(c) for c in args]
        elif len(args) <= 1:
            values = _coefficients(args[0] if args else 0)
        else:
            hint = (f"; for a vector of coefficients write DQ({list(args)!r})"
                    if all(isinstance(c, numbers.Number) or is_sympy(c, "Expr") for c in args) else "")
            raise TypeError(f"DQ() takes no coefficient, one vector, or eight coefficients, but "
                            f"{len(args)} were given: {args!r}{hint}")
        indices = _VEC_INDICES.get(len(values))
        if indices is None:
            raise ValueError(
                f"DQ takes 1, 3, 4, 6 or 8 coefficients, but {len(values)} were given: {values!r}")
        q = [0] * 8
        for i, c in zip(indices, values):
            q[i] = c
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
        """The eight coefficients (``vec8``), read-only; assign eight new ones to ``q`` (DQ Robotics).

        >>> x = DQ([1, 2, 3])
        >>> x.q = [1, 0, 0, 0, 0, 0.5, 0, 0]
        >>> x
        1 + E*(0.5i)
        """
        if self.is_symbolic:
            return sympy.ImmutableMatrix(self._q)
        v = self.vec8()
        v.flags.writeable = False
        return v

    @q.setter
    def q(self, value):
        if any(self is c for c in (i_, j_, k_, E_)):
            raise AttributeError(f"{self!r} is one of the constants i_, j_, k_, E_ and cannot be changed")
        values = _coefficients(value)
        if len(values) != 8:
            raise ValueError(f"q takes exactly 8 coefficients, but {len(values)} were given: {values!r}")
        self._q = tuple(values)
        self._unit = False

    @property
    def is_symbolic(self) -> bool:
        """True if any coefficient is a sympy expression."""
        for c in self._q:                       # plain numbers first: the common case, before isinstance
            if type(c) is not float and type(c) is not int and _is_symbolic(c):
                return True
        return False

    @property
    def free_symbols(self):
        return set().union(*(c.free_symbols for c in self._q if _is_symbolic(c)))

    def _vec(self, size):
        values = [self._q[i] for i in _VEC_INDICES[size]]
        if any(_is_symbolic(c) for c in values):
            return sympy.Matrix(values)
        return np.array(values, dtype=float)

    def vec3(self):
        """Coefficients of î, ĵ, k̂ of the primary part: shape (3,)."""
        return self._vec(3)

    def vec4(self):
        """Coefficients of the primary part (1, î, ĵ, k̂): shape (4,)."""
        return self._vec(4)

    def vec6(self):
        """Imaginary coefficients of the primary then of the dual part: shape (6,)."""
        return self._vec(6)

    def vec8(self):
        """All eight coefficients, primary then dual part: shape (8,)."""
        return self._vec(8)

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
        if type(other) is float or type(other) is int:  # the common case, before the slower ABC checks
            return DQ._make((other, 0, 0, 0, 0, 0, 0, 0))
        if (isinstance(other, numbers.Real) or is_sympy(other, "Expr")) and not isinstance(other, (bool, np.bool_)):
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

    __rmul__ = __mul__  # only ever called with a scalar on the left, and scalars commute

    def __truediv__(self, other):
        """Division by a scalar; only an exact zero (or a provably zero symbol) is refused.

        >>> DQ(1) / 1e-13 == 1e13
        True
        """
        if isinstance(other, DQ):
            raise TypeError("a dual quaternion can only be divided by a scalar; "
                            "multiply by inv(y) to divide by the dual quaternion y")
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        s = o._q[0]
        if _is_exact_zero(s):
            raise ZeroDivisionError(f"division of a dual quaternion by {other!r}")
        return DQ._make(a / s for a in self._q)

    def __eq__(self, other):
        o = DQ._as_dq(other)
        if o is None:
            return NotImplemented
        return all(_equal(a, b) for a, b in zip(self._q, o._q))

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

    def to_string(self) -> str:
        """The text of the dual quaternion, as ``repr`` (DQ Robotics' name)."""
        return repr(self)

    def _repr_latex_(self):
        return "$" + self.latex() + "$"

    def latex(self) -> str:
        r"""LaTeX in the course's notation: :math:`\hat{\imath}, \hat{\jmath}, \hat{k}, \varepsilon`."""
        return _format(self._q, _latex_coefficient,
                       ("", r"\hat{\imath}", r"\hat{\jmath}", r"\hat{k}"),
                       r"\varepsilon\left({}\right)")

    def _sympy_(self):
        raise sympy.SympifyError(self)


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
        if unit and symbolic and is_sympy(c, "Add"):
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
# DQ Robotics also has them as class attributes: DQ.i, DQ.j, DQ.k, DQ.E.
DQ.i, DQ.j, DQ.k, DQ.E = i_, j_, k_, E_


# ---------------------------------------------------------------------- helpers
def _dq(x, name="dq") -> DQ:
    value = as_dq(x)
    if value is None:
        raise TypeError(f"{name} must be a DQ, not {type(x).__name__} {x!r}")
    return value


def _is_foreign_dq(x) -> bool:
    """True for another library's dual quaternion: DQ Robotics' ``DQ`` (a type named DQ with ``vec8()``)."""
    return type(x).__name__ == "DQ" and not isinstance(x, DQ) and callable(getattr(x, "vec8", None))


def _foreign_coefficients(x) -> list:
    values = list(np.asarray(x.vec8(), dtype=object).ravel())
    if len(values) != 8:
        raise ValueError(f"{type(x).__name__}.vec8() gave {len(values)} coefficients, expected 8: {x!r}")
    return values


def as_dq(value):
    """``value`` as a dqlesson :class:`DQ` if it is a dual quaternion — dqlesson's or DQ Robotics' —
    else None (numbers and arrays are not read here: use ``DQ(...)`` for them).

    >>> as_dq(i_) is i_, as_dq([0, 1, 0]) is None
    (True, True)
    """
    if isinstance(value, DQ):
        return value
    return DQ(_foreign_coefficients(value)) if _is_foreign_dq(value) else None


def pure_quaternion_xyz(value):
    r"""The x, y, z [same unit as ``value``] of a numeric pure quaternion :math:`x\hat{\imath} + y\hat{\jmath} + z\hat{k}`.

    The one reader of "a translation given as a dual quaternion": the controllers, the
    homework checks and :func:`is_pure_quaternion` decide with it.

    Parameters
    ----------
    value : DQ, a DQ Robotics DQ, or 8 coefficients (numbers)

    Returns
    -------
    numpy.ndarray (3,) or None
        The î, ĵ, k̂ coefficients of the primary part if the real part and the whole dual
        part are zero within :data:`DQ_threshold` (absolute, the algebra's one tolerance), else
        None (also for NaN).

    Raises
    ------
    TypeError
        For a dual quaternion with symbolic coefficients (substitute numbers first).

    >>> pure_quaternion_xyz(i_ + 2 * j_), pure_quaternion_xyz(1 + i_)
    (array([1., 2., 0.]), None)
    """
    x = as_dq(value)
    if x is None:
        if np.size(value) != 8:
            raise ValueError(f"pure_quaternion_xyz takes a dual quaternion or 8 coefficients, got {value!r}")
        x = DQ(value)
    if x.is_symbolic:
        raise TypeError(f"pure_quaternion_xyz needs numbers, got the symbolic {x!r}: substitute the joint values")
    q = x._q
    if abs(q[0]) < DQ_threshold and all(abs(c) < DQ_threshold for c in q[4:]):
        return np.array(q[1:4], dtype=float)
    return None


def _require_unit(x: DQ, operation: str):
    if not is_unit(x):
        raise ValueError(
            f"{operation}() needs a unit dual quaternion (norm 1 within {DQ_threshold:g}), "
            f"but the given one has norm {norm(x)!r}: {x!r}")


def _require_finite(x: DQ, operation: str):
    bad = [c for c in x._q if not _is_symbolic(c) and not math.isfinite(c)]
    if bad:
        raise ValueError(f"{operation}() needs finite coefficients, got {bad[0]!r} in {x!r}")


def _require_nonzero_primary(x: DQ, operation: str):
    if all(_is_exact_zero(c) for c in x._q[:4]):
        raise ValueError(f"{operation}() needs a dual quaternion with a non-zero primary part, got {x!r}")


def _scaled(values, symbolic):
    """``(s, values / s)`` with ``s`` a power of two that brings the largest magnitude near 1.

    Dividing by a power of two is exact, so squares of the scaled values neither overflow nor
    underflow and the results equal the unscaled ones wherever those are representable.
    Symbolic (``symbolic`` true: sympy keeps its exact forms), zero or non-finite values are
    returned as they are, with ``s = 1``.
    """
    largest = 0 if symbolic else max(abs(c) for c in values)
    if largest == 0 or not math.isfinite(largest):
        return 1, list(values)
    exponent = min(max(math.frexp(largest)[1], -1000), 1000)
    inverse = math.ldexp(1.0, -exponent)
    return math.ldexp(1.0, exponent), [c * inverse for c in values]


def _dot(a, b):
    return sum(u * v for u, v in zip(a, b))


def _length(values, symbolic):
    """Euclidean length, without overflow or underflow for numbers."""
    s, u = _scaled(values, symbolic)
    return s * (sympy if symbolic else math).sqrt(_dot(u, u))


def _norm_parts(x: DQ):
    r"""``(‖P‖, <P, D>/‖P‖)``: primary and dual part of the norm, not rounded to the tolerance."""
    symbolic = x.is_symbolic
    sp, p = _scaled(x._q[:4], symbolic)
    sd, d = _scaled(x._q[4:], symbolic)
    n = (sympy if symbolic else math).sqrt(_dot(p, p))
    return sp * n, sd * (_dot(p, d) / n)


def _half_angle_and_axis(x: DQ):
    r"""``(φ/2, n)`` of a unit dual quaternion: :math:`\operatorname{atan2}(\|\operatorname{Im}P\|, \operatorname{Re}P)`
    in [0, π] and :math:`\operatorname{Im}P/\|\operatorname{Im}P\|` (:math:`\hat{k}` when Im P is zero)."""
    q = x._q
    s = _length(q[1:4], x.is_symbolic)
    half = functions_for(x).atan2(s, q[0])
    if _is_exact_zero(s):
        return half, DQ(k_)
    return half, DQ._make((0, q[1] / s, q[2] / s, q[3] / s, 0, 0, 0, 0))


def _translation(x: DQ) -> DQ:
    # D P* before the factor 2, so that 2 D cannot overflow to inf and make inf*0 = nan.
    return 2 * (x.D() * x.P().conj())


def _tplus(x: DQ) -> DQ:
    return x * x.P().conj()


# ---------------------------------------------------------------------- free functions
def P(dq):
    """Primary part."""
    return _dq(dq).P()


def D(dq):
    """Dual part."""
    return _dq(dq).D()


def Re(dq):
    """Real part."""
    return _dq(dq).Re()


def Im(dq):
    """Imaginary part."""
    return _dq(dq).Im()


def conj(dq):
    """Conjugate."""
    return _dq(dq).conj()


def sharp(dq):
    """Sharp conjugate."""
    return _dq(dq).sharp()


def vec3(dq):
    """Imaginary primary coefficients (3,)."""
    return _dq(dq).vec3()


def vec4(dq):
    """Primary coefficients (4,)."""
    return _dq(dq).vec4()


def vec6(dq):
    """Imaginary coefficients (6,)."""
    return _dq(dq).vec6()


def vec8(dq):
    """All coefficients (8,)."""
    return _dq(dq).vec8()


def norm(dq) -> DQ:
    r"""Norm :math:`\|\underline{h}\| = \sqrt{\underline{h}^*\underline{h}}`, a dual number.

    Its primary part is :math:`\|P(\underline{h})\|` and its dual part
    :math:`\langle P(\underline{h}), D(\underline{h})\rangle / \|P(\underline{h})\|`; as in
    DQ Robotics, a dual quaternion with zero primary part (within the tolerance) has norm 0,
    and parts below the tolerance are set to zero.

    >>> norm(DQ([0, 3, 4, 0]))
    5
    >>> norm(DQ([3e200, 4e200, 0, 0]))
    5e+200
    >>> norm(DQ([1e-13]))
    0
    """
    x = _dq(dq)
    if all(_is_zero(c) for c in x._q[:4]):
        return DQ(0)
    primary, dual = _norm_parts(x)
    if not x.is_symbolic:
        primary = 0.0 if abs(primary) < DQ_threshold else primary
        dual = 0.0 if abs(dual) < DQ_threshold else dual
    return DQ._make((primary, 0, 0, 0, dual, 0, 0, 0))


def is_unit(dq) -> bool:
    """True if ``norm(dq) == 1`` (within the tolerance, or provably for symbols); never with NaN.

    Numbers are always measured (a product of many unit dual quaternions that has drifted
    past :data:`DQ_threshold` is not unit); for symbols, a dual quaternion made by
    :func:`known_unit` (or a product of such) is unit without the proof by simplification.

    >>> is_unit(DQ([0.6, 0, 0, 0.8])), is_unit(DQ([2])), is_unit(DQ([float('nan')] * 8))
    (True, False, False)
    """
    x = _dq(dq)
    if x.is_symbolic:
        return x._unit or _proved_unit(x._q)     # coefficients are numbers and sympy expressions: hashable
    if all(_is_zero(c) for c in x._q[:4]):
        return False                                  # norm 0
    primary, dual = _norm_parts(x)                    # norm(x) == 1, without building the dual number
    return abs(primary - 1) < DQ_threshold and abs(dual) < DQ_threshold


@functools.lru_cache(maxsize=256)
def _proved_unit(q) -> bool:
    """Whether the symbolic coefficients ``q`` (8) have norm 1, proved by simplification.

    Remembered: a loop that builds the same pose again (a robot's ``fkm`` called with the same
    symbols, as a check does many times) pays for the proof once, not every call."""
    n0 = sympy.trigsimp(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    n4 = sympy.trigsimp(q[0] * q[4] + q[1] * q[5] + q[2] * q[6] + q[3] * q[7])
    return _is_zero(n0 - 1) and _is_zero(n4)


def known_unit(dq) -> DQ:
    r"""``dq`` declared a unit dual quaternion by construction (a rotation :math:`\cos\frac{\theta}{2} + \hat{k}\sin\frac{\theta}{2}`,
    a translation :math:`1 + \frac{1}{2}\varepsilon\boldsymbol t`, their products).

    For symbolic coefficients :func:`is_unit` (and every operation that requires a unit
    argument) then trusts the declaration instead of proving :math:`\|\underline{x}\| = 1` by
    simplification, which can be slow or fail; products of declared factors stay declared.
    For numbers the declaration changes nothing: they are always measured.

    Returns
    -------
    DQ
        A new dual quaternion with the coefficients of ``dq``.

    >>> theta = sympy.Symbol("theta", real=True)
    >>> is_unit(known_unit(sympy.cos(theta / 2) + k_ * sympy.sin(theta / 2)))
    True
    """
    x = _dq(dq)
    return DQ._make(x._q, unit=True)


def is_pure(dq) -> bool:
    """True if the real parts of the primary and the dual part are zero.

    >>> is_pure(i_ + E_ * j_), is_pure(1 + i_)
    (True, False)
    """
    return Re(_dq(dq)) == 0


def is_real(dq) -> bool:
    """True if the imaginary parts (of primary and dual part) are zero.

    >>> is_real(DQ([1, 0, 0, 0, 2, 0, 0, 0])), is_real(k_)
    (True, False)
    """
    return Im(_dq(dq)) == 0


def is_real_number(dq) -> bool:
    """True if the imaginary parts and the dual part are zero: a plain number.

    >>> is_real_number(DQ([3])), is_real_number(DQ([1, 0, 0, 0, 2, 0, 0, 0]))
    (True, False)
    """
    return is_real(dq) and is_quaternion(dq)


def is_quaternion(dq) -> bool:
    """True if the dual part is zero.

    >>> is_quaternion(DQ([1, 2, 3, 4])), is_quaternion(1 + E_)
    (True, False)
    """
    return D(_dq(dq)) == 0


def is_pure_quaternion(dq) -> bool:
    """True if pure and a quaternion: a vector :math:`x\\hat{\\imath} + y\\hat{\\jmath} + z\\hat{k}`
    (for numbers, exactly when :func:`pure_quaternion_xyz` reads one).

    >>> is_pure_quaternion(DQ([1, 2, 3])), is_pure_quaternion(DQ([1, 2, 3, 4, 5, 6]))
    (True, False)
    """
    x = _dq(dq)
    if not x.is_symbolic:
        return pure_quaternion_xyz(x) is not None
    return is_pure(x) and is_quaternion(x)


def is_line(dq) -> bool:
    r"""True for a Plücker line :math:`\boldsymbol{l} + \varepsilon\,\boldsymbol{m}`: pure and unit.

    >>> is_line(j_ + E_ * k_), is_line(j_ + E_ * j_)
    (True, False)
    """
    return is_unit(dq) and is_pure(dq)


def is_plane(dq) -> bool:
    r"""True for a plane :math:`\boldsymbol{n} + \varepsilon d`: unit with a real dual part.

    >>> is_plane(k_ + E_ * 2), is_plane(k_ + E_ * i_)
    (True, False)
    """
    return is_unit(dq) and is_real(D(dq))


def inv(dq) -> DQ:
    r"""Inverse :math:`\underline{h}^{-1} = \underline{h}^* (\underline{h}\underline{h}^*)^{-1}`.

    Raises ``ValueError`` when the primary part is exactly zero (no inverse exists) or a
    coefficient is not finite. Numbers are scaled first, so large and small ones do not
    overflow: DQ Robotics gives 0 here.

    >>> inv(DQ([1e200])) == 0, float(inv(DQ([1e200])).q[0])  # 0 within the tolerance, yet exact
    (True, 1e-200)
    >>> inv(E_)
    Traceback (most recent call last):
    ...
    ValueError: inv() needs a dual quaternion with a non-zero primary part, got E*(1)
    """
    x = _dq(dq)
    _require_nonzero_primary(x, "inv")
    _require_finite(x, "inv")
    sp, p = _scaled(x._q[:4], x.is_symbolic)
    sd, d = _scaled(x._q[4:], x.is_symbolic)
    a, b = _dot(p, p), 2 * _dot(p, d)
    # (P + E D)^-1 = P*/a + E (D*/a - P* b/a^2) / scale, with a = |P|^2 and b = 2 <P, D>
    signs = (1, -1, -1, -1)
    primary = [s * c / a / sp for s, c in zip(signs, p)]
    dual = [s * (e / a - c * b / a ** 2) * sd / sp / sp for s, c, e in zip(signs, p, d)]
    return DQ._make(primary + dual)


def normalize(dq) -> DQ:
    """``dq * inv(norm(dq))``: the unit dual quaternion in the direction of dq.

    Scaled first and with the norm not rounded to the tolerance, so it is unit for any
    non-zero finite primary part, however large or small.

    >>> normalize(DQ([1e200, 0, 0, 0]))
    1
    >>> normalize(DQ([0, 0, 3e-14, 4e-14]))
    0.6j + 0.8k
    """
    x = _dq(dq)
    _require_nonzero_primary(x, "normalize")
    _require_finite(x, "normalize")
    s, _ = _scaled(x._q[:4], x.is_symbolic)
    y = x / s if s != 1 else x
    primary, dual = _norm_parts(y)
    return y * inv(DQ._make((primary, 0, 0, 0, dual, 0, 0, 0)))


def translation(dq) -> DQ:
    r"""Translation :math:`\boldsymbol{t} = 2\,D(\underline{x})\,P(\underline{x})^*` of a unit dual quaternion.

    >>> translation(1 + E_ * 0.5 * (3 * j_))
    3j
    """
    x = _dq(dq)
    _require_unit(x, "translation")
    return _translation(x)


def rotation(dq) -> DQ:
    """Rotation (the primary part) of a unit dual quaternion.

    >>> rotation(k_ * (1 + E_ * 0.5 * i_))
    k
    """
    x = _dq(dq)
    _require_unit(x, "rotation")
    return x.P()


def rotation_angle(dq):
    r"""Rotation angle :math:`\phi = 2\operatorname{atan2}(\|\operatorname{Im}P\|, \operatorname{Re}P)` in [0, 2π].

    Equal to DQ Robotics' :math:`2\arccos(\operatorname{Re}P)` (same range), but accurate also
    for angles near 0 and 2π. A float for numbers, a sympy expression for symbols.

    >>> rotation_angle(DQ([math.cos(0.3), 0, 0, math.sin(0.3)]))
    0.6
    >>> rotation_angle(DQ([-1]))  # the rotation by 2*pi
    6.283185307179586
    """
    x = _dq(dq)
    _require_unit(x, "rotation_angle")
    return 2 * _half_angle_and_axis(x)[0]


def rotation_axis(dq) -> DQ:
    r"""Rotation axis :math:`\boldsymbol{n} = \operatorname{Im}(P)/\|\operatorname{Im}(P)\|`, a unit pure quaternion.

    As in DQ Robotics, the axis of a zero rotation is :math:`\hat{k}` (a convention); so is the
    axis of ``DQ([-1])``, the rotation by 2π (DQ Robotics gives 0 there).

    >>> rotation_axis(DQ([math.cos(3.1), 0, -math.sin(3.1), 0]))
    -j
    >>> rotation_axis(DQ([1])), rotation_axis(DQ([-1]))
    (k, k)
    """
    x = _dq(dq)
    _require_unit(x, "rotation_axis")
    return _half_angle_and_axis(x)[1]


def log(dq) -> DQ:
    r"""Logarithm :math:`\log\underline{x} = \tfrac{\phi}{2}\boldsymbol{n} + \varepsilon\tfrac{1}{2}\boldsymbol{t}` of a unit dual quaternion.

    A pure dual quaternion (the real parts are exactly zero; DQ Robotics keeps the rounding
    residue of the translation's real part there), with ``exp(log(x)) == x``:

    >>> x = DQ([-1, 0, 0, 1e-17]) * (1 + E_ * 0.15 * i_)  # a rotation by almost 2*pi
    >>> log(x)
    3.14159k + E*(0.15i)
    >>> exp(log(x)) == x
    True
    """
    x = _dq(dq)
    _require_unit(x, "log")
    half, axis = _half_angle_and_axis(x)
    p = half * axis
    d = _translation(x) / 2
    return DQ._make((0, *p._q[1:4], 0, *d._q[1:4]))


def exp(dq) -> DQ:
    r"""Exponential of a pure dual quaternion :math:`\underline{h} = \boldsymbol{a} + \varepsilon\boldsymbol{b}`:
    :math:`\boldsymbol{r} + \varepsilon\,\boldsymbol{b}\boldsymbol{r}` with
    :math:`\boldsymbol{r} = \cos\phi + \tfrac{\sin\phi}{\phi}\boldsymbol{a}`, :math:`\phi = \|\boldsymbol{a}\|`.

    >>> exp(0.5 * math.pi * k_)
    k
    """
    x = _dq(dq)
    if not is_pure(x):
        raise ValueError(f"exp() is defined for pure dual quaternions (zero real parts), got {x!r}")
    _require_finite(x, "exp")
    fn = functions_for(x)
    a = x.P()
    phi = _length(a._q[:4], x.is_symbolic)
    if _is_exact_zero(phi):
        r = DQ(1)
    else:
        r = fn.cos(phi) + (fn.sin(phi) / phi) * a
    return r + E_ * x.D() * r


def pow(dq, a) -> DQ:
    r"""Power :math:`\underline{x}^a = \exp(a\log\underline{x})` of a unit dual quaternion (a real ``a``).

    As in DQ Robotics, with this logarithm the power turns by :math:`a\phi` about the same
    axis and translates by :math:`a\boldsymbol{t}`:

    >>> x = k_ * (1 + E_ * 0.5 * i_)        # 1 along x after a half turn about z
    >>> rotation_angle(pow(x, 0.5)), translation(pow(x, 0.5)) == translation(x) / 2
    (1.5707963267948966, True)
    """
    x = _dq(dq)
    if not (isinstance(a, numbers.Real) or is_sympy(a, "Expr")) or isinstance(a, (bool, np.bool_)):
        raise TypeError(f"pow() takes a real exponent (a number or a sympy expression), not {a!r}")
    return exp(a * log(x))


def tplus(dq) -> DQ:
    r""":math:`\underline{x}\,P(\underline{x})^*`: the translation part :math:`1 + \tfrac{1}{2}\varepsilon\boldsymbol{t}` of a unit dual quaternion.

    >>> tplus(k_ * (1 + E_ * 0.5 * i_))
    1 + E*(-0.5i)
    """
    x = _dq(dq)
    _require_unit(x, "tplus")
    return _tplus(x)


def pinv(dq) -> DQ:
    r"""Inverse under the decompositional multiplication: :math:`(\underline{x}^{*+}\underline{x}^{+})^*\,\underline{x}^*`.

    >>> x = k_ * (1 + E_ * 0.5 * i_)
    >>> dec_mult(x, pinv(x)) == 1
    True
    """
    x = _dq(dq)
    _require_unit(x, "pinv")
    c = x.conj()
    return (_tplus(c) * _tplus(x)).conj() * c


def dec_mult(dq1, dq2) -> DQ:
    r"""Decompositional multiplication :math:`\underline{x}_2^{+}\underline{x}_1^{+}P(\underline{x}_2)P(\underline{x}_1)` of unit dual quaternions.

    Translations add in the fixed frame and rotations compose:

    >>> dec_mult(1 + E_ * 0.5 * i_, k_)    # 1 along x, then a half turn about z
    k + E*(-0.5j)
    >>> translation(_), rotation_angle(_)
    (i, 3.141592653589793)
    """
    a, b = _dq(dq1, "dq1"), _dq(dq2, "dq2")
    _require_unit(a, "dec_mult")
    _require_unit(b, "dec_mult")
    return _tplus(b) * _tplus(a) * b.P() * a.P()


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


def hamiplus4(dq):
    r"""Matrix :math:`\overset{+}{H}_4(h)` with :math:`\operatorname{vec}_4(hq) = \overset{+}{H}_4(h)\operatorname{vec}_4(q)`.

    ``dq`` is a quaternion (its primary part is used) or a dual quaternion; the matrix is a
    float array (4, 4) for numbers, a sympy Matrix for symbols, rows and columns in the order
    of ``vec4`` (1, î, ĵ, k̂).
    """
    x = _dq(dq)
    return _matrix(_h4(x._q[:4], True), x)


def haminus4(dq):
    r"""Matrix :math:`\overset{-}{H}_4(h)` with :math:`\operatorname{vec}_4(qh) = \overset{-}{H}_4(h)\operatorname{vec}_4(q)`.

    ``dq`` is a quaternion (its primary part is used) or a dual quaternion; the matrix is a
    float array (4, 4) for numbers, a sympy Matrix for symbols, rows and columns in the order
    of ``vec4`` (1, î, ĵ, k̂).
    """
    x = _dq(dq)
    return _matrix(_h4(x._q[:4], False), x)


def _h8(x: DQ, plus):
    p, d = _h4(x._q[:4], plus), _h4(x._q[4:], plus)
    zeros = [0, 0, 0, 0]
    return _matrix([row + zeros for row in p] + [rd + rp for rd, rp in zip(d, p)], x)


def hamiplus8(dq):
    r"""Matrix :math:`\overset{+}{H}_8(\underline{h})` with :math:`\operatorname{vec}_8(\underline{h}\,\underline{q}) = \overset{+}{H}_8(\underline{h})\operatorname{vec}_8(\underline{q})`.

    A float array (8, 8) for numbers, a sympy Matrix for symbols; rows and columns in the order
    of ``vec8`` (primary 1, î, ĵ, k̂, then dual 1, î, ĵ, k̂).
    """
    return _h8(_dq(dq), True)


def haminus8(dq):
    r"""Matrix :math:`\overset{-}{H}_8(\underline{h})` with :math:`\operatorname{vec}_8(\underline{q}\,\underline{h}) = \overset{-}{H}_8(\underline{h})\operatorname{vec}_8(\underline{q})`.

    A float array (8, 8) for numbers, a sympy Matrix for symbols; rows and columns in the order
    of ``vec8`` (primary 1, î, ĵ, k̂, then dual 1, î, ĵ, k̂).
    """
    return _h8(_dq(dq), False)


def crossmatrix4(dq):
    r"""Matrix :math:`\overline{S}(\boldsymbol{a})` with :math:`\operatorname{vec}_4(\boldsymbol{a}\times\boldsymbol{b}) = \overline{S}(\boldsymbol{a})\operatorname{vec}_4(\boldsymbol{b})`, shape (4, 4).

    The 3x3 cross-product matrix of :math:`\boldsymbol{a}`, bordered by zeros. Built, as in
    DQ Robotics, from the imaginary coefficients of the primary part (the real and the dual
    parts are not looked at).

    >>> crossmatrix4(i_) @ vec4(j_)
    array([0., 0., 0., 1.])
    """
    x = _dq(dq)
    _, a1, a2, a3 = x._q[:4]
    return _matrix([[0, 0, 0, 0],
                    [0, 0, -a3, a2],
                    [0, a3, 0, -a1],
                    [0, -a2, a1, 0]], x)


def generalized_jacobian(dq):
    r"""DQ Robotics' generalized Jacobian :math:`G(\underline{x})`, shape (8, 8).

    :math:`G = 2\begin{bmatrix} C_4\overset{-}{H}_4(D^*) & \overset{-}{H}_4(P^*) \\ \overset{-}{H}_4(P^*) & 0 \end{bmatrix}`:
    the geometric Jacobian is :math:`G(\underline{x})` times the dual quaternion Jacobian.

    >>> generalized_jacobian(DQ([1])).tolist()[4]
    [2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    """
    x = _dq(dq)
    c = x.conj()._q
    hp, hd = _h4(c[:4], False), _h4(c[4:], False)
    top_left = [hd[0]] + [[-e for e in row] for row in hd[1:]]  # C4 negates rows 1..3
    rows = [tl + p for tl, p in zip(top_left, hp)] + [p + [0, 0, 0, 0] for p in hp]
    return _matrix([[2 * e for e in row] for row in rows], x)


def _Q4(x: DQ):
    half, n = _half_angle_and_axis(x)
    theta = 1 if _is_exact_zero(half) else functions_for(x).sin(half) / half
    r, n = x._q[:4], n._q[1:4]
    gamma = r[0] - theta
    rows = [[-r[1], -r[2], -r[3]]]
    rows += [[gamma * n[i] * n[j] + (theta if i == j else 0) for j in range(3)] for i in range(3)]
    return _matrix(rows, x)


def Q4(dq):
    r"""Partial derivative of :math:`\operatorname{vec}_4(\boldsymbol{r})` with respect to :math:`\operatorname{vec}_3(\log\boldsymbol{r})`, shape (4, 3).

    For a unit quaternion :math:`\boldsymbol{r}` (Savino et al. 2020, eq. 22, as in DQ Robotics).

    >>> Q4(DQ([1]))
    array([[0., 0., 0.],
           [1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    x = _dq(dq)
    if not (is_unit(x) and is_quaternion(x)):
        raise ValueError(f"Q4() needs a unit quaternion (norm 1 and zero dual part), got {x!r}")
    return _Q4(x)


def Q8(dq):
    r"""Partial derivative of :math:`\operatorname{vec}_8(\underline{x})` with respect to :math:`\operatorname{vec}_6(\log\underline{x})`, shape (8, 6).

    For a unit dual quaternion :math:`\underline{x} = \boldsymbol{r} + \tfrac{1}{2}\varepsilon\boldsymbol{t}\boldsymbol{r}`:
    :math:`\begin{bmatrix} Q_4(\boldsymbol{r}) & 0 \\ \tfrac{1}{2}\overset{+}{H}_4(\boldsymbol{t})Q_4(\boldsymbol{r}) & \overset{-}{H}_4(\boldsymbol{r})\begin{bmatrix}0\\I_3\end{bmatrix} \end{bmatrix}`.

    >>> Q8(1 + E_ * 0.5 * i_).shape
    (8, 6)
    """
    x = _dq(dq)
    _require_unit(x, "Q8")
    r = x.P()
    q, h, m = _Q4(r), hamiplus4(_translation(x)), haminus4(r)
    if x.is_symbolic:  # a part may be numeric while another is symbolic
        q, h, m = (sympy.Matrix(a) for a in (q, h, m))
        return sympy.Matrix.vstack(sympy.Matrix.hstack(q, sympy.zeros(4, 3)),
                                   sympy.Matrix.hstack(h @ q / 2, m[:, 1:]))
    return np.block([[q, np.zeros((4, 3))], [h @ q / 2, m[:, 1:]]])  # H4-(r) [0; I3] = m[:, 1:]


def C4():
    r"""The conjugator :math:`C_4 = \operatorname{diag}(1, -1, -1, -1)`: :math:`\operatorname{vec}_4(h^*) = C_4\operatorname{vec}_4(h)`.

    >>> C4() @ vec4(DQ([1, 2, 3, 4]))
    array([ 1., -2., -3., -4.])
    """
    return np.diag([1.0, -1.0, -1.0, -1.0])


def C8():
    r"""The conjugator :math:`C_8 = \operatorname{diag}(C_4, C_4)`: :math:`\operatorname{vec}_8(\underline{h}^*) = C_8\operatorname{vec}_8(\underline{h})`.

    >>> C8().shape
    (8, 8)
    """
    return np.diag([1.0, -1.0, -1.0, -1.0] * 2)


def dot(dq1, dq2) -> DQ:
    r"""Dot product :math:`-\tfrac{1}{2}(\underline{a}\underline{b} + \underline{b}\underline{a})` (of pure dual quaternions)."""
    a, b = _dq(dq1, "dq1"), _dq(dq2, "dq2")
    return -(a * b + b * a) / 2


def cross(dq1, dq2) -> DQ:
    r"""Cross product :math:`\tfrac{1}{2}(\underline{a}\underline{b} - \underline{b}\underline{a})` (of pure dual quaternions)."""
    a, b = _dq(dq1, "dq1"), _dq(dq2, "dq2")
    return (a * b - b * a) / 2


def Ad(dq1, dq2) -> DQ:
    r"""Adjoint :math:`\underline{x}\,\underline{y}\,\underline{x}^*`."""
    x, y = _dq(dq1, "dq1"), _dq(dq2, "dq2")
    return x * y * x.conj()


def Adsharp(dq1, dq2) -> DQ:
    r"""Sharp adjoint :math:`\underline{x}^\sharp\,\underline{y}\,\underline{x}^*`."""
    x, y = _dq(dq1, "dq1"), _dq(dq2, "dq2")
    return x.sharp() * y * x.conj()


# ---------------------------------------------------------------------- methods
def _method(function):
    """``x.name(...)`` for the free function ``name(x, ...)``, as DQ Robotics has both."""
    def method(self, *args, **kwargs):
        return function(self, *args, **kwargs)
    method.__name__ = function.__name__
    method.__qualname__ = f"DQ.{function.__name__}"
    method.__doc__ = f"Method form of :func:`{function.__name__}`: ``x.{function.__name__}(...)`` is ``{function.__name__}(x, ...)``."
    return method


for _function in (norm, normalize, inv, translation, rotation, rotation_axis, rotation_angle,
                  log, exp, pow, tplus, pinv, hamiplus4, haminus4, hamiplus8, haminus8,
                  generalized_jacobian, Q4, Q8, Ad, Adsharp, is_unit, is_pure):
    setattr(DQ, _function.__name__, _method(_function))
DQ.T = DQ.tplus  # DQ Robotics' alias
del _function
