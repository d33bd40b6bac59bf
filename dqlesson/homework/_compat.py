"""The one place where the homework checks read a private name of matplotlib.

A check watches a student's ``plot`` without disturbing pyplot's state (``homework.figures``):
it must find a pyplot figure by its number and the active figure *without making any figure
current*, which ``plt.figure(n)`` and ``plt.gcf()`` would do (``plt.gcf()`` even makes one).
pyplot keeps its figures in ``matplotlib._pylab_helpers.Gcf``, read here and nowhere else.
``tests/test_homework_compat.py`` fails loudly, by name, when it changes.

This module imports nothing of matplotlib: it reads what is already loaded (the checks use
pyplot only when the student's code has loaded it).
"""
from __future__ import annotations

import sys

__all__ = ["pyplot_figure", "active_figure_number"]


def _gcf():
    return sys.modules["matplotlib._pylab_helpers"].Gcf


def pyplot_figure(number):
    """pyplot's figure ``number`` (a :class:`matplotlib.figure.Figure`), left as current as it was."""
    return _gcf().figs[number].canvas.figure


def active_figure_number():
    """The number of pyplot's current figure, or None when there is none (none is made)."""
    manager = _gcf().get_active()
    return None if manager is None else manager.num
