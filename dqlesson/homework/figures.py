"""What a student's ``plot`` drew, found without depending on pyplot's state or disturbing it.

Inside ``with watch_drawing()`` (:class:`watch_drawing`, a context manager) a plotting call runs on
a fresh current figure of the watch's own, so that the ``plt.plot(...)`` style lands there and never in a figure the student has open. Afterwards
:meth:`Watch.drawing` gathers everything the call added, wherever it went: the fresh figure,
figures the call opened, a ``Figure``/``Axes``/artist (or a list or tuple of them) it returned
— pyplot-managed or built without pyplot — and artists it added to the student's own open
figures. A figure shown and then closed counts as drawn, as it does in a notebook: while the
call runs, ``plt.show`` takes a copy of what is drawn instead of showing it, and ``plt.close``
takes one of the figures it closes (``plt.show(); plt.close()`` and ``display(fig);
plt.close(fig)`` both count); it never closes a figure the student had open. In an IPython
kernel, ``display`` shows nothing while the call runs either: the check's robots stay out of the
notebook. On leaving, the
check's figures are closed and whatever the call added to the student's figures is taken out
again, their limits restored and their current figure current again.

This module uses ``pyplot`` only if it is already loaded (``dqlesson.drawing`` imports it; only
:func:`record_axes`, which calls a student's plot, loads it itself when nothing has yet);
everything else is found on the objects themselves. :func:`record_axes` reads what a plot drew
per axes (where each sits, its lines' y-data): Parts 3 and 4 judge their figures by it.
"""
from __future__ import annotations

import dataclasses
import sys
import warnings

import numpy as np

from . import _compat
from .fault import call

__all__ = ["Drawing", "Watch", "watch_drawing", "axes_data", "record_axes"]

_NO_LINE = {"None", "none", "", " "}


@dataclasses.dataclass
class Drawing:
    """The points and lines a plotting call drew, in data coordinates [m].

    Attributes
    ----------
    marks : list of numpy.ndarray (k, 2)
        Every point drawn: line vertices, markers, scatter offsets, circle centres.
    paths : list of numpy.ndarray (k, 2)
        The polylines drawn with a visible line, one array each (vertices in drawing order).
    views : list of ((x0, x1), (y0, y1))
        The limits of every axes something was drawn in.
    """

    marks: list = dataclasses.field(default_factory=list)
    paths: list = dataclasses.field(default_factory=list)
    views: list = dataclasses.field(default_factory=list)
    #: Figures the call closed without showing them (``savefig`` then ``plt.close``): drawn, never seen.
    hidden: int = 0

    @property
    def empty(self):
        """True if nothing with a position was drawn."""
        return not any(len(m) for m in self.marks)

    def has_point(self, p, tolerance):
        """Whether a drawn point lies within ``tolerance`` of ``p`` (x, y)."""
        return any(np.any(np.linalg.norm(m - p, axis=1) <= tolerance) for m in self.marks)

    def has_segment(self, a, b, tolerance):
        """Whether a drawn line runs straight from ``a`` to ``b`` (either way), within ``tolerance``.

        The line must hold a vertex at each end, and every vertex between them (in drawing
        order) must lie on the segment: a line that goes elsewhere first does not count.
        """
        a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
        for path in self.paths:
            near_a = np.nonzero(np.linalg.norm(path - a, axis=1) <= tolerance)[0]
            near_b = np.nonzero(np.linalg.norm(path - b, axis=1) <= tolerance)[0]
            for i in near_a:
                for j in near_b:
                    lo, hi = sorted((i, j))
                    if np.all(_distance_to_segment(path[lo:hi + 1], a, b) <= tolerance):
                        return True
        return False

    def merge(self, other):
        """Add what ``other`` drew to this drawing (a copy taken when a figure was shown or closed)."""
        self.marks += other.marks
        self.paths += other.paths
        self.views += other.views

    def covers(self, reach, tolerance):
        """Whether some axes drawn in holds the square ``[-reach, reach]²`` around the base."""
        return any(x0 <= tolerance - reach and x1 >= reach - tolerance and y0 <= tolerance - reach
                   and y1 >= reach - tolerance for (x0, x1), (y0, y1) in self._sorted_views())

    def _sorted_views(self):
        return [(sorted(x), sorted(y)) for x, y in self.views]

    def visible(self, p, tolerance):
        """Whether ``p`` lies within the limits of some axes drawn in (True if none is known)."""
        if not self.views:
            return True
        return any(x0 - tolerance <= p[0] <= x1 + tolerance and y0 - tolerance <= p[1] <= y1 + tolerance
                   for (x0, x1), (y0, y1) in self._sorted_views())


