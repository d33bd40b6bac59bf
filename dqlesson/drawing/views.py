r"""Where the drawings go: a new pyplot figure (``ax=None`` in a notebook) or an off-screen
:class:`FigureView` that renders itself to PNG bytes (the panels).

A :class:`FigureView` is not managed by pyplot, so it needs no backend and opens no window:

>>> view = FigureView(figsize=(2, 2), dpi=50)
>>> line, = view.ax.plot([0, 1], [0, 1])
>>> view.png()[:4]
b'\x89PNG'
>>> view.png() == view.png()          # same state, same bytes
True

A panel redraws a view many times a second, so a view draws only what changed (blitting):
everything that stays (axes, ticks, grid, labels, a map) is drawn once into a cached
background, and each :meth:`~FigureView.png` pastes that background and draws on it only
the *moving* artists — those given to :meth:`~FigureView.animate` (moved in place) and those
made inside :meth:`~FigureView.update` (made anew each time, e.g. a run's curves):

>>> with view.update():               # the previous update's artists go, these come
...     curve, = view.ax.plot([0, 1], [1, 0])
>>> curve.get_animated(), (view.renders, view.backgrounds_drawn)
(True, (3, 1))
>>> _ = view.png(); (view.renders, view.backgrounds_drawn)   # the background is reused
(4, 1)

The background is keyed by what it shows (each axes' limits, scales, title, labels and
legend texts, the number of its artists), so a change of limits draws and caches a new one
(at most ``max_backgrounds``, the least recently used goes first). A legend made in an update
goes into the background (legends are costly to draw and rarely change), keyed by its texts.

An axis whose limits follow the data (the time axis of a run) would make every run a new
background; :meth:`~FigureView.tile` draws such an axis — ticks, labels, grid lines — into a
transparent tile of its own, cached by the axis's limits, and pastes it at every render.

**Readable when projected.** A view renders at :func:`panel_dpi` (``BASE_DPI`` times the
lecture scale, :func:`set_scale`), and before its first render every text of its figure that
is smaller than ``MIN_FONT_SIZE`` points is raised to it: at scale 1 that is at least
``MIN_FONT_SIZE * BASE_DPI / 72`` ≈ 15 px, more than JupyterLab's 14 px text, and the scale
multiplies pictures and text alike:

>>> MIN_FONT_SIZE * panel_dpi() / 72 >= 14      # px of the smallest text at the current scale
True
"""
from __future__ import annotations

import collections
import contextlib
import io
import math
import os
import struct
import textwrap
import zlib

import numpy as np

from ._compat import legend_handles, legend_location

__all__ = ["FigureView", "new_axes", "encode_png", "side_by_side", "with_caption", "grid", "set_scale", "get_scale",
           "panel_dpi", "readable"]

#: Pixels per inch of the panels' figures at scale 1.
BASE_DPI = 100
#: The smallest text of a panel's figure [pt]: legends, ticks and labels alike.
MIN_FONT_SIZE = 11.0
#: The environment variable that sets the lecture scale when the package is imported.
SCALE_VARIABLE = "DQLESSON_SCALE"


def _checked_scale(scale, where="scale"):
    try:
        value = float(scale)
    except (TypeError, ValueError):
        value = math.nan
    if not (math.isfinite(value) and 0.5 <= value <= 4):
        raise ValueError(f"{where} = {scale!r}: the panels' scale is a number in [0.5, 4] (1: the default size, "
                         "1.5: half as large again for a projector)")
    return value


_SCALE = _checked_scale(os.environ.get(SCALE_VARIABLE, "1"), SCALE_VARIABLE)


def set_scale(scale):
    """Scale every panel made from now on: its pictures, their text and its sliders.

    One call before the panels' cells run (or ``DQLESSON_SCALE=1.5`` in the environment of
    ``jupyter lab`` / ``voila``) sets the size for a lecture: 1 is the default (text at least
    about 15 px), 1.5 half as large again. Panels made before keep their size: run the cells
    again.

    Parameters
    ----------
    scale : float in [0.5, 4]

    Returns
    -------
    The previous scale (float).

    >>> previous = set_scale(1.5); panel_dpi()
    150.0
    >>> set_scale(previous) == 1.5
    True
    """
    global _SCALE
    previous, _SCALE = _SCALE, _checked_scale(scale)
    return previous


