r"""Every argument check of the package, one function per kind of input.

One contract for every ``check_*`` argument check of the package (here, and the few in the
controllers' :mod:`dqlesson.control_core` and the robots' ``check_theta``): it returns the value in
the form the caller computes with (a float, an int, a
tuple of floats, a float array) or raises an error that names the argument, the value given
and the valid range: ``TypeError`` for something that is not a number at all (a string, a
bool, ``None``), ``ValueError`` for a number out of range (NaN and infinity included).
(The homework's ``check_*`` in :mod:`dqlesson.checks` are the students' checks: they show a
report and return whether it passed.)

>>> check_positive(0.001, "tau", "sampling time in s")
0.001
>>> check_positive(0, "tau", "sampling time in s")
Traceback (most recent call last):
...
ValueError: tau (sampling time in s) must be a positive, finite number (0 < tau < inf), got 0
>>> check_vector([0.16, -0.78, 0], 3, "td", " in m")
(0.16, -0.78, 0.0)
"""
from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["check_real", "check_positive", "check_nonnegative", "check_count", "check_real_array", "check_vector",
           "check_batch", "missing_name"]


def _real(value, name, meaning):
    """A Python float from a real number (bools, strings, complex and None refused)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        what = f" ({meaning})" if meaning else ""
        raise TypeError(f"{name}{what} must be a real number, got {value!r} of type {type(value).__name__}")
    try:
        return float(value)
    except OverflowError:
        what = f" ({meaning})" if meaning else ""
        raise ValueError(f"{name}{what} must be a finite number (|{name}| < 1.8e308), got {value!r}") from None
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a real number, got {value!r}") from None


def check_real(value, name, meaning=""):
    """A finite float, else a TypeError/ValueError naming ``name`` and the value."""
    x = _real(value, name, meaning)
    if not math.isfinite(x):
        what = f" ({meaning})" if meaning else ""
        raise ValueError(f"{name}{what} must be a finite number (no NaN or infinity), got {value!r}")
    return x


def check_positive(value, name, meaning=""):
    """A float in (0, inf), else an error naming ``name``, the value and the range."""
    if type(value) is float and 0.0 < value < math.inf:  # the controllers' every call: no further work
        return value
    x = _real(value, name, meaning)
    if not (math.isfinite(x) and x > 0):
        what = f" ({meaning})" if meaning else ""
        raise ValueError(f"{name}{what} must be a positive, finite number (0 < {name} < inf), got {value!r}")
    return x


def check_nonnegative(value, name, meaning=""):
    """A float in [0, inf), else an error naming ``name``, the value and the range."""
    x = _real(value, name, meaning)
    if not (math.isfinite(x) and x >= 0):
        what = f" ({meaning})" if meaning else ""
        raise ValueError(f"{name}{what} must be a finite number of at least 0 (0 <= {name} < inf), got {value!r}")
    return x


def check_count(value, name, low, high):
    """A whole number in [low, high], as an int: TypeError for what is no number (bools, strings,
    None), ValueError for a number that is not whole or lies outside the range."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Number):
        raise TypeError(f"{name} must be a whole number in [{low}, {high}], got {value!r} of type "
                        f"{type(value).__name__}")
    if not isinstance(value, numbers.Integral) or not low <= value <= high:
        raise ValueError(f"{name} must be a whole number in [{low}, {high}], got {value!r}")
    return int(value)


def check_real_array(value, name, unit=""):
    """A float array of any shape from real numbers (text and other non-numbers refused; an object array's
    entries must be finite reals)."""
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be real number(s){unit}, got the text {value!r}")
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be real number(s){unit}, got {value!r}") from None
    if raw.dtype.kind == "O":
        for v in raw.ravel():
            try:
                _real(v, name, "")
            except ValueError:
                raise ValueError(f"{name} must be finite (|{name}| < 1.8e308){unit}, got {value!r}") from None
    elif raw.dtype.kind not in "iuf":
        raise TypeError(f"{name} must be real number(s){unit}, got {value!r} (values of type {raw.dtype})")
    try:
        return raw.astype(float)
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be real number(s){unit}, got {value!r}") from None


def check_vector(value, size, name, unit=""):
    """A tuple of ``size`` finite floats (a bare number counts as one; singleton axes are dropped).

    Shape, type and finiteness are checked, in that order; the error names ``name``.
    """
    if type(value) in (list, tuple) and len(value) == size and all(type(v) is float for v in value) \
            and all(map(math.isfinite, value)):
        return tuple(value)  # the common case of a controller's step, without numpy
    array = check_real_array(value, name, unit)
    if array.size != size:
        raise ValueError(f"{name} must have {size} value(s){unit}, got {array.size}: {value!r}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or infinity), got {value!r}")
    return tuple(float(v) for v in array.ravel())


def check_batch(value, width, name, unit="", *, low=None, allow_equal=False):
    """``value`` as a float array (B, width), or (B,) for ``width=None``; one value gives B = 1.

    ``low`` (optional) is a lower bound every entry must exceed (or reach, with ``allow_equal``).
    """
    array = check_real_array(value, name, unit)
    if width is None:
        if array.ndim > 1:
            raise ValueError(f"{name} must be one number or one per run (shape (B,)){unit}, got shape {array.shape}")
        array = array.reshape(-1)
    else:
        if width == 1 and array.ndim <= 1:
            array = array.reshape(-1, 1)
        if array.ndim == 1:
            array = array[None, :]
        if array.ndim != 2 or array.shape[1] != width:
            raise ValueError(f"{name} must have shape ({width},) or (B, {width}){unit}, got shape {array.shape}")
    if array.size == 0:
        raise ValueError(f"{name} must hold at least one run, got an empty array")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite (no NaN or infinity), got {value!r}")
    if low is not None and (np.any(array < low) if allow_equal else np.any(array <= low)):
        bound = f"{low:g} <=" if allow_equal else f"{low:g} <"
        raise ValueError(f"{name} must be finite numbers with {bound} {name}{unit}, got {value!r}")
    return array


def missing_name(class_name, name, implemented, wheel_names, wheel_import, *, kind="object"):
    """The AttributeError for a name a DQ Robotics class of dqlesson lacks: whether DQ Robotics has it (then
    where the wheel has it) or not, and the subset dqlesson implements.

    Parameters
    ----------
    class_name, name : str
    implemented, wheel_names : set of str
        dqlesson's public names of the class and the wheel's.
    wheel_import : str
        The import that gives the wheel's class.
    kind : str
        "object" for an instance's attribute, "class" for a class's (static methods).

    >>> str(missing_name("DQ_Geometry", "is_line_segment", {"point_to_plane_distance"},
    ...                  {"is_line_segment", "point_to_plane_distance"}, "from dqrobotics.utils import DQ_Geometry"))
    "DQ_Geometry.is_line_segment is DQ Robotics' but not in dqlesson's subset of it (point_to_plane_distance); the dqrobotics wheel has it: from dqrobotics.utils import DQ_Geometry"
    """
    if name.startswith("_"):
        return AttributeError(f"{class_name!r} {kind} has no attribute {name!r}")
    subset = ", ".join(sorted(set(implemented) & set(wheel_names)))
    if name in wheel_names:
        return AttributeError(f"{class_name}.{name} is DQ Robotics' but not in dqlesson's subset of it ({subset}); "
                              f"the dqrobotics wheel has it: {wheel_import}")
    return AttributeError(f"{class_name!r} {kind} has no attribute {name!r} (DQ Robotics has no such name either; "
                          f"dqlesson implements {subset})")
