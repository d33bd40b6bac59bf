"""What a student's method returned, read as the numbers it is worth — never by its representation.

A translation may come back as a dqlesson ``DQ``, a DQ Robotics ``DQ``, three numbers in a
list, a numpy row or column, or a sympy matrix; numbers may be Python, numpy or sympy numbers
(a sympy ``Float`` made by ``sympy.cos(0.3)`` is a number: only free symbols make a value
symbolic). Singleton dimensions are squeezed. Each reader returns ``(value, None)`` or
``(None, what is wrong)`` in words a student can act on, and never raises: conversions that
could run the student's code (``__array__``, ``__float__``, ``vec8``) go through
:func:`~dqlesson.homework.fault.call`.
"""
from __future__ import annotations

import math

import numpy as np

from ..dq import DQ, pure_quaternion_xyz, translation
from .report import matrix_text, vector_text
from .fault import call

__all__ = ["float_array", "number_of", "stored_lengths", "dq_coefficients", "read_translation", "jacobian_of",
           "short_repr", "as_translation", "as_jacobian", "lengths_from_translations",
           "UNIT_TOLERANCE", "LENGTH_POSTURES"]

#: How near a unit dual quaternion's norm and its real product must be to 1 and 0.
UNIT_TOLERANCE = 1e-9
#: Joint values at which a 2-DoF planar arm's fkm tells its lengths: (0, π/2) puts the end
#: effector at (l1, l2, 0); (0, 0) at (l1 + l2, 0, 0) and (0, π) at (l1 − l2, 0, 0) confirm them.
LENGTH_POSTURES = ((0.0, math.pi / 2), (0.0, 0.0), (0.0, math.pi))


def short_repr(value, length=60):
    """``repr(value)`` cut to ``length`` characters, or the type's name if repr fails."""
    ok, text = call(repr, value)
    text = text if ok and isinstance(text, str) else f"<{type(value).__name__}>"
    return text if len(text) <= length else text[:length - 3] + "..."


def _free_symbols(value):
    items = np.asarray(value, dtype=object).ravel() if not hasattr(value, "free_symbols") else [value]
    return set().union(*(getattr(v, "free_symbols", set()) for v in items)) if len(items) else set()


def float_array(value):
    """``value`` as a float array with singleton dimensions squeezed, or ``(None, problem)``.

    >>> import sympy
    >>> float_array([[sympy.cos(0.0)], [2], [3.5]])
    (array([1. , 2. , 3.5]), None)
    >>> float_array([sympy.Symbol("theta1"), 0, 0])[1]
    'holds symbols (theta1) where numbers are expected: substitute the joint values'
    """
    ok, array = call(np.asarray, value, dtype=float)
    if not ok:
        ok_obj, objects = call(np.asarray, value, dtype=object)
        symbols = _free_symbols(objects) if ok_obj else set()
        if symbols:
            names = ", ".join(sorted(map(str, symbols)))
            return None, f"holds symbols ({names}) where numbers are expected: substitute the joint values"
        return None, f"is {type(value).__name__} {short_repr(value)}, which is not numbers"
    return np.squeeze(array) if array.ndim else array, None


def dq_coefficients(value):
    """The 8 float coefficients of a dqlesson or DQ Robotics dual quaternion, None for anything else.

    Returns
    -------
    (numpy.ndarray or None, str or None)
        ``(coefficients, None)``, ``(None, problem)`` for a dual quaternion that is not numbers
        (the problem a noun phrase: "a dual quaternion that holds symbols …"), or ``(None, None)``
        if ``value`` is no dual quaternion.
    """
    if isinstance(value, DQ):
        coefficients = value.vec8()
    elif callable(getattr(value, "vec8", None)) and "DQ" in type(value).__name__:
        ok, coefficients = call(value.vec8)
        if not ok:
            return None, f"a dual quaternion whose vec8() {coefficients}"
    else:
        return None, None
    array, problem = float_array(coefficients)
    if problem:
        return None, f"a dual quaternion that {problem}"
    return array.reshape(8), None