def get_scale():
    """The current lecture scale (:func:`set_scale`), a float."""
    return _SCALE


def panel_dpi():
    """Pixels per inch of the panels' figures: ``BASE_DPI`` times :func:`get_scale`."""
    return BASE_DPI * _SCALE


def readable(figure, size=MIN_FONT_SIZE, artists=None):
    """Raise every text of ``figure`` smaller than ``size`` [pt] to ``size`` — titles, labels,
    legends, tick labels (these also for ticks made later) and texts; with ``artists``, the texts
    in those (e.g. an update's new artists) and the tick labels. Returns the figure."""
    from matplotlib.text import Text

    texts = figure.findobj(Text) if artists is None else [t for a in artists for t in a.findobj(Text)]
    for text in texts:
        if text.get_fontsize() < size:
            text.set_fontsize(size)
    for ax in figure.axes:
        for axis in (ax.xaxis, ax.yaxis):
            for which in ("major", "minor"):
                labels = axis.get_tick_params(which).get("labelsize")
                if labels is None or (isinstance(labels, (int, float)) and labels < size) or isinstance(labels, str):
                    axis.set_tick_params(which=which, labelsize=size)
    return figure

#: Where constrained layout may put a view's axes and labels (left, bottom, width, height in figure
#: fractions): all but a strip on the right, where a time axis's last tick label ("1.0") reaches.
RIGHT_MARGIN_RECT = (0.0, 0.0, 0.985, 1.0)

#: zlib level of the panels' PNGs: 1 is several times faster than the default 6 and the
#: files are about 10 % larger (line art compresses well at any level).
PNG_COMPRESS_LEVEL = 1


def new_axes(axes, nrows=1, ncols=1, figsize=(4.5, 4.5), **subplot_kw):
    """``axes`` as a list, or the ``nrows`` × ``ncols`` axes (flattened) of a new pyplot figure of
    ``figsize`` [in] when ``axes`` is None (what ``ax=None`` means for every ``plot_*``)."""
    if axes is not None:
        return list(np.atleast_1d(axes))
    import matplotlib.pyplot as plt

    _, made = plt.subplots(nrows, ncols, figsize=figsize, layout="constrained", squeeze=False, **subplot_kw)
    return list(made.ravel())


def grid(ax, which="major"):
    """A light grid (``ax.grid(True, alpha=0.3, which=which)``), skipped where it is on already:
    switching it on touches every tick, which a panel redrawing its plot would pay each time."""
    kinds = ("major",) if which == "major" else ("major", "minor")
    if all(axis.get_tick_params(kind).get("gridOn") for axis in (ax.xaxis, ax.yaxis) for kind in kinds):
        return
    ax.grid(True, alpha=0.3, which=which)


def encode_png(canvas) -> bytes:
    """The pixels of an Agg canvas as PNG bytes (RGB, no metadata: same pixels, same bytes).

    The one encoder of the panels: the benchmark's floors time this same function. The PNG is
    written here (rows unfiltered, zlib at :data:`PNG_COMPRESS_LEVEL`): for the panels' line art on
    white that is as small as PIL's adaptively filtered PNG and about twice as fast to make; the
    pixels are the same (PNG is lossless).
    """
    width, height = canvas.get_width_height(physical=True)
    rgba = np.frombuffer(canvas.buffer_rgba(), dtype=np.uint8).reshape(height, width, 4)
    rows = np.zeros((height, 1 + 3 * width), dtype=np.uint8)  # each row: filter type 0 (none), then R G B ...
    rows[:, 1:].reshape(height, width, 3)[...] = rgba[:, :, :3]
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8 bits per channel, RGB, no interlace
    return b"".join([b"\x89PNG\r\n\x1a\n", _chunk(b"IHDR", header),
                     _chunk(b"IDAT", zlib.compress(rows, PNG_COMPRESS_LEVEL)), _chunk(b"IEND", b"")])


def _chunk(kind, data):
    """One PNG chunk: length, type, data and the CRC of type and data."""
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def _text(artist):
    return None if artist.get_animated() else artist.get_text()


