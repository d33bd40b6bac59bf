"""Argument checks: what each accepts (as which value), what it refuses, and what the error says.

The module's contract: ``TypeError`` for something that is not a number at all (a string, a
bool, ``None``), ``ValueError`` for a number out of range (NaN and infinity included), and the
message names the argument, the value and the valid range.
"""
import fractions
import math
import re

import numpy as np
import pytest
import sympy

from dqlesson.argcheck import (check_batch, check_count, check_nonnegative, check_positive, check_real,
                               check_vector)

#: Real numbers of every kind the course meets, and the float each stands for.
REALS = [(0.5, 0.5), (-3, -3.0), (np.float64(0.25), 0.25), (np.float32(0.5), 0.5), (np.int64(3), 3.0),
         (np.int8(-2), -2.0), (sympy.Float(0.5), 0.5), (sympy.Integer(2), 2.0), (sympy.Rational(1, 4), 0.25),
         (fractions.Fraction(3, 4), 0.75)]
#: Not numbers at all: refused with a TypeError.
NOT_NUMBERS = [True, False, np.bool_(True), "0.5", b"1", None, 1 + 0j, [0.5], sympy.Symbol("x")]
#: Numbers that are not finite.
NOT_FINITE = [math.nan, math.inf, -math.inf, np.float64(math.nan)]
#: A number too large for a float: a real number out of range.
HUGE_INTEGER = 10 ** 400


def named(name, *parts):
    """A regex for a message that names ``name`` and then each of ``parts`` (taken literally)."""
    return re.escape(name) + "".join(".*" + re.escape(p) for p in parts)


# ---------------------------------------------------------------------- check_real
@pytest.mark.parametrize("value,expected", REALS)
def test_check_real_accepts_every_kind_of_real_number_as_a_float(value, expected):
    result = check_real(value, "x")
    assert type(result) is float and result == expected


@pytest.mark.parametrize("value", NOT_NUMBERS)
def test_check_real_refuses_what_is_not_a_number_with_a_type_error(value):
    with pytest.raises(TypeError, match=named("x (an angle in rad) must be a real number, got", repr(value))):
        check_real(value, "x", "an angle in rad")


@pytest.mark.parametrize("value", NOT_FINITE)
def test_check_real_refuses_nan_and_infinity(value):
    with pytest.raises(ValueError, match=named("x (an angle in rad) must be a finite number", repr(value))):
        check_real(value, "x", "an angle in rad")


def test_check_real_names_the_argument_without_a_meaning_too():
    with pytest.raises(ValueError, match=r"^theta must be a finite number \(no NaN or infinity\), got inf$"):
        check_real(math.inf, "theta")


def test_a_number_too_large_for_a_float_is_a_value_out_of_range():
    # a Python int is a real number: out of the float range it is a ValueError (the module's
    # contract), and the message keeps the argument's meaning like every other message
    with pytest.raises(ValueError, match=named("x (an angle in rad)", "finite")):
        check_real(HUGE_INTEGER, "x", "an angle in rad")
    with pytest.raises(ValueError, match="v must be finite"):
        check_vector([HUGE_INTEGER, 0, 0], 3, "v")


# ---------------------------------------------------------------------- positive, nonnegative, in range
@pytest.mark.parametrize("check,accepted,refused,bound", [
    (check_positive, [1e-300, 0.001, 5, np.float64(2.0), sympy.Float(0.5)], [0, -0.0, -1e-300, -5],
     "must be a positive, finite number (0 < tau < inf)"),
    (check_nonnegative, [0, -0.0, 1e-300, 5, np.int64(0), sympy.Integer(0)], [-1e-300, -5],
     "must be a finite number of at least 0 (0 <= tau < inf)"),
])
def test_positive_and_nonnegative_accept_their_range_and_name_it(check, accepted, refused, bound):
    for value in accepted:
        result = check(value, "tau", "sampling time in s")
        assert type(result) is float and result == float(value)
    for value in refused + NOT_FINITE:
        with pytest.raises(ValueError, match=named("tau (sampling time in s) " + bound, "got " + repr(value))):
            check(value, "tau", "sampling time in s")
    for value in NOT_NUMBERS:
        with pytest.raises(TypeError, match=named("tau (sampling time in s) must be a real number")):
            check(value, "tau", "sampling time in s")


def test_check_count_accepts_whole_numbers_in_range_as_int():
    for value in (1, 64, np.int64(7), sympy.Integer(5)):
        result = check_count(value, "dof", 1, 64)
        assert type(result) is int and result == int(value)


@pytest.mark.parametrize("value", [0, 65, -1, 10 ** 30, 2.0, 2.5, math.nan])
def test_check_count_refuses_numbers_that_are_not_whole_or_out_of_range(value):
    with pytest.raises(ValueError, match=named("dof must be a whole number in [1, 64], got", repr(value))):
        check_count(value, "dof", 1, 64)