def _distance_to_segment(points, a, b):
    ab = b - a
    s = np.clip((points - a) @ ab / (ab @ ab), 0.0, 1.0) if ab @ ab > 0 else np.zeros(len(points))
    return np.linalg.norm(points - (a + s[:, None] * ab), axis=1)


def _xy(values):
    array = np.ma.filled(np.ma.asarray(values, dtype=float), np.nan)
    return array.reshape(-1, 2) if array.size % 2 == 0 else np.zeros((0, 2))


def _add_artist(artist, drawing):
    """Put one artist's points (and its line, if it has one) into ``drawing``."""
    if not getattr(artist, "get_visible", lambda: True)():
        return
    if hasattr(artist, "get_xydata"):                       # Line2D
        points = _xy(artist.get_xydata())
        drawing.marks.append(points)
        if len(points) > 1 and str(artist.get_linestyle()) not in _NO_LINE:
            drawing.paths.append(points)
    elif hasattr(artist, "get_segments"):                   # LineCollection
        for segment in artist.get_segments():
            points = _xy(segment)
            drawing.marks.append(points)
            drawing.paths.append(points)
    elif hasattr(artist, "get_offsets"):                    # scatter
        drawing.marks.append(_xy(artist.get_offsets()))
    elif hasattr(artist, "get_center"):                     # Circle, Ellipse
        drawing.marks.append(_xy(artist.get_center()))
    elif hasattr(artist, "get_xy") and hasattr(artist, "get_closed"):   # Polygon
        points = _xy(artist.get_xy())
        drawing.marks.append(points)
        drawing.paths.append(points)


def _artists_of(ax):
    return [*ax.lines, *ax.collections, *ax.patches]


def _is_axes(value):
    return hasattr(value, "get_lines") and hasattr(value, "collections") and hasattr(value, "get_xlim")


def _is_figure(value):
    return isinstance(getattr(value, "axes", None), list) and hasattr(value, "add_subplot")


def _returned(value, axes, artists, depth=0):
    """The axes and artists inside what a plotting call returned (figures, axes, artists, nested)."""
    if _is_axes(value):
        axes.append(value)
    elif _is_figure(value):
        axes.extend(value.axes)
    elif hasattr(value, "get_xydata") or hasattr(value, "get_offsets") or hasattr(value, "get_segments"):
        artists.append(value)
    elif depth < 2 and isinstance(value, (list, tuple, np.ndarray)):
        for item in (value.flat if isinstance(value, np.ndarray) else value):
            _returned(item, axes, artists, depth + 1)


def _pyplot():
    return sys.modules.get("matplotlib.pyplot")


def _display_publisher():
    """The running IPython kernel's display publisher, or None (no kernel, or IPython not loaded)."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None and hasattr(ipython, "get_ipython") else None
    return getattr(shell, "display_pub", None)


def _figure(number):
    """pyplot's figure ``number``, without making it the current one (as ``plt.figure(number)`` would)."""
    return _compat.pyplot_figure(number)


