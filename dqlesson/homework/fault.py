"""Calling a student's code safely, and the check's own faults: the one place for both.

- :func:`call` runs one call into student code and returns ``(True, value)`` or
  ``(False, "raised KeyError: …")``; it never raises for an ``Exception`` of the student's.
- Each call may use :data:`CALL_CPU_LIMIT` seconds of **CPU time** (``ITIMER_PROF``: a loaded
  machine slows a call down in wall time, not in CPU time), with a wall-clock backstop
  :data:`CALL_WALL_LIMIT` for a call that only waits. Both are enforced where Python allows
  signals (the main thread on Unix — a notebook kernel); elsewhere (Pyodide, another thread)
  the call runs without them. A call stopped by them is "took more than N s of CPU — check …",
  never "an endless loop": a slow right answer is slow, not wrong.
- :func:`time_budget` bounds a whole check in CPU time: once its seconds are spent, :func:`call`
  no longer calls anything and says so. Between calls this works everywhere.
- :func:`fault_row` is the wrapper for faults of the check itself: a bug of dqlesson's check
  becomes one row ``check`` with one wording, never a traceback at the student; :func:`judged`
  is the same for a check that returns its report, and :func:`fault_text` the one wording (also
  of a fault the student's kernel recorded).

>>> call(int, "12")
(True, 12)
>>> from dqlesson.homework.report import CheckReport
>>> report = CheckReport("Checking")
>>> with fault_row(report):
...     raise RuntimeError("a bug of the check")
>>> print(report)
Checking: some checks failed
  check  FAILED      the check itself failed (RuntimeError: a bug of the check); your answer may be right — tell your instructor
"""
from __future__ import annotations

import contextlib
import signal
import threading
import time

import numpy as np

from .report import FAILED, NOTE, CheckReport

__all__ = ["CALL_CPU_LIMIT", "CALL_WALL_LIMIT", "CHECK_CPU_LIMIT",
           "TooSlow", "cpu_limit", "time_budget", "call", "changed_argument", "error_text", "fault_row",
           "judged", "fault_text", "faults_in", "FAULT_HEAD", "MESSAGE_LENGTH"]

#: CPU seconds one call into the student's code may take. Generous: a right sympy-lambdified
#: class takes milliseconds; a sympy ``simplify`` inside ``fkm`` takes seconds.
CALL_CPU_LIMIT = 10.0
#: Wall seconds after which a call that barely uses the CPU (it waits: ``input()``, a sleep) stops.
CALL_WALL_LIMIT = 60.0
#: CPU seconds all the calls of one check may take together.
CHECK_CPU_LIMIT = 60.0

#: An exception's message is cut to this many characters in a report line.
MESSAGE_LENGTH = 160

_deadline = [None]      # the CPU time (time.process_time) at which the running check's budget ends, or None


class TooSlow(Exception):
    """A call into student code ran past its CPU (or wall) time limit."""


def _slow_text(seconds, wall=False):
    if wall:
        return (f"did not return after {seconds:.3g} s while barely using the CPU — check for input(), "
                f"time.sleep or a plt.pause in it")
    return (f"took more than {seconds:.3g} s of CPU, where a right answer takes milliseconds — check for sympy "
            f"work (simplify, subs) done at every call instead of once, or a loop that runs far more often than "
            f"needed")


@contextlib.contextmanager
def cpu_limit(seconds, wall=None):
    """Raise :class:`TooSlow` in the block after ``seconds`` of CPU time (or ``wall`` seconds of wall time).

    Parameters
    ----------
    seconds : float
        CPU seconds the block may use (``ITIMER_PROF``: the process's user and system time).
    wall : float, optional
        Wall seconds after which the block stops anyway (default ``max(CALL_WALL_LIMIT, 6 * seconds)``).
        Where signals cannot be used (no ``setitimer``, as in Pyodide, or not the main thread)
        the block runs without either limit.
    """
    usable = hasattr(signal, "setitimer") and threading.current_thread() is threading.main_thread()
    if not usable:
        yield
        return
    wall = max(CALL_WALL_LIMIT, 6 * seconds) if wall is None else wall

    def on_cpu(signum, frame):
        raise TooSlow(_slow_text(seconds))

    def on_wall(signum, frame):
        raise TooSlow(_slow_text(wall, wall=True))

    previous = signal.signal(signal.SIGPROF, on_cpu), signal.signal(signal.SIGALRM, on_wall)
    signal.setitimer(signal.ITIMER_PROF, seconds)
    signal.setitimer(signal.ITIMER_REAL, wall)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGPROF, previous[0])
        signal.signal(signal.SIGALRM, previous[1])


