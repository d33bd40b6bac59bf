"""The report a homework check returns: one row a part, and how numbers are written in it.

A row is ``(part, status, message)``; the status is one of :data:`PASSED`, :data:`FAILED`,
:data:`NOT_TESTED` (a part that could not run because an earlier one failed) and :data:`NOTE`
(information that does not fail the check).
"""
from __future__ import annotations

import dataclasses
import html

import numpy as np

__all__ = ["PASSED", "FAILED", "NOT_TESTED", "NOTE", "CheckReport", "show",
           "number_text", "vector_text", "theta_text", "matrix_text", "lengths_text"]

PASSED, FAILED, NOT_TESTED, NOTE = "passed", "failed", "not tested", "note"

#: Below this size a number is the rounding noise of a zero and is written as ``0``.
ZERO_NOISE = 1e-12
#: Below this size (and above the noise) a number is written in scientific notation.
SMALL = 1e-4


@dataclasses.dataclass
class CheckReport:
    """The result of a check: a title and rows ``(part, status, message)``.

    ``status`` is ``"passed"``, ``"failed"``, ``"not tested"`` (a part that could not run
    because an earlier one failed) or ``"note"`` (information that does not fail the check).
    Printed, it is a text table; in a notebook, an HTML one.

    Parameters
    ----------
    title : str
        The first line of the report, e.g. ``"Checking TwoDofPlanarRobot"``.
    rows : list of (str, str, str), optional
        The rows so far; :meth:`add` appends one.

    >>> report = CheckReport("Checking a hand-made report")
    >>> report.add("fkm", PASSED, "right for 18 inputs")
    >>> report.add("plot", NOT_TESTED, "needs fkm")
    >>> print(report)
    Checking a hand-made report: some checks failed
      fkm   PASSED      right for 18 inputs
      plot  NOT TESTED  needs fkm
    >>> report.passed, report.status("plot"), report.message("fkm")
    (False, 'not tested', 'right for 18 inputs')
    """

    title: str
    rows: list = dataclasses.field(default_factory=list)

    def add(self, part, status, message=""):
        """Append the row ``(part, status, message)``.

        Parameters
        ----------
        part : str
            The name of the part checked (a method, or a step of the run).
        status : str
            :data:`PASSED`, :data:`FAILED`, :data:`NOT_TESTED` or :data:`NOTE`.
        message : str, optional
            What was found: the input that exposed a fault, what came back, what was expected.
        """
        self.rows.append((part, status, message))

    def add_first(self, parts, status, message, why):
        """Row ``parts[0]`` with ``status`` and ``message``, and each later part "not tested" with ``why``
        (e.g. "needs the history"): a report whose first part decides that the rest cannot be judged."""
        self.add(parts[0], status, message)
        for part in parts[1:]:
            self.add(part, NOT_TESTED, why)

    @property
    def passed(self) -> bool:
        """True when no row failed and none was left untested."""
        return all(status in (PASSED, NOTE) for _, status, _ in self.rows)

    @property
    def problem(self):
        """The message of the first row that failed (else of the first left untested); None when it passed."""
        for wanted in (FAILED, NOT_TESTED):
            found = next((m for _, status, m in self.rows if status == wanted), None)
            if found is not None:
                return found
        return None

    def status(self, part):
        """The status of ``part`` (the first row with that name)."""
        return next(s for p, s, _ in self.rows if p == part)

    def message(self, part):
        """The message of ``part`` (the first row with that name)."""
        return next(m for p, _, m in self.rows if p == part)

    def __str__(self):
        verdict = "all checks passed" if self.passed else "some checks failed"
        width = max(len(p) for p, _, _ in self.rows) if self.rows else 0
        lines = [f"{self.title}: {verdict}"]
        lines += [f"  {p:<{width}}  {s.upper():<10}  {m}".rstrip() for p, s, m in self.rows]
        return "\n".join(lines)

    __repr__ = __str__

    _COLOURS = {PASSED: "#1a7f37", FAILED: "#cf222e", NOT_TESTED: "#9a6700", NOTE: "#0969da"}
    _MARKS = {PASSED: "✔", FAILED: "✘", NOT_TESTED: "–", NOTE: "ℹ"}

    def _repr_html_(self):
        verdict = ("<span style='color:#1a7f37'>all checks passed</span>" if self.passed
                   else "<span style='color:#cf222e'>some checks failed</span>")
        cells = "".join(
            f"<tr><td style='text-align:left'><code>{html.escape(p)}</code></td>"
            f"<td style='text-align:left;color:{self._COLOURS[s]};white-space:nowrap'>{self._MARKS[s]} {s}</td>"
            f"<td style='text-align:left'>{html.escape(m)}</td></tr>"
            for p, s, m in self.rows)
        return (f"<div><b>{html.escape(self.title)}</b>: {verdict}"
                f"<table><thead><tr><th style='text-align:left'>part</th><th style='text-align:left'>result</th>"
                f"<th style='text-align:left'>details</th></tr></thead><tbody>{cells}</tbody></table></div>")