@pytest.mark.parametrize("value", [True, np.bool_(False), "3", None])
def test_check_count_refuses_what_is_not_a_number_with_a_type_error(value):
    # the module's contract: a string, a bool or None is a TypeError (as for every other check)
    with pytest.raises(TypeError, match=named("dof must be a whole number in [1, 64], got", repr(value))):
        check_count(value, "dof", 1, 64)


# ---------------------------------------------------------------------- check_vector
@pytest.mark.parametrize("value", [[0.16, -0.78, 0], (0.16, -0.78, 0), np.array([[0.16], [-0.78], [0]]),
                                   np.array([0.16, -0.78, 0], dtype=object),
                                   [sympy.Float(0.16), np.float64(-0.78), sympy.Integer(0)]])
def test_check_vector_gives_a_tuple_of_floats(value):
    result = check_vector(value, 3, "td", " in m")
    assert result == (0.16, -0.78, 0.0) and all(type(v) is float for v in result)


def test_check_vector_takes_a_bare_number_as_one_value():
    assert check_vector(np.float64(0.3), 1, "theta") == (0.3,)
    assert check_vector(np.int8(2), 1, "theta") == (2.0,)


@pytest.mark.parametrize("value,error,match", [
    ([1, 2], ValueError, "td must have 3 value(s) in m, got 2: [1, 2]"),
    (5, ValueError, "td must have 3 value(s) in m, got 1: 5"),
    ([1, math.nan, 2], ValueError, "td must be finite (no NaN or infinity), got [1, nan, 2]"),
    ([1, 2, math.inf], ValueError, "td must be finite"),
    ("abc", TypeError, "td must be real number(s) in m, got the text 'abc'"),
    ([True, False, True], TypeError, "td must be real number(s) in m, got [True, False, True]"),
    ([1, "a", 2], TypeError, "td must be real number(s) in m"),
    ([1, None, 2], TypeError, "td must be a real number, got None"),
    ([sympy.Symbol("x"), 1, 2], TypeError, "td must be a real number, got x"),
    ([1 + 0j, 1, 2], TypeError, "td must be real number(s) in m"),
    ([[1, 2], [3]], TypeError, "td must be real number(s) in m"),
])
def test_check_vector_refuses_with_the_argument_named(value, error, match):
    with pytest.raises(error, match=re.escape(match)):
        check_vector(value, 3, "td", " in m")


def test_check_vector_checks_the_size_before_finiteness():
    with pytest.raises(ValueError, match=re.escape("must have 3 value(s)")):
        check_vector([math.nan, 0], 3, "td")


# ---------------------------------------------------------------------- check_batch
@pytest.mark.parametrize("value,width,shape", [
    ([1, 2, 3], 3, (1, 3)), ([[1, 2, 3], [4, 5, 6]], 3, (2, 3)), ([1, 2, 3], None, (3,)), (0.5, None, (1,)),
    (0.5, 1, (1, 1)), ([0.1, 0.2], 1, (2, 1)), ([[0.1], [0.2]], 1, (2, 1)), (np.float32(2), None, (1,)),
])
def test_check_batch_gives_one_row_per_run(value, width, shape):
    result = check_batch(value, width, "theta0")
    assert result.dtype == float and result.shape == shape
    np.testing.assert_array_equal(result.ravel(), np.ravel(value))


@pytest.mark.parametrize("value,width,error,match", [
    ([[1, 2]], 3, ValueError, r"td must have shape (3,) or (B, 3) in m, got shape (1, 2)"),
    (np.zeros((2, 2, 3)), 3, ValueError, r"td must have shape (3,) or (B, 3) in m, got shape (2, 2, 3)"),
    ([[1.0]], None, ValueError, r"td must be one number or one per run (shape (B,)) in m, got shape (1, 1)"),
    ([], None, ValueError, "td must hold at least one run, got an empty array"),
    (np.zeros((0, 3)), 3, ValueError, "td must hold at least one run"),
    ([1, math.nan], None, ValueError, "td must be finite (no NaN or infinity), got [1, nan]"),
    ("a", None, TypeError, "td must be real number(s) in m, got the text 'a'"),
    ([True, False], None, TypeError, "td must be real number(s) in m"),
])
def test_check_batch_refuses_with_the_argument_named(value, width, error, match):
    with pytest.raises(error, match=re.escape(match)):
        check_batch(value, width, "td", " in m")


def test_check_batch_lower_bound_strict_or_inclusive():
    np.testing.assert_array_equal(check_batch([0, 1], None, "damping", " in m", low=0, allow_equal=True), [0, 1])
    with pytest.raises(ValueError, match=re.escape("eta must be finite numbers with 0 < eta in 1/s, got [0, 1]")):
        check_batch([0, 1], None, "eta", " in 1/s", low=0)
    with pytest.raises(ValueError, match=re.escape("damping must be finite numbers with 0 <= damping in m")):
        check_batch([-0.1, 1], None, "damping", " in m", low=0, allow_equal=True)
