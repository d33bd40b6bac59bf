"""The one reader of a student's histories and series, for every homework.

- :func:`read_rows` — a history of vectors (joint values θ_k, one row per step): a list of
  rows (lists, arrays, columns (n, 1) mixed), an array (N, n) or (n, N) or (N, n, 1), an object
  with the rows as an attribute. It keeps what the rows tell beyond their numbers: the float
  type the student computed with (float32 is judged with float32's rounding), and whether the
  list holds **the same array object** several times (``q += tau*u; history.append(q)``: every
  stored row is the last θ).
- :func:`read_series` — several labelled or unlabelled series of scalars (norms per step): a
  dict, a list of lists, an array in either orientation, as ``{label: (N,) array}``.
- :func:`match_series` — unlabelled series matched to the controllers they belong to **by
  value** (each to the expected series it is nearest to), not by their position.
- :func:`rounding` — the rounding of the arithmetic a float type does, for tolerances.

Every reader is bounded (:data:`MAX_ROWS` rows; an oversized answer is a problem, not a hang).

>>> s = read_rows([[0.0, 1.0], [0.1, 1.1], [0.2, 1.2]], 2)
>>> s.rows.shape, s.problem, s.aliased, s.dtype
((3, 2), None, False, dtype('float64'))
>>> q = np.zeros(2); same = [q, q, q]
>>> read_rows(same, 2).aliased
True
>>> read_rows(np.zeros((2, 5)), 2).rows.shape            # (n, N): one column per step
(5, 2)
>>> sorted(read_series({"b": [1, 2], "a": [3, 4]}))
['a', 'b']
>>> match_series({0: [1.0, 0.5], 1: [2.0, 1.0]}, {"slow": [2.0, 1.0], "fast": [1.0, 0.5]})
{'slow': 1, 'fast': 0}
"""
from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from .fault import call
from .values import float_array

__all__ = ["Series", "AliasedRows", "aliased_rows", "as_array", "float_type", "read_rows", "read_series", "match_series", "rounding", "MAX_ROWS", "MAX_SERIES"]

#: The longest history or series judged; a longer one is a problem of that answer.
MAX_ROWS = 200_000
#: The most series in one answer.
MAX_SERIES = 64


@dataclasses.dataclass
class Series:
    """A history read: its rows, the float type it was computed in, and what its container told.

    Attributes
    ----------
    rows : numpy.ndarray or None
        (N, n) float64, one row per step, or None when it could not be read.
    dtype : numpy.dtype
        The float type of the student's numbers (float32 when any row was float32).
    aliased : bool
        The list held the same array object at more than one place (rows appended without a copy).
    problem : str or None
        Why it could not be read, from the student's point of view.
    transposed : bool
        It came as (n, N) and was turned into rows.
    """

    rows: np.ndarray | None
    dtype: np.dtype = np.dtype(float)
    aliased: bool = False
    problem: str | None = None
    transposed: bool = False


def rounding(dtype):
    """The unit roundoff of ``dtype`` (float64 if it is no float type): 1.1e-16, float32 6e-8.

    >>> rounding(np.float32) > 1e-8 > rounding(np.float64)
    True
    """
    try:
        return float(np.finfo(np.dtype(dtype)).eps) / 2
    except (TypeError, ValueError):
        return float(np.finfo(float).eps) / 2


def float_type(value):
    """float32 if ``value`` (or a row of it) holds float32 numbers, else float64."""
    rows = value if isinstance(value, (list, tuple)) else [value]
    for row in rows[:16]:
        dtype = getattr(row, "dtype", None)
        if dtype is not None and np.issubdtype(dtype, np.floating) and np.dtype(dtype).itemsize < 8:
            return np.dtype(dtype)
    return np.dtype(float)


class AliasedRows(np.ndarray):
    """A history known to have been one array appended again and again (as a replayed record says)."""

    def __new__(cls, value):
        return np.asarray(value).view(cls)


def aliased_rows(value):
    """Whether a list holds the same array (or list) object at more than one place."""
    if isinstance(value, AliasedRows):
        return True
    if not isinstance(value, list):
        return False
    mutable = [id(row) for row in value[:MAX_ROWS] if isinstance(row, (np.ndarray, list))]
    return len(set(mutable)) < len(mutable)


def as_array(value, limit=MAX_ROWS):
    """``value`` as a float array, rows left as they are, or ``(None, problem)``: ``(array, None)``.

    A list of rows of mixed kinds (``[array (2,), array (2, 1), …]``) of one size becomes (N, size);
    at most ``limit + 1`` of its rows are read (one more than is judged, so that the caller sees it is
    too long).
    """
    ok, array = call(np.asarray, value, dtype=float)
    if ok:
        return array, None
    if isinstance(value, (list, tuple)) and value:
        rows = [float_array(row) for row in value[:limit + 1]]
        sizes = {row.size for row, problem in rows if problem is None}
        if all(problem is None for _, problem in rows) and len(sizes) == 1:
            return np.array([row.reshape(-1) for row, _ in rows]), None
    return None, float_array(value)[1] or "is not numbers"