def _still(parent):
    """How many of an axes' (or a figure's) artists are part of the background."""
    return sum(1 for child in parent.get_children() if not child.get_animated())


def _legend(legend):
    """A legend as far as its picture goes: its texts, its handles' colours, markers and line
    styles, and where it is anchored."""
    if legend is None or legend.get_animated():
        return None
    handles = tuple(tuple(str(getattr(handle, f"get_{what}", lambda: None)()) for what in ("color", "marker",
                                                                                            "linestyle"))
                    for handle in legend_handles(legend))
    return (tuple(t.get_text() for t in legend.get_texts()), handles, legend_location(legend),
            str(legend.get_bbox_to_anchor()))


class FigureView:
    """One off-screen matplotlib figure that renders itself to PNG bytes, drawing only what moves.

    ``figure`` is the :class:`matplotlib.figure.Figure` (with its own Agg canvas), ``axes``
    its axes (``nrows`` × ``ncols``, flattened; none for ``nrows=0``: the caller adds its own),
    ``ax`` the first. ``dpi``: default :func:`panel_dpi` (the lecture scale); every text is made
    at least ``MIN_FONT_SIZE`` before a background is drawn (:func:`readable`). The layout (constrained) is computed at the first render and then kept,
    so that the background of every later render lines up with the first; ``margins``
    (``subplots_adjust``'s left, right, bottom, top, hspace, wspace) fixes it instead, for a
    figure whose legends change from run to run.

    ``renders`` counts the PNGs made, ``backgrounds_drawn`` the full draws among them and
    ``tiles_drawn`` the axis tiles drawn.
    Redrawing thousands of times opens no windows and leaks no figures; :meth:`close` frees
    the figure and its backgrounds at once.
    """

    def __init__(self, figsize=(4.5, 4.5), dpi=None, nrows=1, ncols=1, *, max_backgrounds=4, margins=None,
                 **subplot_kw):
        self.dpi = panel_dpi() if dpi is None else dpi
        self.max_backgrounds = max_backgrounds
        self.margins = margins
        self._layout = (figsize, nrows, ncols, subplot_kw)
        self.figure = self.axes = None
        self.renders = self.backgrounds_drawn = self.tiles_drawn = 0
        self.reset()

    # ------------------------------------------------------------------ the figure
    def reset(self):
        """A new, empty figure of the same layout (for drawings that add axes, e.g. colour bars)."""
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure

        figsize, nrows, ncols, subplot_kw = self._layout
        self.figure = Figure(figsize=figsize, dpi=self.dpi, layout=None if self.margins else "constrained")
        if self.margins:
            self.figure.subplots_adjust(**self.margins)
        else:  # a margin on the right: the last tick label of a right-hand plot is not cut at the edge
            self.figure.get_layout_engine().set(rect=RIGHT_MARGIN_RECT)
        FigureCanvasAgg(self.figure)
        self.axes = list(self.figure.subplots(nrows, ncols, squeeze=False, **subplot_kw).ravel()) if nrows else []
        self._moving = []       # artists moved in place (animate)
        self._updated = []      # artists of the last update()
        self._tiled = []        # axes' axes drawn into tiles of their own (tile)
        self._backgrounds = collections.OrderedDict()
        self._tiles = collections.OrderedDict()

    @property
    def ax(self):
        """The first (or only) axes."""
        return self.axes[0]

    def close(self):
        """Free the figure and its cached backgrounds (the view cannot render afterwards)."""
        if self.figure is not None:
            self.figure.clear()
        self.figure = self.axes = None
        self._moving, self._updated, self._tiled = [], [], []
        self._backgrounds = collections.OrderedDict()
        self._tiles = collections.OrderedDict()

    # ------------------------------------------------------------------ what moves
    def animate(self, *artists):
        """Mark artists that will be moved in place (``set_data``, ``set_text``, ...): they are
        left out of the background and drawn on it at every render. Returns the artists."""
        for artist in artists:
            artist.set_animated(True)
            self._moving.append(artist)
        return artists

    @contextlib.contextmanager
    def update(self, legends_change=False):
        """Replace the artists of the previous update by those made inside the ``with`` block.

        Anything drawn in the block is drawn on top of the background at each render; axes
        settings made in it (limits, title, labels) and legends become part of the background
        and of its key. ``legends_change=True`` for legends whose text changes from run to run
        (one that names the run's λ): they are drawn on the background at each render too, which
        costs a legend's drawing per render instead of a full draw per run. Yields the axes.
        """
        for artist in self._updated:
            artist.remove()
        self._updated = []
        before = {id(artist) for artist in self._children()}
        try:
            yield self.axes
        finally:
            from matplotlib.legend import Legend

            made = [artist for artist in self._children() if id(artist) not in before]
            for artist in made:
                artist.set_animated(legends_change or not isinstance(artist, Legend))
            self._updated = made
            readable(self.figure, artists=made)

    def tile(self, *axes):
        """Draw these axes' axes (``ax.xaxis``, ``ax.yaxis``) into tiles of their own, cached by
        their limits, scale and label: their limits then leave the background as it is.
        Returns the axes."""
        for axis in axes:
            axis.set_animated(True)
            self._tiled.append(axis)
        return axes

    def invalidate(self):
        """Forget the cached backgrounds and tiles (after changing an artist that is part of them)."""
        self._backgrounds.clear()
        self._tiles.clear()

    def _children(self):
        return [child for ax in self.figure.axes for child in ax.get_children()] + list(self.figure.get_children())

    def _key(self):
        """What the background shows: per axes its box, limits, scales, texts, legend and artist count."""
        key = [tuple(_text(t) for t in self.figure.texts), _still(self.figure),
               tuple(_legend(legend) for legend in self.figure.legends)]
        for ax in self.figure.axes:
            x = None if ax.xaxis.get_animated() else (ax.get_xlim(), ax.get_xscale(), ax.get_xlabel())
            y = None if ax.yaxis.get_animated() else (ax.get_ylim(), ax.get_yscale(), ax.get_ylabel())
            key.append((tuple(ax.get_position().bounds), x, y, _text(ax.title), ax.get_title("left"),
                        ax.get_title("right"), _still(ax), ax.get_visible(), _legend(ax.get_legend())))
        return tuple(key)

    def _paste_tile(self, axis, renderer):
        """Paste the tile of ``axis`` in its current state (drawn and cached if new)."""
        key = (id(axis), tuple(axis.get_view_interval()), axis.get_scale(), axis.label.get_text())
        tile = self._tiles.get(key)
        if tile is None:
            from matplotlib.backends.backend_agg import RendererAgg

            width, height = self.figure.canvas.get_width_height(physical=True)
            own = RendererAgg(width, height, self.figure.dpi)
            own.clear()
            axis.draw(own)
            pixels = np.asarray(own.buffer_rgba())
            rows, columns = np.nonzero(pixels[..., 3])
            if rows.size:
                top, bottom, left, right = rows.min(), rows.max() + 1, columns.min(), columns.max() + 1
                tile = (int(left), int(height - bottom), pixels[top:bottom, left:right][::-1].copy())
            else:
                tile = (0, 0, None)
            self._tiles[key] = tile
            while len(self._tiles) > 2 * self.max_backgrounds:
                self._tiles.popitem(last=False)
            self.tiles_drawn += 1
        else:
            self._tiles.move_to_end(key)
        left, bottom, image = tile
        if image is not None:
            gc = renderer.new_gc()
            renderer.draw_image(gc, left, bottom, image)
            gc.restore()

    # ------------------------------------------------------------------ rendering
    def png(self) -> bytes:
        """The figure as PNG bytes: the cached background for the current state (drawn if new)
        with the moving artists drawn on it."""
        canvas = self.figure.canvas
        key = self._key()
        background = self._backgrounds.get(key)
        if background is None:
            readable(self.figure)
            key = self._key()
            try:
                canvas.draw()  # animated artists are left out of it
            except (ValueError, OverflowError) as exc:  # e.g. limits of ±1e308 m: say which, not just "NaN"
                spans = ", ".join(f"x {ax.get_xlim()[0]:.3g} … {ax.get_xlim()[1]:.3g}, "
                                  f"y {ax.get_ylim()[0]:.3g} … {ax.get_ylim()[1]:.3g}" for ax in self.figure.axes)
                raise ValueError(f"this figure cannot be drawn ({exc}): its axes span {spans}, beyond what "
                                 "matplotlib can draw (keep lengths and targets below about 1e100)") from exc
            if self.figure.get_layout_engine() is not None:
                # the layout of the first render is kept (it costs as much as the drawing)
                self.figure.set_layout_engine("none")
                key = self._key()
            background = canvas.copy_from_bbox(self.figure.bbox)
            self._backgrounds[key] = background
            while len(self._backgrounds) > self.max_backgrounds:
                self._backgrounds.popitem(last=False)
            self.backgrounds_drawn += 1
        else:
            self._backgrounds.move_to_end(key)
            canvas.restore_region(background)
        renderer = canvas.get_renderer()
        tiled = {id(axis) for axis in self._tiled}
        for artist in sorted(self._tiled + self._moving + self._updated, key=lambda a: a.get_zorder()):
            if id(artist) in tiled:
                self._paste_tile(artist, renderer)
            elif artist.get_animated() and artist.get_visible() and artist.figure is not None:
                artist.draw(renderer)
        self.renders += 1
        return encode_png(canvas)


