"""The one reader of a student's histories and series, for every homework.

- :func:`read_rows` — a history of vectors (joint values θ_k, one row per step): a list of
  rows (lists, arrays, columns (n, 1) mixed), an array (N, n) or (n, N) or (N, n, 1), an object
  with the rows as an attribute. It keeps what the rows tell beyond their numbers: the float
  type the student computed with (float32 is judged with float32's rounding), and whether the
  list holds **the same array object** several times (``q += tau*u; history.append(q)``: every
  stored row is the last θ).
- :func:`read_series` — several labelled or unlabelled series (norms per step, or histories): a
  dict (its keys read as labels), a list of lists, an array in either orientation, error
  vectors as their norms — a :class:`SeriesSet`.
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
>>> read_series({"b": [1, 2], "a": [3, 4]}).labels
['b', 'a']
>>> match_series({0: [1.0, 0.5], 1: [2.0, 1.0]}, {"slow": [2.0, 1.0], "fast": [1.0, 0.5]})
{'slow': 1, 'fast': 0}
"""
from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from .fault import call
from .report import FAILED, NOT_TESTED
from .values import float_array

__all__ = ["UNANSWERED", "SKELETON", "problem_status", "Series", "SeriesSet", "AliasedRows", "aliased_rows", "as_array", "float_type", "read_rows", "read_series", "match_series", "rounding", "MAX_ROWS", "MAX_SERIES"]

#: The longest history or series judged; a longer one is a problem of that answer.
MAX_ROWS = 200_000
#: The most series in one answer.
MAX_SERIES = 64


#: What a reader says of ``None``, the skeleton's placeholder, after the value's name.
UNANSWERED = "is None: not answered yet"


#: How a call into a skeleton's ``raise NotImplementedError("… is not written yet")`` reads.
SKELETON = "raised NotImplementedError"


def problem_status(problem):
    """The row status of a ``problem``: "not tested" for an answer still the skeleton's — ``None``, or a
    function that raises NotImplementedError — (no points, never a pass, and no failure either),
    "failed" for any other.

    >>> problem_status(read_rows(None, 2, name="q").problem), problem_status("is the text 'q'")
    ('not tested', 'failed')
    >>> problem_status("fkm([0.3, -1.2]) raised NotImplementedError: fkm is not written yet")
    'not tested'
    """
    return NOT_TESTED if problem.endswith(UNANSWERED) or SKELETON in problem else FAILED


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
    """A history known to have been one array appended again and again (as a recorded answer says)."""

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
        return Series(None, problem=f"{name} {UNANSWERED}")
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


@dataclasses.dataclass
class SeriesSet:
    """Several series read (:func:`read_series`).

    Attributes
    ----------
    series : list of numpy.ndarray
        One (N,) float array per series (``width`` given: (N, width), rows of a history each).
    labels : list or None
        The label of each series (a dict's keys, through ``key``), or None when unlabelled: then
        :func:`match_series` tells which series is which.
    vectors : bool
        Some series came as vectors per step (error vectors) and were read as their norms.
    aliased : list of int
        The series (positions) whose rows were one array appended again and again.
    dtype : numpy.dtype
        The narrowest float type among the series (float32 is judged with float32's rounding).
    """

    series: list
    labels: list | None = None
    vectors: bool = False
    aliased: list = dataclasses.field(default_factory=list)
    dtype: np.dtype = np.dtype(float)


def _scalars(value, vectors):
    """One series of scalars as an (N,) array; vectors per step (N, m), m in ``vectors``, as their norms.

    Returns ``(array, problem, normed)``."""
    array, problem = float_array(value)
    if array is None:
        return None, problem, False
    if array.ndim == 2 and array.shape[1] in vectors and array.shape[0] > max(vectors):
        return np.linalg.norm(array, axis=1), None, True
    if array.ndim == 2 and 1 in array.shape:
        array = array.ravel()
    if array.ndim != 1:
        return None, f"has shape {array.shape}, not one number a step", False
    return array, None, False


def _entries(value, count, width, vectors):
    """The student's container as a list of entries (one per series)."""
    if isinstance(value, dict):
        ok, items = call(lambda: list(value.items()))
        if not ok:
            raise ValueError(items)
        return [k for k, _ in items], [v for _, v in items]
    few = (count or MAX_SERIES) + 1                       # more rows than this: one column per series
    array, _ = float_array(value)
    depth = 1 if width is None else 2
    if array is not None and array.ndim == depth + 1:
        turned = array.T if width is None else array.transpose(1, 0, 2)
        return None, list(turned if array.shape[0] > few >= array.shape[1] else array)
    if array is not None and array.ndim == depth:
        return None, [array]                                  # one series (or a few typed numbers)
    if array is not None and width is None and array.ndim == 3 and array.shape[2] in vectors:
        return None, list(array if array.shape[0] <= few else array.transpose(1, 0, 2))
    ok, entries = call(list, value)
    if not ok:
        raise ValueError(f"cannot be read as a sequence ({entries})")
    return None, entries


