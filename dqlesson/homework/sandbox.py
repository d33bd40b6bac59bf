"""Calling a student's code safely: a time limit per call and per check, no exception escapes.

- :func:`call` runs one call into student code and returns ``(True, value)`` or
  ``(False, "raised KeyError: …")``; it never raises for an ``Exception`` of the student's.
- Each call gets :data:`CALL_TIME_LIMIT` seconds, enforced with ``SIGALRM`` where Python
  allows it (the main thread on Unix — a notebook kernel). Where it cannot be used (Pyodide
  and JupyterLite have no ``signal.setitimer``; a thread other than the main one) the call
  runs without that limit, and a method that loops forever cannot be stopped from inside.
- :func:`time_budget` bounds a whole check: once its seconds are spent, :func:`call` no longer
  calls anything and says so. Between calls this works everywhere, Pyodide included.
- :func:`call_with_theta` passes joint values as a fresh numpy array and reports a method
  that changed them in place.
- :func:`dqlesson_origin` tells dqlesson's own classes, methods and runs from the student's.
"""
from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
import types

import numpy as np

__all__ = ["CALL_TIME_LIMIT", "CHECK_TIME_LIMIT", "TooSlow", "alarm_after", "time_budget", "call",
           "call_with_theta", "dqlesson_origin"]

#: dqlesson's folder: code in it is dqlesson's own.
_PACKAGE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: Seconds that one call into the student's code may take before it counts as hanging.
CALL_TIME_LIMIT = 2.0
#: Seconds that all the calls of one check may take together.
CHECK_TIME_LIMIT = 30.0

#: An exception's message is cut to this many characters in a report line.
MESSAGE_LENGTH = 160

_deadline = [None]      # the end of the running check's time budget (time.monotonic), or None


class TooSlow(Exception):
    """A call into student code ran past its time limit."""


@contextlib.contextmanager
def alarm_after(seconds):
    """Raise :class:`TooSlow` in the block after ``seconds`` (main thread on Unix only).

    Parameters
    ----------
    seconds : float
        The time the block may take. Where ``SIGALRM`` cannot be used (no ``setitimer``, as in
        Pyodide, or not the main thread) the block runs without a limit.
    """
    usable = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return

    def alarm(signum, frame):
        raise TooSlow(f"did not return within {seconds:.3g} s (an endless loop?)")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


@contextlib.contextmanager
def time_budget(seconds=None):
    """All :func:`call` s in the block share ``seconds`` (default :data:`CHECK_TIME_LIMIT`).

    A nested budget keeps the outer one's end if that comes first.
    """
    seconds = CHECK_TIME_LIMIT if seconds is None else seconds
    previous = _deadline[0]
    end = time.monotonic() + seconds
    _deadline[0] = end if previous is None else min(previous, end)
    try:
        yield
    finally:
        _deadline[0] = previous


def _error_text(e):
    text = str(e).strip().splitlines()[0] if str(e).strip() else ""
    text = text if len(text) <= MESSAGE_LENGTH else text[:MESSAGE_LENGTH - 3] + "..."
    return f"raised {type(e).__name__}" + (f": {text}" if text else "")


def call(function, *args, **kwargs):
    """Call ``function(*args, **kwargs)`` within the time limits; never raises for the caller.

    Parameters
    ----------
    function : callable
        The student's function or method (or a conversion that runs student code, such as
        ``numpy.asarray`` on an object of the student's).
    *args, **kwargs
        Its arguments.

    Returns
    -------
    (bool, object)
        ``(True, value)`` with what it returned, or ``(False, text)`` with what went wrong:
        ``"raised KeyError: …"`` (the first line of the message, at most
        :data:`MESSAGE_LENGTH` characters), ``"did not return within … s (an endless loop?)"``
        or, once the check's :func:`time_budget` is spent, ``"was not called: …"``.

    >>> call(int, "12")
    (True, 12)
    >>> call(int, "twelve")
    (False, "raised ValueError: invalid literal for int() with base 10: 'twelve'")
    """
    seconds, out_of_budget = CALL_TIME_LIMIT, "the check's time for all calls ran out (are your methods slow?)"
    if _deadline[0] is not None:
        left = _deadline[0] - time.monotonic()
        if left <= 0:
            return False, f"was not called: {out_of_budget}"
        seconds = min(seconds, left)
    try:
        with alarm_after(seconds):
            return True, function(*args, **kwargs)
    except TooSlow as e:
        return False, str(e) if seconds == CALL_TIME_LIMIT else f"was stopped: {out_of_budget}"
    except (Exception, SystemExit) as e:  # noqa: BLE001 — any student bug becomes a report line
        return False, _error_text(e)


def call_with_theta(method, theta):
    """Call ``method(theta)`` with the joint values as a fresh float array; catch in-place changes.

    Parameters
    ----------
    method : callable
        The student's ``fkm``, ``translation_jacobian`` or ``plot``.
    theta : sequence of float
        The joint values [rad].

    Returns
    -------
    (bool, object)
        As :func:`call`; a call that changed its argument is ``(False, "changed its argument …")``
        — a controller passes its own θ, which would change with it.

    >>> def doubles(theta):
    ...     theta *= 2
    >>> call_with_theta(doubles, [0.5, 1.0])[1]
    "changed its argument in place (theta became [1, 2]): a controller's θ would change with it — compute new values, never assign into theta"
    """
    argument = np.array(theta, dtype=float)
    ok, value = call(method, argument)
    if not np.array_equal(argument, np.asarray(theta, dtype=float)):
        after = ", ".join(f"{v:g}" for v in argument)
        return False, (f"changed its argument in place (theta became [{after}]): a controller's θ would change "
                       f"with it — compute new values, never assign into theta")
    return ok, value


def dqlesson_origin(obj):
    """The dqlesson module ``obj`` (a class, function, method, property or instance) comes from, or None.

    A function counts as dqlesson's if its code lives in dqlesson's files; a class (or an
    instance's class) if dqlesson's module really holds it under its name — a class written
    in a notebook or a doctest never does.

    >>> from dqlesson.robots import TwoDofPlanarRobot
    >>> dqlesson_origin(TwoDofPlanarRobot), dqlesson_origin(TwoDofPlanarRobot(1, 1).fkm)
    ('dqlesson.robots', 'dqlesson.robots')
    >>> class TwoDofPlanarRobot:
    ...     def fkm(self, theta):
    ...         return theta
    >>> dqlesson_origin(TwoDofPlanarRobot), dqlesson_origin(TwoDofPlanarRobot().fkm), dqlesson_origin([1, 2])
    (None, None, None)
    """
    target = getattr(obj, "__func__", obj)
    if isinstance(target, property):
        target = target.fget
    code = getattr(target, "__code__", None)
    if isinstance(code, types.CodeType):        # not the descriptor that the class of functions holds
        inside = os.path.abspath(code.co_filename).startswith(_PACKAGE + os.sep)
        return getattr(target, "__module__", None) if inside else None
    klass = target if isinstance(target, type) else type(target)
    name = getattr(klass, "__module__", "")
    if not (name == "dqlesson" or name.startswith("dqlesson.")) or name not in sys.modules:
        return None
    found = sys.modules[name]
    for part in klass.__qualname__.split("."):
        found = getattr(found, part, None)
    return name if found is klass else None
