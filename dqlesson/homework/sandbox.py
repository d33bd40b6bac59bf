"""Calling a student's code safely: a time limit, no exception ever escapes, figures inspected.

- :func:`call` runs one call into student code and returns ``(True, value)`` or
  ``(False, "raised KeyError: …")``; it never raises for an ``Exception`` of the student's.
- Each call gets :data:`CALL_TIME_LIMIT` seconds, enforced with ``SIGALRM`` where Python
  allows it (the main thread on Unix — a notebook kernel). Elsewhere, or in C code that never
  returns to Python, a method that loops forever cannot be stopped from inside.
- :func:`new_figures` and :func:`drawn_points` collect the matplotlib figures a call opens and
  the points drawn in them. This module never imports matplotlib: it uses ``pyplot`` only if
  it is already loaded (``dqlesson.drawing`` is the only module that imports it).
"""
from __future__ import annotations

import contextlib
import signal
import sys
import threading

import numpy as np

__all__ = ["CALL_TIME_LIMIT", "TooSlow", "time_limit", "call", "new_figures", "drawn_points"]

#: Seconds that one call into the student's code may take before it counts as hanging.
CALL_TIME_LIMIT = 2.0

#: An exception's message is cut to this many characters in a report line.
MESSAGE_LENGTH = 160


class TooSlow(Exception):
    """A call into student code ran past its time limit."""


@contextlib.contextmanager
def time_limit(seconds):
    """Raise :class:`TooSlow` in the block after ``seconds`` (main thread on Unix only).

    Parameters
    ----------
    seconds : float
        The time the block may take. Where ``SIGALRM`` cannot be used (no ``setitimer``, or
        not the main thread) the block runs without a limit.
    """
    usable = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def alarm(signum, frame):
        raise TooSlow(f"did not return within {seconds:g} s (an endless loop?)")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def call(function, *args):
    """Call ``function(*args)`` within :data:`CALL_TIME_LIMIT`; never raises for the caller.

    Parameters
    ----------
    function : callable
        The student's function or method.
    *args
        Its arguments.

    Returns
    -------
    (bool, object)
        ``(True, value)`` with what it returned, or ``(False, text)`` with what went wrong:
        ``"raised KeyError: …"`` (the first line of the message, at most
        :data:`MESSAGE_LENGTH` characters) or ``"did not return within … s (an endless loop?)"``.

    >>> call(int, "12")
    (True, 12)
    >>> call(int, "twelve")
    (False, "raised ValueError: invalid literal for int() with base 10: 'twelve'")
    """
    try:
        with time_limit(CALL_TIME_LIMIT):
            return True, function(*args)
    except TooSlow as e:
        return False, str(e)
    except Exception as e:  # noqa: BLE001 — any student bug becomes a report line
        text = str(e).strip().splitlines()[0] if str(e).strip() else ""
        text = text if len(text) <= MESSAGE_LENGTH else text[:MESSAGE_LENGTH - 3] + "..."
        return False, f"raised {type(e).__name__}" + (f": {text}" if text else "")


@contextlib.contextmanager
def new_figures():
    """Collect the matplotlib figures a call opens (closed afterwards, so the check shows none).

    ``plt.show()`` is silenced during the block so that the figure stays to be inspected.

    Yields
    ------
    set of int
        The numbers of the figures open before the block (empty if pyplot is not loaded).
    """
    plt = sys.modules.get("matplotlib.pyplot")
    before = set(plt.get_fignums()) if plt else set()
    show = plt.show if plt else None
    if plt:
        plt.show = lambda *args, **kwargs: None
    try:
        yield before
    finally:
        if plt:
            plt.show = show
        plt = sys.modules.get("matplotlib.pyplot")   # the call may have loaded pyplot itself
        if plt:
            for number in sorted(set(plt.get_fignums()) - before):
                plt.close(number)


def drawn_points(returned, before):
    """The xy points of every line and scatter in the returned axes or in the new figures.

    Parameters
    ----------
    returned : object
        What the plotting call returned: its points count if it is a matplotlib ``Axes``.
    before : set of int
        The figures open before the call, as :func:`new_figures` yields them.

    Returns
    -------
    numpy.ndarray or None
        The points, shape (k, 2) (k may be 0), or None if there is no axes to look at.
    """
    plt = sys.modules.get("matplotlib.pyplot")
    axes = []
    if hasattr(returned, "get_lines"):
        axes.append(returned)
    if plt:
        for number in sorted(set(plt.get_fignums()) - before):
            axes.extend(plt.figure(number).axes)
    if not axes:
        return None
    points = [np.zeros((0, 2))]
    for ax in axes:
        for line in ax.get_lines():
            points.append(np.asarray(line.get_xydata(), dtype=float).reshape(-1, 2))
        for collection in ax.collections:
            points.append(np.asarray(collection.get_offsets(), dtype=float).reshape(-1, 2))
    return np.concatenate(points)