class Watch:
    """The state of one watched plotting call; made by :class:`watch_drawing`."""

    def __init__(self):
        self.plt = _pyplot()
        self.before = {}        # the student's figures: {number: (figure, {axes: (children, limits, autoscale)})}
        self.active = None
        self.fresh = None
        self.added = []         # artists the call put into the student's axes
        self.new_axes = []      # axes the call put into the student's figures
        self._show = self._close = self._publisher = None
        self.shown = []         # copies of what was drawn when the call showed a figure (or closed a shown one)
        self.shown_axes = []    # the same moments as axes_data (where each axes sits, its lines' y-data)
        self.seen = set()       # ids of the figures shown (plt.show, display) while the call ran
        self.hidden = 0         # figures closed without being shown
        self._formatter = self._str = None

    # ---------------------------------------------------------------- entering and leaving
    def enter(self):
        self._publisher = _display_publisher()
        if self._publisher is not None:
            self._publisher.publish = lambda *args, **kwargs: None      # display(fig) shows nothing meanwhile
            shell = sys.modules["IPython"].get_ipython()
            formatter = getattr(shell, "display_formatter", None)
            if formatter is not None:
                self._formatter = formatter
                format_ = type(formatter).format
                formatter.format = lambda obj, *args, **kwargs: (self._displayed(obj), format_(formatter, obj, *args, **kwargs))[1]
        figure_module = sys.modules.get("matplotlib.figure")
        if figure_module is not None:                                    # display outside a kernel prints the figure
            klass = figure_module.Figure
            self._str = (klass, klass.__dict__.get("__str__"))
            original = klass.__str__
            klass.__str__ = lambda fig: (self._displayed(fig), original(fig))[1]
        plt = self.plt
        if plt is None:
            return
        self.active = _compat.active_figure_number()
        for number in plt.get_fignums():
            figure = _figure(number)
            self.before[number] = (figure, {ax: ({id(a) for a in _artists_of(ax)}, (ax.get_xlim(), ax.get_ylim()),
                                                 (ax.get_autoscalex_on(), ax.get_autoscaley_on()))
                                            for ax in figure.axes})
        self.fresh = plt.figure()
        self._show, self._close = plt.show, plt.close
        plt.show, plt.close = self._shown, self._closed

    def _displayed(self, obj):
        """``display(obj)`` while the call runs: a figure displayed counts as shown."""
        if _is_figure(obj):
            self.seen.add(id(obj))

    def _shown(self, *args, **kwargs):
        """``plt.show`` while the call runs: a copy of what is drawn so far, nothing shown."""
        self.shown.append(self._current())
        self.shown_axes.append(axes_data(self._drawn(None)[0]))
        self.seen.update(id(_figure(n)) for n in self.plt.get_fignums())

    def _closed(self, fig=None):
        """``plt.close`` while the call runs: a copy of the figures it closes; the student's stay open."""
        plt = self.plt
        if _is_figure(fig) and getattr(fig, "number", None) not in plt.get_fignums():
            self._keep_closed(fig)                                    # a figure built without pyplot
            return
        if fig is None:
            active = _compat.active_figure_number()
            numbers = [] if active is None else [active]
        elif isinstance(fig, str) and fig == "all":
            numbers = plt.get_fignums()
        elif isinstance(fig, str):
            numbers = [n for n, label in zip(plt.get_fignums(), plt.get_figlabels()) if label == fig]
        else:
            numbers = [getattr(fig, "number", fig)]
        for number in numbers:
            if number in self.before or number not in plt.get_fignums():
                continue
            self._keep_closed(_figure(number))
            self._close(number)

    def _keep_closed(self, figure):
        """A figure the call closes: its drawing counts if it was shown first (in a notebook a figure
        closed unshown — saved to a file, say — is never seen)."""
        if id(figure) in self.seen:
            self.shown.append(self._collect(figure.axes, []))
            self.shown_axes.append(axes_data(figure.axes))
        elif any(_artists_of(ax) for ax in figure.axes):
            self.hidden += 1

    def leave(self):
        if self._publisher is not None:
            del self._publisher.publish                                 # the class's own method again
        if self._formatter is not None:
            del self._formatter.format
        if self._str is not None:
            klass, own = self._str
            if own is None:
                del klass.__str__
            else:
                klass.__str__ = own
        plt = self.plt
        if plt is not None:
            plt.show, plt.close = self._show, self._close
        self._restore_students_figures()
        plt = _pyplot()                     # the call may have loaded pyplot itself
        if plt is None:
            return
        for number in set(plt.get_fignums()) - set(self.before):
            plt.close(number)
        if self.active in plt.get_fignums():
            plt.figure(self.active)

    def _restore_students_figures(self):
        self._find_additions()
        for artist in self.added:
            try:
                artist.remove()
            except (NotImplementedError, ValueError):
                pass
        for ax in self.new_axes:
            ax.figure.delaxes(ax)
        for figure, axes in self.before.values():
            for ax, (_, (xlim, ylim), (auto_x, auto_y)) in axes.items():
                if ax in figure.axes:
                    ax.set_xlim(xlim)
                    ax.set_ylim(ylim)
                    ax.set_autoscalex_on(auto_x)
                    ax.set_autoscaley_on(auto_y)
        self.added, self.new_axes = [], []

    def _find_additions(self):
        self.added, self.new_axes = [], []
        for figure, axes in self.before.values():
            for ax in figure.axes:
                if ax not in axes:
                    self.new_axes.append(ax)
                else:
                    children = axes[ax][0]
                    self.added.extend(a for a in _artists_of(ax) if id(a) not in children)

    # ---------------------------------------------------------------- what was drawn
    def drawing(self, returned=None) -> Drawing:
        """Everything the call drew: what it returned, the check's figures, additions to the student's,
        and the figures it showed or closed."""
        drawing = self._current(returned)
        for copy in self.shown:
            drawing.merge(copy)
        drawing.hidden = self.hidden
        return drawing

    def axes(self, returned=None):
        """The axes the call drew on so far: those inside what it ``returned``, those of the
        figures it opened, and those it added to the student's figures (each once, in that order).

        Returns
        -------
        list of matplotlib Axes
        """
        return self._drawn(returned)[0]

    def _drawn(self, returned):
        axes, artists = [], []
        _returned(returned, axes, artists)
        plt = _pyplot()
        if plt is not None:
            for number in plt.get_fignums():
                if number not in self.before:
                    axes.extend(_figure(number).axes)
        self._find_additions()
        axes.extend(self.new_axes)
        artists.extend(self.added)
        unique = list({id(ax): ax for ax in axes}.values())
        return unique, artists

    def _current(self, returned=None):
        return self._collect(*self._drawn(returned))

    @staticmethod
    def _collect(axes, artists):
        """The points, lines and limits of these axes and artists (each counted once)."""
        drawing, seen = Drawing(), set()
        for ax in axes:
            if id(ax) in seen:
                continue
            seen.add(id(ax))
            for artist in _artists_of(ax):
                seen.add(id(artist))
                _add_artist(artist, drawing)
            if _artists_of(ax):
                drawing.views.append((ax.get_xlim(), ax.get_ylim()))
        for artist in artists:
            if id(artist) not in seen:
                seen.add(id(artist))
                _add_artist(artist, drawing)
                ax = getattr(artist, "axes", None)
                if ax is not None and _is_axes(ax):
                    drawing.views.append((ax.get_xlim(), ax.get_ylim()))
        return drawing


