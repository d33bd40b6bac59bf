r"""Sympy helpers: the course's symbols, trigonometric simplification, Jacobians, lambdify.

The kinematics of a planar chain are products of :math:`\cos(\theta_i/2)` and
:math:`\sin(\theta_i/2)`; :func:`combine_angles` turns them back into functions of sums of
angles, so that the translation of the lesson's pose reads
:math:`l_1\cos\theta_1\,\hat{\imath} + l_1\sin\theta_1\,\hat{\jmath}`.
"""
from __future__ import annotations

import functools
import importlib
import math
import sys

import numpy as np

__all__ = ["sympy", "is_sympy", "is_symbolic", "functions_for", "joint_symbols", "length_symbols", "combine_angles",
           "simplify_dq", "jacobian", "finite_difference_jacobian", "lambdify"]


class _Sympy:
    """sympy, imported when a name of it is first read: numbers never pay its import (half a
    second of a kernel's start), symbols do once. The package's modules write ``sympy.Matrix``
    with this as ``sympy``; what asks whether a value is sympy's asks :func:`is_sympy`."""

    __slots__ = ()

    def __getattr__(self, name):
        return getattr(importlib.import_module("sympy"), name)

    def __repr__(self):
        return "<sympy, imported on first use>"


sympy = _Sympy()


def is_sympy(value, kind="Basic") -> bool:
    """``isinstance(value, sympy.<kind>)``, without importing sympy: before sympy is imported no
    value can be one of its objects.

    >>> is_sympy(0.3), is_sympy(sympy.Symbol('x')), is_sympy(sympy.Matrix([1]), "MatrixBase")
    (False, True, True)
    """
    module = sys.modules.get("sympy")
    return module is not None and isinstance(value, getattr(module, kind))


def is_symbolic(value) -> bool:
    """True for a sympy expression or for an object (a DQ) whose coefficients are symbolic.

    >>> is_symbolic(sympy.Symbol('theta1')), is_symbolic(0.3)
    (True, False)
    """
    return is_sympy(value) or getattr(value, "is_symbolic", False) is True


def functions_for(*values):
    """The module of functions that fits ``values``: ``sympy`` if any is symbolic, else ``math``.

    >>> functions_for(0.3).__name__, functions_for(0.3, sympy.Symbol('l1')).__name__
    ('math', 'sympy')
    """
    return importlib.import_module("sympy") if any(is_symbolic(v) for v in values) else math


def joint_symbols(n: int):
    r"""The joint symbols :math:`\theta_1, \dots, \theta_n` (real), as a tuple."""
    return sympy.symbols(f"theta1:{n + 1}", real=True)


def length_symbols(n: int):
    r"""The link-length symbols :math:`l_1, \dots, l_n` (positive), as a tuple."""
    return sympy.symbols(f"l1:{n + 1}", positive=True)


def combine_angles(expr):
    r"""Rewrite products of sines and cosines as functions of sums of angles.

    ``cos(a/2)**2 - sin(a/2)**2`` becomes ``cos(a)``; ``cos(a)cos(b) - sin(a)sin(b)``
    becomes ``cos(a + b)``. Numbers pass through unchanged.

    >>> a = sympy.Symbol('a')
    >>> combine_angles(sympy.cos(a/2)**2 - sympy.sin(a/2)**2)
    cos(a)
    """
    if not is_sympy(expr):
        return expr
    from sympy.simplify.fu import TR8, TR10i
    expr = TR10i(TR8(sympy.expand(expr)))
    return sympy.expand(expr)


def simplify_dq(x):
    """A dual quaternion with :func:`combine_angles` applied to every coefficient."""
    return x.applyfunc(combine_angles)


def jacobian(vector, variables):
    r"""The Jacobian :math:`\partial\,\mathrm{vector} / \partial\,\mathrm{variables}` (sympy's)."""
    return sympy.Matrix(vector).jacobian(sympy.Matrix(list(variables)))


def finite_difference_jacobian(f, theta, h=1e-6):
    """Central finite differences of ``f`` (R^n -> R^m, numpy) at ``theta``: shape (m, n)."""
    theta = np.asarray(theta, dtype=float).ravel()
    columns = []
    for i in range(theta.size):
        step = np.zeros_like(theta)
        step[i] = h
        columns.append((np.asarray(f(theta + step)) - np.asarray(f(theta - step))) / (2 * h))
    return np.stack(columns, axis=-1)