def _joined(pictures, across):
    """One PIL image of ``pictures`` (PIL images) on white: left to right, each centred in the
    row's height (``across``), or top to bottom, each at the left; the one picture itself."""
    from PIL import Image

    if len(pictures) == 1:
        return pictures[0]
    widths, heights = [p.width for p in pictures], [p.height for p in pictures]
    size = (sum(widths), max(heights)) if across else (max(widths), sum(heights))
    joined, offset = Image.new("RGB", size, "white"), 0
    for picture in pictures:
        joined.paste(picture, (offset, (size[1] - picture.height) // 2) if across else (0, offset))
        offset += picture.width if across else picture.height
    return joined


def side_by_side(pngs) -> bytes | None:
    """PNG bytes: the pictures ``pngs`` (PNG bytes each) in one row, left to right, each centred in
    the row's height on white, as a panel shows its figures; the one picture itself when there is
    one, None when there is none.

    What a page without a kernel shows of a panel with several figures: the figures as they are
    (their cached backgrounds, their current artists), at no cost of a new figure's layout.
    """
    pngs = [png for png in pngs if png]
    if len(pngs) <= 1:
        return pngs[0] if pngs else None
    from PIL import Image

    buffer = io.BytesIO()
    _joined([Image.open(io.BytesIO(png)).convert("RGB") for png in pngs], across=True).save(
        buffer, format="png", compress_level=PNG_COMPRESS_LEVEL)
    return buffer.getvalue()


def with_caption(png, lines, *, dpi=None, fontsize=MIN_FONT_SIZE, width=640) -> bytes:
    """PNG bytes: the picture ``png`` (PNG bytes, or None for none) with ``lines`` of plain text
    below it, wrapped to the picture's width (``width`` pixels without a picture).

    What a page without a kernel shows of a panel: its figure and the readouts beside it.
    """
    dpi = panel_dpi() if dpi is None else dpi
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from PIL import Image

    if not lines:
        return png
    try:
        picture = Image.open(io.BytesIO(png)).convert("RGB") if png else None
    except OSError:  # not a picture PIL can read: leave it as it is
        return png
    width = picture.width if picture is not None else width
    characters = max(20, int(width / (0.58 * fontsize * dpi / 72)))
    wrapped = [part for line in lines for part in (textwrap.wrap(line, characters) or [""])]
    height = int((len(wrapped) * 1.4 * fontsize + 10) * dpi / 72)
    figure = Figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(figure)
    figure.text(8 / width, 1 - 5 / height, "\n".join(wrapped), va="top", ha="left", fontsize=fontsize,
                linespacing=1.3, parse_math=False)
    canvas.draw()
    caption = Image.open(io.BytesIO(encode_png(canvas)))
    buffer = io.BytesIO()
    _joined([caption] if picture is None else [picture, caption], across=False).save(buffer, format="png")
    return buffer.getvalue()
