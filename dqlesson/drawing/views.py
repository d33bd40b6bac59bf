"""Where the drawings go: a new pyplot figure (``ax=None`` in a notebook) or an off-screen
:class:`FigureView` that renders itself to PNG bytes (the panels).

A :class:`FigureView` is not managed by pyplot, so it needs no backend and opens no window:

>>> view = FigureView(figsize=(2, 2), dpi=50)
>>> line, = view.ax.plot([0, 1], [0, 1])
>>> view.png()[:4]
b'\\x89PNG'
>>> view.png() == view.png()          # same state, same bytes
True
"""
from __future__ import annotations

import io

__all__ = ["FigureView", "new_axes"]


def new_axes(axes, nrows=1, ncols=1, figsize=(4.5, 4.5), **subplot_kw):
    """``axes`` as a list, or the ``nrows`` × ``ncols`` axes (flattened) of a new pyplot figure of
    ``figsize`` [in] when ``axes`` is None (what ``ax=None`` means for every ``plot_*``)."""
    if axes is not None:
        import numpy as np

        return list(np.atleast_1d(axes))
    import matplotlib.pyplot as plt

    _, made = plt.subplots(nrows, ncols, figsize=figsize, layout="constrained", squeeze=False, **subplot_kw)
    return list(made.ravel())


class FigureView:
    """One off-screen matplotlib figure that renders itself to PNG bytes.

    ``figure`` is the :class:`matplotlib.figure.Figure`, ``axes`` its axes (``nrows`` ×
    ``ncols``, flattened; none for ``nrows=0``: the caller adds its own), ``ax`` the first.
    Redrawing it thousands of times opens no windows and leaks no figures.
    """

    def __init__(self, figsize=(4.5, 4.5), dpi=80, nrows=1, ncols=1, *, freeze=True, **subplot_kw):
        # constrained layout costs as much as the drawing itself; a view whose artists only
        # move (freeze=True) keeps the layout of its first render
        self.freeze = freeze
        self.dpi = dpi
        self._layout = (figsize, nrows, ncols, subplot_kw)
        self.figure = self.axes = None
        self.reset()

    def reset(self):
        """A new, empty figure of the same layout (for drawings that add axes, e.g. colour bars)."""
        from matplotlib.figure import Figure

        figsize, nrows, ncols, subplot_kw = self._layout
        self.figure = Figure(figsize=figsize, dpi=self.dpi, layout="constrained")
        self.axes = list(self.figure.subplots(nrows, ncols, squeeze=False, **subplot_kw).ravel()) if nrows else []

    @property
    def ax(self):
        """The first (or only) axes."""
        return self.axes[0]

    def clear(self):
        """Clear every axes (the layout stays)."""
        for ax in self.axes:
            ax.clear()

    def png(self) -> bytes:
        """The figure as PNG bytes (no timestamp or version in the metadata: same state, same bytes)."""
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=self.dpi, metadata={"Software": None})
        if self.freeze:
            self.figure.set_layout_engine("none")
        return buffer.getvalue()