def read_series(value, *, key=None, count=None, width=None, vectors=(), each="series", limit=MAX_SERIES,
                rows=MAX_ROWS):
    """Several series — one per controller, say — labelled (a dict) or not (a list, an array).

    Parameters
    ----------
    value : dict, sequence or array
        A dict ``{label: series}``, a list of series, an array (count, N) or (N, count); each
        series a list or array of N numbers (or (N, m) vectors, m in ``vectors``: their norms),
        or, with ``width``, N rows of ``width`` numbers (:func:`read_rows`).
    key : callable, optional
        A dict key to its label (e.g. the text "lambda=0.1" to 0.1), None when it is no label: then
        the series count as unlabelled.
    count : int, optional
        How many series are expected: tells an array's orientation and the words of a message.
    width : int, optional
        Read each series as a history of ``width``-vectors instead of scalars.
    vectors : tuple of int
        Row sizes of vectors per step that are read as their norms (error vectors: (3, 4, 8)).
    each : str
        What one series is, for a message ("controller").
    limit, rows : int
        The most series, and the most numbers (rows) in one, that are judged.

    Returns
    -------
    SeriesSet

    Raises
    ------
    ValueError
        What cannot be read, from the student's point of view, after the value's name ("is None").

    >>> read = read_series({"lambda=0.1": [1, 2], "lambda=0": [3, 4]},
    ...                    key=lambda k: float(k.split("=")[1]))
    >>> read.labels, [s.tolist() for s in read.series]
    ([0.1, 0.0], [[1.0, 2.0], [3.0, 4.0]])
    >>> read_series(np.zeros((50, 3)), count=3).series[0].shape           # N×3: one column per series
    (50,)
    """
    if value is None:
        raise ValueError(UNANSWERED)
    if isinstance(value, (str, bytes)):
        raise ValueError(f"is the text {value[:40]!r}")
    keys, entries = _entries(value, count, width, vectors)
    labels = None
    if keys is not None:
        labels = [k if key is None else key(k) for k in keys]
        labels = None if any(label is None for label in labels) else labels
    if len(entries) > limit:
        raise ValueError(f"holds {len(entries)} entries: one for each of the {count or limit} {each}s")
    found = SeriesSet([], labels)
    for i, entry in enumerate(entries):
        if width is None:
            series, problem, normed = _scalars(entry, vectors)
            found.vectors = found.vectors or normed
        else:
            read = read_rows(entry, width, name="")
            series, problem = read.rows, read.problem and read.problem.strip()
            if read.aliased:
                found.aliased.append(i)
            found.dtype = read.dtype if read.dtype.itemsize < found.dtype.itemsize else found.dtype
        if series is None:
            raise ValueError(f"its entry {i + 1} {problem}")
        if len(series) > rows:
            raise ValueError(f"its entry {i + 1} has {len(series)} samples, more than the {rows} judged")
        found.series.append(series)
    return found


def _distance(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n = min(a.size, b.size)
    if n == 0:
        return math.inf
    scale = float(np.max(np.abs(b[:n]))) or 1.0
    return float(np.max(np.abs(a[:n] - b[:n]))) / scale + abs(a.size - b.size) / max(a.size, b.size)


def match_series(found, expected, fits=None):
    """Match each expected series to the found one it is nearest to, by value (one to one).

    Parameters
    ----------
    found : dict or list
        ``{label: series}``, or a list (labels 0, 1, …) as :class:`SeriesSet`'s ``series``.
    expected : dict
        ``{name: series}`` the right series, one per controller.
    fits : callable, optional
        ``fits(found series, expected series)``: whether the pair may be matched at all (a pair
        that does not fit is never matched, however near).

    Returns
    -------
    dict
        ``{expected name: found label}`` for as many as can be matched: the best total fit when up
        to 8 series all find a pair that fits, the nearest pair first otherwise.
    """
    found = dict(enumerate(found)) if isinstance(found, (list, tuple)) else found
    names, labels = list(expected), list(found)
    cost = {(n, l): _distance(found[l], expected[n]) for n in names for l in labels
            if fits is None or fits(found[l], expected[n])}
    k = min(len(names), len(labels))
    if 0 < k and len(names) <= 8 and len(labels) <= 8:
        options = [(sum(cost[n, l] for n, l in zip(chosen, perm)), chosen, perm)
                   for chosen in itertools.combinations(names, k) for perm in itertools.permutations(labels, k)
                   if all((n, l) in cost for n, l in zip(chosen, perm))]
        if options:
            best = min(options)
            return {n: l for n, l in zip(best[1], best[2])}
    pairs, used_n, used_l = {}, set(), set()
    for (n, l), _ in sorted(cost.items(), key=lambda item: item[1]):
        if n not in used_n and l not in used_l:
            pairs[n] = l
            used_n.add(n)
            used_l.add(l)
    return {n: pairs[n] for n in names if n in pairs}