def read_translation(value):
    """What a student's fkm returned, as a translation (x, y, z).

    A dual quaternion (dqlesson's or DQ Robotics') is read by :func:`dqlesson.dq.pure_quaternion_xyz`,
    the reader the controllers use too (real and dual parts zero within
    :data:`~dqlesson.dq.DQ_threshold`): what this check accepts, the controller runs.

    Parameters
    ----------
    value : object
        The return value: a pure quaternion (dqlesson's or DQ Robotics'), or 3 numbers in any
        container or shape (a row, a column).

    Returns
    -------
    (numpy.ndarray or None, str or None)
        ``(xyz, None)``, or ``(None, what is wrong)`` — starting with a verb, to follow
        ``fkm([…]) with l1=…, l2=…``.
    """
    if value is None:
        return None, "returned None (is the `return` still missing?)"
    q, problem = dq_coefficients(value)
    if problem:
        return None, f"returned {problem}"
    if q is not None:
        xyz = pure_quaternion_xyz(q)
        if xyz is not None:
            return xyz, None
        if abs(np.linalg.norm(q[:4]) - 1) <= UNIT_TOLERANCE and abs(q[:4] @ q[4:]) <= UNIT_TOLERANCE:
            return None, (f"returned the pose (a unit dual quaternion), not the translation "
                          f"{translation(DQ(list(q)))!r}: return translation(x)")
        return None, (f"returned {DQ(list(q))!r}, which is no translation: expected a pure quaternion "
                      f"x·î + y·ĵ + z·k̂")
    array, problem = float_array(value)
    if problem:
        return None, f"returned a value that {problem}; expected a pure quaternion (DQ) or 3 numbers (x, y, z)"
    if array.size != 3:
        return None, (f"returned {array.size} number(s) (shape {np.shape(array)}); expected a pure quaternion "
                      f"or 3 numbers (x, y, z)")
    array = array.reshape(3)
    if not np.all(np.isfinite(array)):
        return None, f"returned {vector_text(array)}, which is not finite"
    return array, None


def jacobian_of(value, expected=None):
    """What a student's translation_jacobian returned, as ``(J (3, 2), None)`` or ``(None, what is wrong)``.

    Parameters
    ----------
    value : object
        The return value: a 3×2 array-like (list of lists, numpy, sympy Matrix; singleton
        dimensions squeezed).
    expected : numpy.ndarray (3, 2), optional
        The right answer: a (2, 3) answer equal to its transpose is named as such.
    """
    if value is None:
        return None, "returned None (is the `return` still missing?)"
    q, problem = dq_coefficients(value)
    if q is not None or problem:
        return None, "returned a dual quaternion; expected the 3×2 matrix of vec3 of ∂t/∂θ1, ∂t/∂θ2"
    J, problem = float_array(value)
    if problem:
        return None, f"returned a value that {problem}; expected a 3×2 array (rows x, y, z; one column per joint)"
    if J.shape == (2, 3):
        if expected is not None and np.allclose(J.T, expected, rtol=0, atol=1e-6 * (1 + np.abs(expected).max())):
            return None, "returned the transpose (2×3) of the right matrix: return J.T — rows x, y, z; one column per joint"
        return None, "returned shape (2, 3): transposed? Expected 3×2: rows x, y, z; one column per joint"
    if J.shape == (2, 2):
        return None, "returned shape (2, 2); expected 3×2 — keep the z row (zeros), as vec3 gives"
    if J.shape in ((4, 2), (8, 2)):
        of = "the rotation (vec4 of r)" if J.shape[0] == 4 else "the whole pose (vec8 of x)"
        return None, (f"returned shape {J.shape}, the Jacobian of {of}? Expected the translation's, 3×2: "
                      f"∂vec3(t)/∂θ, rows x, y, z")
    if J.shape != (3, 2):
        return None, f"returned shape {J.shape}; expected (3, 2): rows x, y, z; one column per joint"
    if not np.all(np.isfinite(J)):
        return None, f"returned {matrix_text(J)}, which is not finite"
    return J, None