def read_rows(value, width, *, name="the history", attribute=None, empty="", one_row=""):
    """Read a history of ``width``-vectors, θ(0) first.

    Parameters
    ----------
    value : object
        The student's history: list of rows, array (N, width), (width, N) or (N, width, 1), or
        an object with the rows in ``attribute``.
    width : int
        Entries per row (the joints).
    name : str
        How a message names it (``"theta_history"``).
    attribute : str, optional
        The attribute holding the rows on an object of the student's (e.g. ``"theta"``).
    empty, one_row : str, optional
        What the problem says of an empty value (after "is empty") and adds to a single row's: the
        homework's likely cause.

    Returns
    -------
    Series
    """
    if attribute and hasattr(value, attribute) and not isinstance(value, (list, tuple, np.ndarray)):
        ok, value = call(getattr, value, attribute)
        if not ok:
            return Series(None, problem=f"{name}.{attribute} {value}")
    if value is None:
        return Series(None, problem=f"{name} is None: not answered yet")
    if isinstance(value, (list, tuple)) and len(value) > MAX_ROWS:
        return Series(None, problem=f"{name} has {len(value)} rows, more than the {MAX_ROWS} judged")
    dtype, aliased = float_type(value), aliased_rows(value)
    array, problem = as_array(value)
    if problem:
        return Series(None, dtype, aliased, f"{name} {problem}: expected rows of {width} numbers, θ(0) first")
    transposed = False
    if array.ndim == 3 and array.shape[1:] in ((width, 1), (1, width)):
        array = array.reshape(len(array), width)
    if array.ndim == 2 and array.shape[0] == width and array.shape[1] not in (width, 1):
        array, transposed = array.T, True
    if array.size == 0:
        return Series(None, dtype, aliased, f"{name} is empty{empty or ': no row was stored'}")
    if array.ndim == 1 and array.size == width:
        return Series(None, dtype, aliased, f"{name} holds one row of {width} numbers, not one row per step{one_row}")
    if array.ndim != 2 or array.shape[1] != width:
        return Series(None, dtype, aliased, f"{name} has shape {array.shape}; expected (N, {width}), one row per step")
    if len(array) > MAX_ROWS:
        return Series(None, dtype, aliased, f"{name} has {len(array)} rows, more than the {MAX_ROWS} judged")
    return Series(np.array(array, dtype=float), dtype, aliased, None, transposed)


def read_series(value, *, count=None, name="the series"):
    """Several series of scalars as ``{label: (N,) float array}``; unlabelled ones get 0, 1, ….

    Parameters
    ----------
    value : dict, list of sequences or array
        Labelled (a dict) or unlabelled (a list of lists, an array (count, N) or (N, count)).
    count : int, optional
        How many series are expected (tells the orientation of a square-less array).
    name : str
        How a message names it.

    Returns
    -------
    dict
        Label (the dict's key, or the position) to a float array.

    Raises
    ------
    ValueError
        With a message from the student's point of view, when it cannot be read.
    """
    if value is None:
        raise ValueError(f"{name} is None: not answered yet")
    if isinstance(value, dict):
        if len(value) > MAX_SERIES:
            raise ValueError(f"{name} holds {len(value)} series, more than the {MAX_SERIES} judged")
        found = {}
        for label, series in value.items():
            array, problem = as_array(series)
            if problem or array.ndim != 1 or array.size > MAX_ROWS:
                raise ValueError(f"{name}[{label!r}] {problem or f'has shape {np.shape(array)}'}: expected one number per step")
            found[label] = array
        return found
    array, problem = as_array(value)
    if problem:
        raise ValueError(f"{name} {problem}")
    if array.ndim != 2:
        raise ValueError(f"{name} has shape {array.shape}: expected one series per controller")
    if count is not None and array.shape[1] == count and array.shape[0] != count:
        array = array.T
    if len(array) > MAX_SERIES or array.shape[1] > MAX_ROWS:
        raise ValueError(f"{name} has shape {array.shape}, more than the judge reads")
    return {k: row for k, row in enumerate(array)}


def _distance(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n = min(a.size, b.size)
    if n == 0:
        return math.inf
    scale = float(np.max(np.abs(b[:n]))) or 1.0
    return float(np.max(np.abs(a[:n] - b[:n]))) / scale + abs(a.size - b.size) / max(a.size, b.size)


def match_series(found, expected):
    """Match each expected series to the found one it is nearest to, by value (one to one).

    Parameters
    ----------
    found : dict
        ``{label: series}`` as :func:`read_series` gives.
    expected : dict
        ``{name: series}`` the right series, one per controller.

    Returns
    -------
    dict
        ``{expected name: found label}`` for as many as can be matched (the best total fit for up
        to 8 series, the nearest pair first beyond).
    """
    names, labels = list(expected), list(found)
    cost = {(n, l): _distance(found[l], expected[n]) for n in names for l in labels}
    if len(names) <= 8 and len(labels) <= 8:
        k = min(len(names), len(labels))
        best = min((sum(cost[n, l] for n, l in zip(chosen, perm)), chosen, perm)
                   for chosen in itertools.combinations(names, k) for perm in itertools.permutations(labels, k))
        return {n: l for n, l in zip(best[1], best[2])} if k else {}
    pairs, used_n, used_l = {}, set(), set()
    for (n, l), _ in sorted(cost.items(), key=lambda item: item[1]):
        if n not in used_n and l not in used_l:
            pairs[n] = l
            used_n.add(n)
            used_l.add(l)
    return {n: pairs[n] for n in names if n in pairs}
