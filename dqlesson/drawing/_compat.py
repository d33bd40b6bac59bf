r"""The one place where the drawings read a private name of matplotlib.

matplotlib has a setter for a legend's location (:meth:`~matplotlib.legend.Legend.set_loc`)
but no getter; a :class:`~dqlesson.drawing.FigureView` keys its cached backgrounds by what
they show, a legend's location included, so it reads ``Legend._loc`` here and nowhere else.
``tests/test_drawing_compat.py`` fails loudly when the name disappears (then replace this
function, e.g. by a public getter if one comes).

>>> from matplotlib.figure import Figure
>>> ax = Figure().add_subplot()
>>> _ = ax.plot([0, 1], label="a line")
>>> legend_location(ax.legend(loc="upper left"))
2
"""
from __future__ import annotations

__all__ = ["legend_location", "legend_handles"]


def legend_location(legend):
    """Where ``legend`` (a :class:`matplotlib.legend.Legend`) is placed: matplotlib's location
    code (0 best, 1 upper right, 2 upper left, ...) or the (x, y) it was given."""
    return legend._loc


def legend_handles(legend):
    """The handles ``legend`` draws beside its texts (``legend_handles``; ``legendHandles`` before
    matplotlib 3.7)."""
    handles = getattr(legend, "legend_handles", None)
    return list(handles if handles is not None else getattr(legend, "legendHandles", []))