class watch_drawing:
    """Context manager: a fresh current figure for a plotting call, the student's figures left as they were.

    >>> with watch_drawing() as watch:
    ...     pass                                      # call the student's plot here
    >>> watch.drawing().empty
    True
    """

    def __enter__(self) -> Watch:
        self.watch = Watch()
        self._warnings = warnings.catch_warnings()
        self._warnings.__enter__()
        warnings.simplefilter("ignore")               # "non-interactive backend" and the like, once per call
        self.watch.enter()
        return self.watch

    def __exit__(self, *exc):
        try:
            self.watch.leave()
        finally:
            self._warnings.__exit__(*exc)
        return False


def axes_data(axes):
    """Per axes with lines: its position's lower-left corner (figure fraction) and the y-data of its lines.

    Parameters
    ----------
    axes : iterable of matplotlib Axes

    Returns
    -------
    list of dict
        ``{"at": [x0, y0], "lines": [y-data (list of float), …]}``; a line of one point (a marker) is left out.
    """
    found = []
    for ax in axes:
        lines = [np.asarray(line.get_ydata(), dtype=float).ravel().tolist() for line in ax.get_lines()
                 if np.size(line.get_ydata()) > 1]
        if lines:
            box = ax.get_position()
            found.append({"at": [float(box.x0), float(box.y0)], "lines": lines})
    return found


def record_axes(function, args, name, call_text):
    """Call a student's plotting function on a figure of the check's own and read what it drew, per axes.

    A figure shown, or shown and closed, in the call is read by the :class:`Watch` as it goes; a figure
    closed without ever being shown never appears in a notebook, and is a problem.

    Parameters
    ----------
    function : callable
        The student's plot.
    args : tuple
        What it is called with.
    name, call_text : str
        The function's name and the call as a message writes it (``"plot_run('cube', cube_history)"``).

    Returns
    -------
    dict
        ``{"axes": [...]}`` (:func:`axes_data`) or ``{"problem": str}``.
    """
    if _pyplot() is None:
        import matplotlib.pyplot  # noqa: F401 — loaded before the watch, which then catches show and close
    with watch_drawing() as watch:
        ok, returned = call(function, *args)
        found = axes_data(watch.axes(returned if ok else None))
    if not ok:
        return {"problem": f"{call_text} {returned}"}
    if not found:
        if watch.hidden and not watch.shown_axes:
            return {"problem": f"{name} closes its figure without showing it (plt.close before any plt.show): "
                               "it never appears in your notebook — show it or return it"}
        found = max(watch.shown_axes, key=len, default=[])
    return {"axes": found}