def lambdify(arguments, expressions, module="math"):
    """Compile a list of expressions once into a fast function (sympy's ``lambdify`` with cse).

    ``module="math"`` gives a function of Python floats returning a list of floats;
    ``module="numpy"`` one that works elementwise on arrays, with the same numbers bit for bit:
    its powers are printed as the math function's (:class:`_SameRounding`) and its sines and
    cosines are the C library's, as ``math``'s are (:func:`trigonometry`).
    """
    printer = _printers().get(module)
    if printer is not None:  # the settings lambdify gives its own printers
        printer = printer({"fully_qualified_modules": False, "inline": True, "allow_unknown_functions": True,
                           "user_functions": {}})
    modules = [trigonometry(), module] if module == "numpy" else module
    return sympy.lambdify(arguments, list(expressions), modules=modules, cse=True, printer=printer)


def _elementwise(function):
    """``function`` of the C library (``math.sin``) applied to every element of an array, the
    non-finite ones giving NaN as numpy's does (``math.sin(inf)`` raises)."""
    def on_arrays(x):
        x = np.asarray(x, dtype=float)
        try:
            values = np.fromiter(map(function, x.ravel().tolist()), dtype=float, count=x.size)
        except ValueError:  # an infinite element: NaN there, as numpy gives
            values = np.fromiter(map(function, np.where(np.isfinite(x), x, np.nan).ravel().tolist()), dtype=float,
                                 count=x.size)
        return values.reshape(x.shape)

    on_arrays.__name__ = on_arrays.__qualname__ = function.__name__
    return on_arrays


#: The trigonometric functions that :func:`trigonometry` may take from the C library.
TRIGONOMETRY = ("sin", "cos", "tan")


@functools.cache
def trigonometry() -> dict:
    """The functions the ``numpy`` :func:`lambdify` uses instead of numpy's: ``{}`` where numpy's
    sin, cos and tan give ``math``'s numbers, else the C library's applied elementwise.

    Where numpy has no vector loop of its own for float64 sines (x86 without AVX-512), its loop
    calls the C library's ``sin``, the function ``math.sin`` calls, so both are the same numbers
    by construction and the fast loop is kept. Where it has one (AVX-512 on Intel servers, some
    Arm builds), its sines differ from ``math.sin`` in the last bit for a good share of
    arguments (numpy issue 23523) and a batched run would leave the one-at-a-time run: the
    probe below (3 × 4096 arguments, contiguous and strided as the batched kinematics pass them)
    sees that, and the C library's functions are used, about five times slower.
    """
    probe = np.linspace(-20.0, 20.0, 4096 * 3)
    for name in TRIGONOMETRY:
        own = getattr(np, name)
        for x in (probe, probe[::3]):
            if not np.array_equal(own(x), np.fromiter(map(getattr(math, name), x.tolist()), float, x.size)):
                return {name: _elementwise(getattr(math, name)) for name in TRIGONOMETRY}
    return {}


@functools.cache
def _printers() -> dict:
    """The printers :func:`lambdify` gives sympy, by module (made on first use: sympy's classes)."""
    from sympy.printing.numpy import NumPyPrinter
    from sympy.printing.precedence import precedence
    from sympy.printing.pycode import PythonCodePrinter

    class _SameRounding:
        """Powers printed so that the math and the numpy function round alike, bit for bit.

        Python's ``x**2`` goes through the C library's ``pow``, which now and then differs from
        the correctly rounded ``x*x`` numpy computes; numpy's ``x**(-1.0)`` can differ from ``1/x``.
        A batched run amplifies such a last bit until it leaves the one-at-a-time run, so both
        printers write ``x*x`` and ``1/x``.
        """

        def _print_Pow(self, expr, rational=False):
            if expr.is_commutative and not rational:
                if expr.exp == 2:
                    base = self.parenthesize(expr.base, precedence(expr), strict=False)
                    return f"{base}*{base}"
                if expr.exp == -1:
                    return f"1/{self.parenthesize(expr.base, precedence(expr), strict=False)}"
            return super()._print_Pow(expr, rational=rational)

    class _MathPrinter(_SameRounding, PythonCodePrinter):
        pass

    class _NumPyPrinter(_SameRounding, NumPyPrinter):
        pass

    return {"numpy": _NumPyPrinter, "math": _MathPrinter}