@contextlib.contextmanager
def time_budget(seconds=None):
    """All :func:`call` s in the block share ``seconds`` of CPU (default :data:`CHECK_CPU_LIMIT`).

    A nested budget keeps the outer one's end if that comes first.
    """
    seconds = CHECK_CPU_LIMIT if seconds is None else seconds
    previous = _deadline[0]
    end = time.process_time() + seconds
    _deadline[0] = end if previous is None else min(previous, end)
    try:
        yield
    finally:
        _deadline[0] = previous


def error_text(e):
    """``"raised KeyError: …"``: an exception as a report line writes it (first line, cut)."""
    text = str(e).strip().splitlines()[0] if str(e).strip() else ""
    text = text if len(text) <= MESSAGE_LENGTH else text[:MESSAGE_LENGTH - 3] + "..."
    return f"raised {type(e).__name__}" + (f": {text}" if text else "")


def call(function, *args, **kwargs):
    """Call ``function(*args, **kwargs)`` within the CPU-time limits; never raises for the caller.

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
        ``"raised KeyError: …"``, ``"took more than … s of CPU — check …"`` or, once the
        check's :func:`time_budget` is spent, ``"was not called: …"``.

    >>> call(int, "twelve")
    (False, "raised ValueError: invalid literal for int() with base 10: 'twelve'")
    """
    seconds = CALL_CPU_LIMIT
    spent = "the check's CPU time for all calls ran out (are your methods slow?)"
    if _deadline[0] is not None:
        left = _deadline[0] - time.process_time()
        if left <= 0:
            return False, f"was not called: {spent}"
        seconds = min(seconds, left)
    try:
        with cpu_limit(seconds):
            return True, function(*args, **kwargs)
    except TooSlow as e:
        return False, str(e) if seconds == CALL_CPU_LIMIT or "CPU" not in str(e) else f"was stopped: {spent}"
    except (Exception, SystemExit) as e:  # noqa: BLE001 — any student bug becomes a report line
        return False, error_text(e)


def changed_argument(after):
    """The problem of a method that changed its joint values in place (``after``: what they became)."""
    shown = ", ".join(f"{v:g}" for v in np.ravel(after))
    return (f"changed its argument in place (theta became [{shown}]): a controller's θ would change with it — "
            f"compute new values, never assign into theta")


#: How every fault of the check itself begins.
FAULT_HEAD = "the check itself failed"


def fault_text(e):
    """The one wording of a fault of the check itself (not of the student's answer).

    ``e`` is the exception, or the text ``"KeyError: …"`` a check in the student's kernel
    recorded of one (the grader judges that record elsewhere).

    >>> fault_text("KeyError: 'q'") == fault_text(KeyError("q"))
    True
    """
    text = e if isinstance(e, str) else f"{type(e).__name__}: {e}"
    return f"{FAULT_HEAD} ({text[:MESSAGE_LENGTH]}); your answer may be right — tell your instructor"


def faults_in(reports):
    """The faults of the check itself among the rows of ``reports``, as ``"<title>: <message>"``.

    >>> from dqlesson.homework.report import CheckReport
    >>> report = CheckReport("Checking the run")
    >>> with fault_row(report):
    ...     1 / 0
    >>> faults_in([report])
    ['Checking the run: the check itself failed (ZeroDivisionError: division by zero); your answer may be right — tell your instructor']
    """
    return [f"{report.title}: {message}" for report in reports for _, status, message in report.rows
            if status == "failed" and message.startswith(FAULT_HEAD)]


@contextlib.contextmanager
def fault_row(report, part="check"):
    """Turn an exception of the check's own code in the block into a row ``part`` of ``report``.

    Parameters
    ----------
    report : CheckReport
        The report the row is added to (its earlier rows stay).
    part : str
        The row's name.
    """
    try:
        yield report
    except Exception as e:  # noqa: BLE001 — a check never raises at the student
        report.add(part, FAILED, fault_text(e))


def judged(title, compute, *, withheld=(), note=None):
    """``compute()``'s report (or list of reports); a fault of the check becomes a report ``title``
    with one row ``check``.

    Parameters
    ----------
    title : str
        The title of the report that says the check failed.
    compute : callable
        The check: returns a CheckReport or a list of them.
    withheld : tuple of str, optional
        Modules the grading kernel withholds (dotted names) that ``compute`` may need.
    note : str, optional
        With ``withheld``: the note given instead of a fault when one of them cannot be imported
        (in the grading kernel, where the grader judges outside the kernel).

    Returns
    -------
    CheckReport or list of CheckReport
        What ``compute`` returns, or the one report that says the check failed.

    >>> print(judged("Checking", lambda: 1 / 0))
    Checking: some checks failed
      check  FAILED      the check itself failed (ZeroDivisionError: division by zero); your answer may be right — tell your instructor
    """
    report = CheckReport(title)
    with fault_row(report):
        try:
            return compute()
        except ImportError as e:
            if not (note and any(module in str(e) for module in withheld)):
                raise
            report.add("check", NOTE, note)
    return report