def show(report):
    """Show ``report``: its HTML table in a notebook, its text where no IPython kernel runs.

    Parameters
    ----------
    report : CheckReport
        The report to show. IPython comes with ipywidgets, a dependency of dqlesson; outside a
        kernel its ``display`` prints the text.
    """
    try:
        from IPython.display import display   # here, not at import: a check need not load IPython
        display(report)
    except Exception:  # noqa: BLE001 — showing a report never raises
        print(report)


# ---------------------------------------------------------------------- numbers in messages
def number_text(x):
    """A number as a message writes it: 6 significant digits, ``0`` for rounding noise.

    Parameters
    ----------
    x : float
        The number.

    Returns
    -------
    str
        ``"0"`` below :data:`ZERO_NOISE`, ``"%.6g"`` from :data:`SMALL` on, ``"%.2e"`` between.

    >>> number_text(1e-17), number_text(3.14159265), number_text(2.96e-5)
    ('0', '3.14159', '2.96e-05')
    """
    x = float(x)
    if abs(x) < ZERO_NOISE:
        return "0"
    return f"{x:.6g}" if abs(x) >= SMALL else f"{x:.2e}"


def texts_apart(a, b):
    """Two numbers (or arrays) as a message writes them, with the digits it takes to tell them apart:
    a message never shows two values that print alike as different.

    Parameters
    ----------
    a, b : float or array_like
        What the student gave and what was expected (arrays as ``[x, y, …]``).

    Returns
    -------
    (str, str)
        Both at :func:`number_text`'s 6 digits when they differ there, else at 9, 12 or 17.

    >>> texts_apart(0.3926990817, 0.3926990)          # equal at 6 digits: written with 9
    ('0.392699082', '0.392699')
    >>> texts_apart(2.5, 2.0)
    ('2.5', '2')
    >>> texts_apart([1.0, 2.0], [1.0, 2.5])
    ('[1, 2]', '[1, 2.5]')
    """
    def text(value, digits):
        array = np.asarray(value, dtype=float)
        write = number_text if digits == 6 else (lambda x: f"{float(x):.{digits}g}")
        return write(array) if array.ndim == 0 else "[" + ", ".join(write(x) for x in array.ravel()) + "]"

    for digits in (6, 9, 12, 17):
        first, second = text(a, digits), text(b, digits)
        if first != second:
            break
    return first, second


def vector_text(v):
    """A vector (any shape, flattened) as ``(x, y, z)``; :func:`number_text` for each entry."""
    return "(" + ", ".join(number_text(x) for x in np.ravel(v)) + ")"


def theta_text(theta):
    """Joint values as ``[θ1, θ2]``, as a call ``fkm([θ1, θ2])`` writes them."""
    return "[" + ", ".join(number_text(x) for x in theta) + "]"


def matrix_text(M):
    """A matrix as ``[a, b; c, d; ...]``, one row after the other."""
    return "[" + "; ".join(", ".join(number_text(x) for x in row) for row in np.asarray(M)) + "]"


def lengths_text(l1, l2):
    """Link lengths as ``l1=…, l2=…``."""
    return f"l1={number_text(l1)}, l2={number_text(l2)}"