def number_of(value):
    """``value`` as one finite float, or None (any number type, a one-element container)."""
    array, problem = float_array(value)
    return float(array) if problem is None and array.size == 1 and np.isfinite(array) else None


def stored_lengths(robot):
    """``(l1, l2, how)`` as the robot gives them (attributes ``l1``/``l2``, or ``lengths``), or None."""
    ok1, a = call(getattr, robot, "l1")
    ok2, b = call(getattr, robot, "l2")
    if ok1 and ok2 and number_of(a) is not None and number_of(b) is not None:
        return number_of(a), number_of(b), "l1, l2"
    ok, lengths = call(getattr, robot, "lengths")
    if ok:
        array, problem = float_array(lengths)
        if problem is None and array.shape == (2,):
            return float(array[0]), float(array[1]), "lengths"
    return None


def as_translation(value) -> DQ:
    """What an fkm returned — in any form the homework's check accepts — as a pure quaternion ``DQ``.

    The homework's part 1 accepts an fkm that returns a pure quaternion (dqlesson's or DQ
    Robotics') or three numbers in any container or shape; the part 2 loop reads it through
    this function, so that ``as_translation(robot.fkm(theta)) - td`` works for every one of them.

    Parameters
    ----------
    value : object
        What ``fkm(theta)`` returned.

    Returns
    -------
    DQ
        ``x î + y ĵ + z k̂``.

    Raises
    ------
    ValueError
        If ``value`` is no translation, with the words part 1's check uses.

    >>> as_translation([1.0, 2.0, 0.0]), as_translation(np.array([[1.0], [2.0], [0.0]]))
    (i + 2j, i + 2j)
    >>> as_translation([1.0, 2.0])
    Traceback (most recent call last):
    ...
    ValueError: fkm returned 2 number(s) (shape (2,)); expected a pure quaternion or 3 numbers (x, y, z)
    """
    t, problem = read_translation(value)
    if problem:
        raise ValueError(f"fkm {problem}")
    return DQ(list(t))


def as_jacobian(value) -> np.ndarray:
    """What a translation_jacobian returned — in any form part 1's check accepts — as a float array (3, 2).

    Parameters
    ----------
    value : object
        A 3×2 array-like: list of lists, numpy array (singleton dimensions squeezed), sympy Matrix.

    Returns
    -------
    numpy.ndarray
        Shape (3, 2): rows x, y, z; one column per joint.

    Raises
    ------
    ValueError
        If ``value`` is no 3×2 matrix of finite numbers.

    >>> as_jacobian([[[1, 2], [3, 4], [0, 0]]]).shape
    (3, 2)
    """
    J, problem = jacobian_of(value)
    if problem:
        raise ValueError(f"translation_jacobian {problem}")
    return J


def lengths_from_translations(elbow_up, straight, folded, tolerance=1e-6):
    """The lengths ``(l1, l2)`` that an fkm's answers at :data:`LENGTH_POSTURES` tell, or None.

    Parameters
    ----------
    elbow_up, straight, folded : array-like (3,)
        The translations [m] at θ = (0, π/2), (0, 0) and (0, π).
    tolerance : float
        Agreement asked, relative to the reach l1 + l2.

    Returns
    -------
    (float, float) or None
        ``(l1, l2)``, or None when the three answers are not those of a planar arm with
        positive lengths (a wrong fkm tells no lengths).

    >>> lengths_from_translations((0.7, 1.3, 0), (2.0, 0, 0), (-0.6, 0, 0))
    (0.7, 1.3)
    >>> lengths_from_translations((1.3, 0.7, 0), (2.0, 0, 0), (-0.6, 0, 0)) is None
    True
    """
    l1, l2 = float(elbow_up[0]), float(elbow_up[1])
    if not (l1 > 0 and l2 > 0):
        return None
    atol = tolerance * (l1 + l2)
    fits = all(np.allclose(np.ravel(answer), expected, rtol=0, atol=atol)
               for answer, expected in ((elbow_up, (l1, l2, 0)), (straight, (l1 + l2, 0, 0)), (folded, (l1 - l2, 0, 0))))
    return (l1, l2) if fits else None

